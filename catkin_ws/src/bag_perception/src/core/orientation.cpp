#include "bag_perception/orientation.h"

#include <algorithm>
#include <cmath>

namespace bag_perception {

Eigen::Quaterniond paperQuaternion(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d y_c = Eigen::Vector3d::UnitY();
  const double theta = std::acos(std::clamp(n.dot(y_c), -1.0, 1.0));  // eq. 4
  Eigen::Vector3d axis = n.cross(y_c);                                  // eq. 5
  const double axis_norm = axis.norm();
  if (axis_norm < 1e-9) {
    // Parallel: no rotation. Antiparallel: any axis normal to y_c works; take x_c.
    axis = Eigen::Vector3d::UnitX();
  } else {
    axis /= axis_norm;
  }
  const double half = 0.5 * theta;                                      // eq. 6
  return Eigen::Quaterniond(std::cos(half), axis.x() * std::sin(half), axis.y() * std::sin(half),
                            axis.z() * std::sin(half));
}

Eigen::Quaterniond bagFrameOrientation(const Eigen::Vector3d& normal) {
  return paperQuaternion(normal).conjugate();
}

Eigen::Quaterniond approachOrientation(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d x = bagFrameOrientation(n).toRotationMatrix().col(0);
  const Eigen::Vector3d z = -n;
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return Eigen::Quaterniond(r).normalized();
}

}  // namespace bag_perception
