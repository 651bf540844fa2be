#include "bag_perception/box_grasp.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <sstream>

namespace bag_perception {

namespace {

bool isFinite(const Point& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Clips the box to the image; throws when nothing of it is left.
PixelBox clipToImage(const PixelBox& box, int width, int height) {
  if (box.xmax < box.xmin || box.ymax < box.ymin) {
    std::ostringstream msg;
    msg << "box [" << box.xmin << "," << box.ymin << "," << box.xmax << "," << box.ymax
        << "] is empty (max < min)";
    throw PerceptionError(ErrorCode::kBoxOutsideImage, msg.str());
  }
  PixelBox c{std::max(box.xmin, 0), std::max(box.ymin, 0), std::min(box.xmax, width - 1),
             std::min(box.ymax, height - 1)};
  if (c.xmax < c.xmin || c.ymax < c.ymin) {
    std::ostringstream msg;
    msg << "box [" << box.xmin << "," << box.ymin << "," << box.xmax << "," << box.ymax
        << "] lies outside the " << width << "x" << height << " image";
    throw PerceptionError(ErrorCode::kBoxOutsideImage, msg.str());
  }
  return c;
}

}  // namespace

std::string validate(const BoxGraspConfig& c) {
  std::ostringstream err;
  if (!(c.normal_radius > 0.0 && c.normal_radius <= 0.2))
    err << "normal_radius must be in (0, 0.2] m, got " << c.normal_radius;
  else if (c.normal_window_px < 1 || c.normal_window_px > 200)
    err << "normal_window_px must be in [1, 200], got " << c.normal_window_px;
  else if (c.min_normal_points < 3)
    err << "min_normal_points must be >= 3, got " << c.min_normal_points;
  return err.str();
}

BoxGraspResult boxCentreGrasp(const Cloud& organized, const PixelBox& box,
                              const BoxGraspConfig& config) {
  const std::string problem = validate(config);
  if (!problem.empty()) throw PerceptionError(ErrorCode::kBadConfig, problem);
  if (!organized.isOrganized() || organized.width == 0) {
    throw PerceptionError(ErrorCode::kNotOrganized,
                          "yolo_box needs an organized cloud (height > 1), got " +
                              std::to_string(organized.width) + "x" + std::to_string(organized.height));
  }
  const int width = static_cast<int>(organized.width);
  const int height = static_cast<int>(organized.height);
  const PixelBox clipped = clipToImage(box, width, height);

  BoxGraspResult result;
  result.centre_u = (clipped.xmin + clipped.xmax) / 2;
  result.centre_v = (clipped.ymin + clipped.ymax) / 2;

  // Nearest valid pixel to the centre, searched over the whole box (exact, and a box is
  // a few 10k pixels at most).
  long best = std::numeric_limits<long>::max();
  for (int v = clipped.ymin; v <= clipped.ymax; ++v) {
    for (int u = clipped.xmin; u <= clipped.xmax; ++u) {
      if (!isFinite(organized.at(u, v))) continue;
      const long du = u - result.centre_u, dv = v - result.centre_v;
      if (du * du + dv * dv < best) {
        best = du * du + dv * dv;
        result.pixel_u = u;
        result.pixel_v = v;
      }
    }
  }
  if (result.pixel_u < 0) {
    throw PerceptionError(ErrorCode::kNoValidPixel, "no valid depth inside the box");
  }

  const Eigen::Vector3f centre = organized.at(result.pixel_u, result.pixel_v).getVector3fMap();
  const float r2 = static_cast<float>(config.normal_radius * config.normal_radius);
  std::vector<int> neighbours;
  const int w = config.normal_window_px;
  for (int v = std::max(0, result.pixel_v - w); v <= std::min(height - 1, result.pixel_v + w); ++v) {
    for (int u = std::max(0, result.pixel_u - w); u <= std::min(width - 1, result.pixel_u + w); ++u) {
      const Point& p = organized.at(u, v);
      if (isFinite(p) && (p.getVector3fMap() - centre).squaredNorm() <= r2) {
        neighbours.push_back(v * width + u);
      }
    }
  }
  Eigen::Vector3f normal;
  float curvature = 0.0f;
  if (static_cast<int>(neighbours.size()) < config.min_normal_points ||
      !fitPlanePca(organized, neighbours, &normal, &curvature)) {
    throw PerceptionError(ErrorCode::kNoCandidate,
                          "only " + std::to_string(neighbours.size()) +
                              " valid points within normal_radius of the box centre (min_normal_points=" +
                              std::to_string(config.min_normal_points) + ")");
  }
  result.candidate.position = centre;
  result.candidate.normal = orientToward(normal, centre, config.viewpoint);
  result.candidate.score = curvature;
  result.candidate.neighbours = static_cast<int>(neighbours.size());
  return result;
}

std::optional<PixelBox> boxGraspRegion(const PixelBox& box, int width, int height, const BoxGraspConfig& config) {
  if (box.xmax < box.xmin || box.ymax < box.ymin) return std::nullopt;
  const int w = config.normal_window_px;
  // 64-bit: a box bound may be near the int range (checked boxes only promise that).
  const auto clip = [](long v, int hi) { return static_cast<int>(std::clamp(v, 0L, static_cast<long>(hi - 1))); };
  if (box.xmax < 0 || box.ymax < 0 || box.xmin >= width || box.ymin >= height) return std::nullopt;
  return PixelBox{clip(static_cast<long>(std::max(box.xmin, 0)) - w, width),
                  clip(static_cast<long>(std::max(box.ymin, 0)) - w, height),
                  clip(static_cast<long>(std::min(box.xmax, width - 1)) + w, width),
                  clip(static_cast<long>(std::min(box.ymax, height - 1)) + w, height)};
}

PixelBox relativeTo(const PixelBox& box, const PixelBox& region) {
  const auto shift = [](int v, int by) {
    return static_cast<int>(std::clamp(static_cast<long>(v) - by, static_cast<long>(INT_MIN), static_cast<long>(INT_MAX)));
  };
  return {shift(box.xmin, region.xmin), shift(box.ymin, region.ymin), shift(box.xmax, region.xmin),
          shift(box.ymax, region.ymin)};
}

}  // namespace bag_perception
