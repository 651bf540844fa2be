// Orientation of the paper ("Orientation Computation", eq. 4-6) and the tool pose the
// controller needs.
#pragma once

#include <Eigen/Geometry>

namespace bag_perception {

// Eq. 4-6 exactly: theta = acos(n . y_c), axis = (n x y_c)/|n x y_c|,
// q = [cos(theta/2), axis sin(theta/2)]. This rotation takes n onto the camera y-axis.
// n parallel to y_c gives the identity; antiparallel gives a half turn about x_c.
Eigen::Quaterniond paperQuaternion(const Eigen::Vector3d& normal);

// The bag frame of the paper, y-axis along the normal: the inverse of paperQuaternion.
Eigen::Quaterniond bagFrameOrientation(const Eigen::Vector3d& normal);

// Suction tool orientation: +z along -normal (into the surface), x = the bag frame's x.
Eigen::Quaterniond approachOrientation(const Eigen::Vector3d& normal);

}  // namespace bag_perception
