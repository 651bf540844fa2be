// seal_aware's outline grid: the bag cluster projected onto its principal plane, with the
// distance of every cell to the outline and to the low (flange / port) or outside cells.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "bag_perception/seal/config.h"
#include "bag_perception/types.h"

namespace bag_perception {

// A mask is row-major, width*height, 1 = inside. Euclidean distance (in cells) from each
// cell to the nearest outside cell (or the grid border, which counts as outside); 0 for
// outside cells. Exact (Felzenszwalb & Huttenlocher).
std::vector<float> distanceToOutside(const std::vector<unsigned char>& mask, int width, int height);

namespace seal {

// Morphological closing (3x3 dilation then erosion).
std::vector<unsigned char> close3x3(const std::vector<unsigned char>& mask, int width, int height);
// Sets the outside cells not connected to the grid border (enclosed holes) to inside;
// with `seen`, only those cells where seen is 0.
std::vector<unsigned char> fillEnclosed(std::vector<unsigned char> mask, int width, int height,
                                        const std::vector<unsigned char>* seen);

struct PlaneGrid {
  Eigen::Vector3f origin, e1, e2, e3;  // e3: plane normal toward the camera
  float res = 0.005f;
  float s0 = 0, t0 = 0;
  int width = 0, height = 0;
  std::vector<float> outline_distance;  // m
  std::vector<float> body_distance;     // m
  float top = 0;                        // 95th height percentile (m along e3)
  float flange_level = 0;               // 20th percentile of the cells' top heights (m along e3)
  float body_floor = 0;                 // body = cells whose top reaches this (m along e3)
  float depth = 0;                      // of the origin from the viewpoint (m)

  bool onLattice(int index, int stride) const {
    return (index % width) % stride == 0 && (index / width) % stride == 0;
  }

  bool cell(const Eigen::Vector3f& p, int* index) const {
    const Eigen::Vector3f d = p - origin;
    const int x = static_cast<int>(std::floor((d.dot(e1) - s0) / res));
    const int y = static_cast<int>(std::floor((d.dot(e2) - t0) / res));
    if (x < 0 || y < 0 || x >= width || y >= height) return false;
    *index = y * width + x;
    return true;
  }
};

// The body's floor (m along e3) from the cloud's own heights: body_fraction of the relief
// (top - flange_level) above the flange level, but at most top - noise_band (a relief the
// depth noise cannot resolve leaves everything within the noise of the top in the body).
float bodyFloor(float top, float flange_level, float noise_band, double body_fraction);

// The grid of the cluster in its principal plane (PCA; the table normal when the thin
// axis is more than 60 deg off it), e3 oriented toward the viewpoint.
PlaneGrid buildGrid(const Cloud& cloud, const PlaneModel& table, const Eigen::Vector3f& viewpoint,
                    const SealAwareConfig& config);

// Radius search over the points bucketed by the grid's cells: the ball of radius r lies
// inside the cells within r of the query in the plane, so only those are scanned.
// Replaces a k-d tree (its build and its searches were ~8 % of a frame).
class CellNeighbours {
 public:
  CellNeighbours(const Cloud& cloud, const PlaneGrid& grid);
  // Indices of the points within radius of q, in the order of the cells' rows.
  void radiusSearch(const Eigen::Vector3f& q, float radius, std::vector<int>* out) const;

 private:
  const Cloud& cloud_;
  const PlaneGrid& grid_;
  std::vector<int> start_, points_;  // points of cell c: points_[start_[c] .. start_[c + 1])
  bool complete_ = true;             // false for a capped grid: search every point instead
};

}  // namespace seal
}  // namespace bag_perception
