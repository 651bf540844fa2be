// Average Surface Curvature Change (paper eq. 10-11): the mean curvature of the neighbours'
// small planes (k = 10 nearest points each).
#include "bag_perception/point_scoring.h"

namespace bag_perception {

namespace {

class Ascc : public PointScoringStrategy {
 protected:
  bool needsSmallPlanes() const override { return true; }
  float neighbourError(const SurfaceFeatures& features, const Eigen::Vector3f&, const Eigen::Vector3f&,
                       const Eigen::Vector3f&, int i) const override {
    return features.small_plane_curvature[i];
  }
};

const StrategyRegistration kRegistration("ascc", [] { return std::make_unique<Ascc>(); });

}  // namespace

}  // namespace bag_perception
