// seal_aware as a GraspStrategy (src/core/strategies/seal_aware.cpp): its typed extras.
#pragma once

#include <vector>

#include "bag_perception/grasp_strategy.h"
#include "bag_perception/seal/terms.h"

namespace bag_perception {

// What seal_aware returns beside its ranked candidates (seal_aware.h's SealAwareResult).
struct SealAwareExtras : GraspExtras {
  std::vector<SealAwareTerms> terms;  // the reasons, in the candidates' order
  Cloud::Ptr body_cloud;              // the cluster it worked on (after support removal)
  bool support_removed = false;
  int evaluated = 0;                  // candidates whose rim was projected
  Eigen::Vector3f centre_of_mass = Eigen::Vector3f::Zero();
};

}  // namespace bag_perception
