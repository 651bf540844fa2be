// YOLO grasp (paper, "YOLO Grasp"): the centre pixel of the detector's box, looked up in
// the organized cloud, is the grasp point; its normal comes from its 3D neighbourhood.
#pragma once

#include <optional>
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

// Every pixel boxCentreGrasp may read for `box` in a width x height image: the box clipped
// to the image, grown by normal_window_px, clipped again. Converting only this region of a
// frame (and moving the box by its corner) gives the same result; nullopt when nothing of
// the box is in the image (boxCentreGrasp then throws on any cloud of that size).
std::optional<PixelBox> boxGraspRegion(const PixelBox& box, int width, int height, const BoxGraspConfig& config);

// `box` in the coordinates of `region` (its corner moved to the origin).
PixelBox relativeTo(const PixelBox& box, const PixelBox& region);

}  // namespace bag_perception
