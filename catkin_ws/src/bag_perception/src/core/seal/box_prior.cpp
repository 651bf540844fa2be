#include "bag_perception/seal/box_prior.h"

#include <cmath>
#include <string>

namespace bag_perception {

namespace {

// Every 8th pixel in both directions: thousands of pixels fix four numbers.
constexpr int kIntrinsicsStride = 8;
constexpr int kMinIntrinsicsPixels = 10;

bool isFinite(const Point& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// u = fx * (x/z) + cx and v = fy * (y/z) + cy by least squares over a pixel lattice.
void fitIntrinsics(const Cloud& organized, BoxPrior* prior) {
  double sx = 0, sxx = 0, su = 0, sxu = 0, sy = 0, syy = 0, sv = 0, syv = 0;
  int n = 0;
  for (int v = 0; v < static_cast<int>(organized.height); v += kIntrinsicsStride) {
    for (int u = 0; u < static_cast<int>(organized.width); u += kIntrinsicsStride) {
      const Point& p = organized.at(u, v);
      if (!isFinite(p) || !(p.z > 0)) continue;
      const double a = p.x / p.z, b = p.y / p.z;
      sx += a; sxx += a * a; su += u; sxu += a * u;
      sy += b; syy += b * b; sv += v; syv += b * v;
      ++n;
    }
  }
  const double dx = n * sxx - sx * sx, dy = n * syy - sy * sy;
  if (n < kMinIntrinsicsPixels || dx < 1e-12 || dy < 1e-12) {
    throw PerceptionError(ErrorCode::kNotOrganized, "too few valid pixels to fit the camera intrinsics");
  }
  prior->fx = static_cast<float>((n * sxu - sx * su) / dx);
  prior->cx = static_cast<float>((su - prior->fx * sx) / n);
  prior->fy = static_cast<float>((n * syv - sy * sv) / dy);
  prior->cy = static_cast<float>((sv - prior->fy * sy) / n);
}

}  // namespace

BoxPrior makeBoxPrior(const Cloud& organized, const PixelBox& box) {
  if (!organized.isOrganized() || organized.width < 2) {
    throw PerceptionError(ErrorCode::kNotOrganized, "seal_aware's detector box needs the organized cloud");
  }
  BoxPrior prior;
  fitIntrinsics(organized, &prior);
  prior.box = box;
  BoxGraspConfig lookup;
  lookup.min_normal_points = 3;
  try {
    prior.centre = boxCentreGrasp(organized, box, lookup).candidate.position;
  } catch (const PerceptionError& e) {
    if (e.code() != ErrorCode::kNoCandidate) throw;
    throw PerceptionError(ErrorCode::kNoValidPixel, std::string("box centre: ") + e.what());
  }
  return prior;
}

namespace seal {

bool footprintInsideBox(const BoxPrior& prior, const Eigen::Vector3f& p, float radius) {
  if (!(p.z() > 0.0f)) return false;
  const float u = prior.fx * p.x() / p.z() + prior.cx;
  const float v = prior.fy * p.y() / p.z() + prior.cy;
  const float ru = prior.fx * radius / p.z(), rv = prior.fy * radius / p.z();
  return u - ru >= prior.box.xmin && u + ru <= prior.box.xmax && v - rv >= prior.box.ymin &&
         v + rv <= prior.box.ymax;
}

}  // namespace seal
}  // namespace bag_perception
