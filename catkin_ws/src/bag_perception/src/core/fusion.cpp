#include "bag_perception/fusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace bag_perception {

bool parseFusionMethod(const std::string& name, FusionMethod* method) {
  if (name == "median") *method = FusionMethod::kMedian;
  else if (name == "mean") *method = FusionMethod::kMean;
  else return false;
  return true;
}

std::string validate(const FusionConfig& c) {
  std::ostringstream err;
  if (c.frames < 1 || c.frames > 100) err << "fusion_frames must be in [1, 100], got " << c.frames;
  else if (c.min_valid < 0 || c.min_valid > c.frames)
    err << "fusion_min_valid must be in [0, fusion_frames], got " << c.min_valid;
  return err.str();
}

Cloud::Ptr fuseFrames(const std::vector<Cloud::ConstPtr>& frames, const FusionConfig& config) {
  const std::string problem = validate(config);
  if (!problem.empty()) throw PerceptionError(ErrorCode::kBadConfig, problem);
  if (frames.empty()) throw PerceptionError(ErrorCode::kEmptyInput, "no frames to fuse");
  const Cloud& first = *frames.front();
  for (const auto& f : frames) {
    if (!f->isOrganized() || f->width != first.width || f->height != first.height) {
      throw PerceptionError(ErrorCode::kNotOrganized, "depth fusion needs organized clouds of one size");
    }
  }
  if (frames.size() == 1) return Cloud::Ptr(new Cloud(first));
  const int n = static_cast<int>(frames.size());
  const int needed = config.min_valid > 0 ? std::min(config.min_valid, n) : n / 2 + 1;
  Cloud::Ptr out(new Cloud(first.width, first.height));
  out->header = frames.back()->header;
  out->is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> depth;
  depth.reserve(n);
  for (std::size_t i = 0; i < first.size(); ++i) {
    depth.clear();
    int reference = -1;
    for (int k = 0; k < n; ++k) {
      const Point& p = frames[k]->points[i];
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z > 0.0f) {
        depth.push_back(p.z);
        if (reference < 0) reference = k;
      }
    }
    Point& q = out->points[i];
    if (static_cast<int>(depth.size()) < needed) {
      q.x = q.y = q.z = nan;
      continue;
    }
    float z = 0.0f;
    if (config.method == FusionMethod::kMean) {
      for (float d : depth) z += d;
      z /= static_cast<float>(depth.size());
    } else {
      const std::size_t m = depth.size() / 2;
      std::nth_element(depth.begin(), depth.begin() + m, depth.end());
      z = depth[m];
      if (depth.size() % 2 == 0) z = 0.5f * (z + *std::max_element(depth.begin(), depth.begin() + m));
    }
    const Point& r = frames[reference]->points[i];
    const float scale = z / r.z;
    q.x = r.x * scale;
    q.y = r.y * scale;
    q.z = z;
  }
  return out;
}

Cloud::Ptr TemporalFusion::push(const Cloud::ConstPtr& cloud) {
  if (!window_.empty() && (window_.back()->width != cloud->width || window_.back()->height != cloud->height)) {
    window_.clear();
  }
  window_.push_back(cloud);
  while (static_cast<int>(window_.size()) > config_.frames) window_.pop_front();
  return fuseFrames(std::vector<Cloud::ConstPtr>(window_.begin(), window_.end()), config_);
}

}  // namespace bag_perception
