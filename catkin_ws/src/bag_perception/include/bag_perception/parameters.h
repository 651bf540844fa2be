// The pipeline's numeric parameters by name: one table shared by the nodelets (ROS
// params), the CLI (--set name=value) and the README, so names cannot drift.
#pragma once

#include <string>
#include <vector>

#include "bag_perception/fusion.h"
#include "bag_perception/grasp.h"
#include "bag_perception/preprocess.h"

namespace bag_perception {

struct PipelineConfig {
  PreprocessConfig preprocess;
  GraspConfig grasp;
  FusionConfig fusion;  // before preprocessing; the Preprocess nodelet and grasp_cli
};

// Fusion, preprocessing and grasp settings in turn: "" or the first problem found.
std::string validate(const PipelineConfig& config);

struct ParameterInfo {
  std::string name;
  bool is_integer;
  std::string description;  // with units
};

// Parameters of the Preprocess stage and of the Grasp stage.
const std::vector<ParameterInfo>& preprocessParameters();
const std::vector<ParameterInfo>& graspParameters();

// getParameter returns false when the name is unknown.
bool getParameter(const PipelineConfig& config, const std::string& name, double* value);
// Empty string on success; otherwise why (unknown name, non-integer value for an
// integer parameter, non-finite value). Ranges are checked by validate().
std::string setParameter(PipelineConfig* config, const std::string& name, double value);

// Sets the camera viewpoint everywhere it is used.
void setViewpoint(PipelineConfig* config, const Eigen::Vector3f& viewpoint);

}  // namespace bag_perception
