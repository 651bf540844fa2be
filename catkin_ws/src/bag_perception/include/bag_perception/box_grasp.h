// YOLO grasp (paper, "YOLO Grasp"): the centre pixel of the detector's box, looked up in
// the organized cloud, is the grasp point; its normal comes from its 3D neighbourhood.
#pragma once

#include <string>

#include "bag_perception/strategies.h"
#include "bag_perception/types.h"

namespace bag_perception {

struct PixelBox {
  int xmin = 0, ymin = 0, xmax = 0, ymax = 0;  // inclusive pixel bounds, image coordinates
};

struct BoxGraspConfig {
  // Radius (m) of the neighbourhood whose PCA gives the normal at the centre point.
  double normal_radius = 0.015;
  // Half size (px) of the image window searched for those neighbours.
  int normal_window_px = 25;
  // Fewer valid neighbours than this and no normal is trusted.
  int min_normal_points = 10;
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
};

std::string validate(const BoxGraspConfig& config);

struct BoxGraspResult {
  GraspCandidate candidate;  // score = eq. 10 curvature of the neighbourhood
  int pixel_u = -1, pixel_v = -1;    // pixel actually used (the nearest valid one)
  int centre_u = -1, centre_v = -1;  // centre of the box clipped to the image
};

// Throws kNotOrganized, kBoxOutsideImage (box empty or wholly outside the image),
// kNoValidPixel (no finite point in the box) or kNoCandidate (too few neighbours).
BoxGraspResult boxCentreGrasp(const Cloud& organized, const PixelBox& box,
                              const BoxGraspConfig& config);

}  // namespace bag_perception
