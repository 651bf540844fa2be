// What a detector adds to seal_aware: the box (pixels), the camera intrinsics to project
// a footprint into it, and the 3D point at its centre pixel.
//
// The intrinsics are fitted to the organized cloud itself (u = fx x/z + cx, v = fy y/z +
// cy, least squares over a pixel lattice) rather than read from a CameraInfo: each pixel
// of an organized cloud in the camera's optical frame holds a point that this projection
// maps back onto it, so the fit is exact up to float rounding; and the cloud is what the
// Grasp nodelet and grasp_cli have in hand (no CameraInfo reaches the nodelet).
#pragma once

#include <Eigen/Core>

#include "bag_perception/box_grasp.h"
#include "bag_perception/types.h"

namespace bag_perception {

struct BoxPrior {
  PixelBox box;
  float fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
};

// Intrinsics fitted to the organized cloud and the box centre point (nearest valid pixel).
// Throws like boxCentreGrasp's pixel lookup, or kNotOrganized when the cloud cannot give
// intrinsics.
BoxPrior makeBoxPrior(const Cloud& organized, const PixelBox& box);

namespace seal {

// Whether the cup footprint (radius m) around p projects inside the prior's box.
bool footprintInsideBox(const BoxPrior& prior, const Eigen::Vector3f& p, float radius);

}  // namespace seal
}  // namespace bag_perception
