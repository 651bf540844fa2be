#include <algorithm>
#include <cmath>

#include "bag_perception/seal/grid.h"

namespace bag_perception {
namespace seal {

CellNeighbours::CellNeighbours(const Cloud& cloud, const PlaneGrid& grid) : cloud_(cloud), grid_(grid) {
  const int cells = grid.width * grid.height;
  std::vector<int> cell_of(cloud.size(), -1);
  start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    int c;
    if (grid.cell(cloud.points[i].getVector3fMap(), &c)) {
      cell_of[i] = c;
      ++start_[c + 1];
    } else {
      complete_ = false;  // a capped grid: search every point instead
    }
  }
  for (int c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  points_.resize(start_[cells]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cell_of[i] >= 0) points_[fill[cell_of[i]]++] = static_cast<int>(i);
  }
}

void CellNeighbours::radiusSearch(const Eigen::Vector3f& q, float radius, std::vector<int>* out) const {
  out->clear();
  const float r2 = radius * radius;
  if (!complete_) {
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
      if ((cloud_.points[i].getVector3fMap() - q).squaredNorm() <= r2) out->push_back(static_cast<int>(i));
    }
    return;
  }
  const Eigen::Vector3f d = q - grid_.origin;
  const float s = d.dot(grid_.e1) - grid_.s0, t = d.dot(grid_.e2) - grid_.t0;
  const int x0 = std::max(0, static_cast<int>(std::floor((s - radius) / grid_.res)));
  const int x1 = std::min(grid_.width - 1, static_cast<int>(std::floor((s + radius) / grid_.res)));
  const int y0 = std::max(0, static_cast<int>(std::floor((t - radius) / grid_.res)));
  const int y1 = std::min(grid_.height - 1, static_cast<int>(std::floor((t + radius) / grid_.res)));
  for (int y = y0; y <= y1; ++y) {
    for (int k = start_[y * grid_.width + x0]; k < start_[y * grid_.width + x1 + 1]; ++k) {
      const int i = points_[k];
      if ((cloud_.points[i].getVector3fMap() - q).squaredNorm() <= r2) out->push_back(i);
    }
  }
}

}  // namespace seal
}  // namespace bag_perception
