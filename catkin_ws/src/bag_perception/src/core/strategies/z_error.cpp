// Z-Error (paper eq. 9): the mean angle between the neighbours' normals and the unit z of the
// local bag frame, the table normal (patches parallel to the table top).
#include "bag_perception/point_scoring.h"

namespace bag_perception {

namespace {

class ZError : public PointScoringStrategy {
 protected:
  float neighbourError(const SurfaceFeatures&, const Eigen::Vector3f&, const Eigen::Vector3f& n_i,
                       const Eigen::Vector3f& z_ref, int) const override {
    return angleBetween(z_ref, n_i);
  }
};

const StrategyRegistration kRegistration("z_error", [] { return std::make_unique<ZError>(); });

}  // namespace

}  // namespace bag_perception
