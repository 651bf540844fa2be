// Normal Error (paper eq. 7): the mean angle between a point's normal and its neighbours'.
#include "bag_perception/point_scoring.h"

namespace bag_perception {

namespace {

class NormalError : public PointScoringStrategy {
 protected:
  float neighbourError(const SurfaceFeatures&, const Eigen::Vector3f& n_q, const Eigen::Vector3f& n_i,
                       const Eigen::Vector3f&, int) const override {
    return angleBetween(n_q, n_i);
  }
};

const StrategyRegistration kRegistration("normal_error", [] { return std::make_unique<NormalError>(); });

}  // namespace

}  // namespace bag_perception
