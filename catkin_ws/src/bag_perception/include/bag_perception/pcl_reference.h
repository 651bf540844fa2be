// The anchor a ROS user would build from pcl_ros' nodelets, as PCL's own classes in one
// call: PassThrough z (drops NaN) -> SACSegmentation plane (RANSAC) -> ExtractIndices
// (negative) -> VoxelGrid -> EuclideanClusterExtraction (k-d tree), on the whole cloud.
#pragma once

#include "bag_perception/types.h"

namespace bag_perception {

struct PclReferenceConfig {
  double plane_distance_threshold = 0.01;
  int plane_max_iterations = 200;
  double voxel_leaf_size = 0.005;
  double cluster_tolerance = 0.02;
  int min_cluster_size = 30;
};

struct PclReferenceResult {
  Cloud::Ptr largest_cluster;  // empty when nothing clusters
  int clusters = 0;
  StageTimings timings;
};

PclReferenceResult pclReferenceChain(const Cloud& input, const PclReferenceConfig& config);

}  // namespace bag_perception
