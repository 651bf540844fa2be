// Depth fusion: the last N organized clouds of a static view fused pixel by
// pixel before preprocessing, to beat down the D435's per-frame depth noise.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "bag_perception/types.h"

namespace bag_perception {

enum class FusionMethod { kMedian, kMean };

// median | mean
bool parseFusionMethod(const std::string& name, FusionMethod* method);

struct FusionConfig {
  // Frames fused (1 = off: the cloud passes unchanged).
  int frames = 1;
  // A pixel needs this many valid samples among the frames, else it is NaN (0 = a
  // majority, frames / 2 + 1).
  int min_valid = 0;
  FusionMethod method = FusionMethod::kMedian;
};

std::string validate(const FusionConfig& config);

// Per pixel: the median (or mean) depth along the pixel's ray over the valid samples;
// the fused point is a valid sample scaled to that depth (a D435 pixel's ray is fixed).
// Every frame must be organized with the same size; throws kNotOrganized otherwise,
// kEmptyInput for no frames.
Cloud::Ptr fuseFrames(const std::vector<Cloud::ConstPtr>& frames, const FusionConfig& config);

// Sliding window over a stream: push() returns the fusion of the last `frames` clouds
// (fewer while it fills up). A change of image size restarts the window.
class TemporalFusion {
 public:
  explicit TemporalFusion(const FusionConfig& config) : config_(config) {}
  Cloud::Ptr push(const Cloud::ConstPtr& cloud);
  std::size_t size() const { return window_.size(); }

 private:
  FusionConfig config_;
  std::deque<Cloud::ConstPtr> window_;
};

}  // namespace bag_perception
