// The perception pipeline as one object: depth fusion -> preprocessing -> (detector box)
// -> grasp strategy, built from one PipelineConfig. grasp_cli and pipeline_bench run it on
// files; the Preprocess and Grasp nodelets each run their half of it on messages.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bag_perception/parameters.h"

namespace bag_perception {

// One frame's answer: the ranked candidates and what produced them.
struct FrameResult {
  Cloud::ConstPtr cloud;                       // the input, fused when several frames were given
  int fused_frames = 1;
  std::optional<PreprocessResult> preprocess;  // every strategy but yolo_box
  GraspResult grasp;                           // candidates best first (+ the strategy's extras)
  std::optional<BoxGraspResult> box_grasp;     // a strategy that grasps a box (yolo_box)
  StageTimings timings;                        // every stage, in execution order
};

class PerceptionPipeline {
 public:
  // Throws PerceptionError(kBadConfig) naming the offending field.
  explicit PerceptionPipeline(const PipelineConfig& config);

  const PipelineConfig& config() const { return config_; }
  // The strategy's name and the strategy, with what it reads (inputs()).
  const std::string& strategy() const { return config_.grasp.strategy; }
  const GraspStrategy& grasper() const { return *grasper_; }
  StrategyInputs inputs() const { return grasper_->inputs(); }

  // Per-pixel fusion of frames of one static view (fusion settings, frames = their count);
  // one frame passes unchanged.
  Cloud::ConstPtr fuse(const std::vector<Cloud::ConstPtr>& frames) const;
  // Table removal, voxel grid, nearest fraction, largest cluster not near an excluded point.
  PreprocessResult preprocess(const Cloud& cloud, const std::vector<Eigen::Vector3f>& exclude_points = {}) const;
  // The same in two halves (preprocess.h): a frame's table and voxels can feed several
  // pipelines whose sharesTableAndVoxels() holds.
  AboveTable voxelsAboveTable(const Cloud& cloud) const;
  PreprocessResult nearestCluster(const AboveTable& stage, const std::vector<Eigen::Vector3f>& exclude_points) const;
  // Same fusion and the same table and voxel settings: one AboveTable serves both.
  bool sharesTableAndVoxels(const PerceptionPipeline& other) const;
  // The strategy on the bag cluster; box (may be null) is the detector's, a prior for a
  // strategy that takes one.
  GraspResult graspBag(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table,
                       const BoxPrior* box = nullptr) const;
  // A box strategy (yolo_box) on the organized cloud (or a region of it and the box moved with it).
  BoxGraspResult graspBox(const Cloud& organized, const PixelBox& box) const;

  // The whole pipeline on the frames of one view; box is the input of a strategy that
  // requires one, the prior of one that takes it, ignored by the others.
  FrameResult run(const std::vector<Cloud::ConstPtr>& frames, const std::optional<PixelBox>& box) const;

 private:
  PipelineConfig config_;
  const GraspStrategy* grasper_ = nullptr;
};

}  // namespace bag_perception
