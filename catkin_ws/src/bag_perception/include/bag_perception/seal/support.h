// Removal of a support plane (tilting platform) that the preprocessing left in the bag
// cluster.
#pragma once

#include <Eigen/Core>

#include "bag_perception/seal/config.h"
#include "bag_perception/types.h"

namespace bag_perception {
namespace seal {

struct SupportRemoval {
  Cloud::ConstPtr body;  // the cluster without the support, or the input
  bool removed = false;
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // the support's, toward the camera
};

// A support is a plane holding support_min_fraction of the cluster with (almost)
// everything else on its camera side. When there is one, body = the largest Euclidean
// cluster of what lies more than support_clearance above it.
SupportRemoval removeSupport(const Cloud::ConstPtr& cloud, const Eigen::Vector3f& viewpoint,
                             const SealAwareConfig& config);

}  // namespace seal
}  // namespace bag_perception
