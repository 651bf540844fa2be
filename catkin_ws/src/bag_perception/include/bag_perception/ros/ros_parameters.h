// Reads the pipeline's ROS parameters once, onto the core config, and validates them
// in one place (voxblox's ros_params pattern).
#pragma once

#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "bag_perception/parameters.h"

namespace bag_perception {

// Applies the preset named by ~preset (presets.h; a name in this package's config/ or a
// path), then reads every parameter in `list` present on `nh` into `config` (absent ones
// keep the preset's value or the core default). Returns an empty string, or a message
// naming the bad parameter.
std::string readParameters(const ros::NodeHandle& nh, const std::vector<ParameterInfo>& list,
                           PipelineConfig* config);

// The methods folder (methodsDirectory): $BAGPICK_METHODS_DIR, else this package's config/
// folder, wherever the package is.
std::string presetDirectory();

// A parameter that may be absent (value untouched); set, it must be of T's type (an int,
// a bool, ...): a wrong type is an error naming it and `expected`, not silently ignored.
template <typename T>
std::string readOptional(const ros::NodeHandle& nh, const std::string& name, T* value, const char* expected) {
  if (!nh.hasParam(name) || nh.getParam(name, *value)) return "";
  return "parameter " + nh.resolveName(name) + " must be " + expected;
}

// The same for a string, which must also be non-empty.
std::string readOptionalString(const ros::NodeHandle& nh, const std::string& name, std::string* value);

// A string parameter with a default; empty string stays an error for the caller.
std::string readString(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback);

// A positive double parameter; returns an error message naming it, or "".
std::string readPositive(const ros::NodeHandle& nh, const std::string& name, double* value);

}  // namespace bag_perception
