#include "bag_perception/seal/noise.h"

#include <algorithm>
#include <cmath>

namespace bag_perception {
namespace seal {

namespace {

// Standard deviations of noise the limits absorb: a bin mean of a flat face exceeds it with
// probability 0.27 %, so one of 24 bins in ~6 % of rims.
constexpr double kNoiseSigmas = 3.0;
// Surfaces seen more obliquely than this count as seen at it (cos 80 deg).
constexpr double kMinCosIncidence = 0.17;
// The interior cells when the rim projection did not count them.
constexpr int kNominalInteriorCells = 16;

// Standard deviation (m) of the mean depth over a patch of `area` (m^2) at depth z.
double patchNoise(const SealAwareConfig& c, double z, double cos_incidence, double area) {
  const double sigma_z = depthSigma(c, z);
  const double pixels = std::max(1.0, area * c.focal_px * c.focal_px * cos_incidence / (z * z));
  return sigma_z / std::sqrt(pixels);
}

double widened(double limit, double noise) { return std::sqrt(limit * limit + kNoiseSigmas * kNoiseSigmas * noise * noise); }

}  // namespace

double depthFrom(const Eigen::Vector3f& viewpoint, const Eigen::Vector3f& p) {
  const Eigen::Vector3d ray = (p - viewpoint).cast<double>();
  return ray.z() > 0.0 ? ray.z() : ray.norm();
}

double depthSigma(const SealAwareConfig& c, double z) {
  return std::isfinite(z) && z > 0.0 ? c.depth_noise * z * z : 0.0;
}

double noiseBand(const SealAwareConfig& c, double z) { return kNoiseSigmas * depthSigma(c, z); }

double outlineMargin(const SealAwareConfig& c, double z) {
  if (!(std::isfinite(z) && z > 0.0)) return 0.0;
  return std::max(0.0, c.edge_pixels * z / c.focal_px - 0.5 * c.grid_resolution);
}

SealTolerances sealTolerances(const SealAwareConfig& c, const Eigen::Vector3f& centre, const Eigen::Vector3f& axis,
                              const Eigen::Vector3f& viewpoint, int interior_cells) {
  const Eigen::Vector3d ray = (centre - viewpoint).cast<double>();
  const double z = depthFrom(viewpoint, centre);
  const double cos_incidence =
      std::max(kMinCosIncidence, std::abs(axis.cast<double>().normalized().dot(ray.normalized())));
  const double R = c.cup_radius, band = c.rim_band;
  const double bin_area = 2.0 * band * 2.0 * M_PI * R / c.rim_bins;
  const int cells = interior_cells > 0 ? interior_cells : kNominalInteriorCells;
  const double cell_area = M_PI * std::pow(std::max(R - band, 0.0), 2) / cells;
  const double bin_noise = std::isfinite(z) && z > 0.0 ? patchNoise(c, z, cos_incidence, bin_area) : 0.0;
  const double cell_noise = std::isfinite(z) && z > 0.0 ? patchNoise(c, z, cos_incidence, cell_area) : 0.0;
  SealTolerances t;
  t.bin_noise = static_cast<float>(bin_noise);
  t.rim_deviation = static_cast<float>(widened(c.max_rim_deviation, bin_noise));
  t.interior_rise = static_cast<float>(widened(c.max_interior_rise, cell_noise));
  // The stretch limit as a height step between neighbouring bins (chord c: step
  // c sqrt((1 + s)^2 - 1)), widened by the noise of a difference of two bin means.
  const double chord = 2.0 * R * std::sin(M_PI / c.rim_bins);
  const double s = c.max_perimeter_stretch;
  const double step = widened(chord * std::sqrt((1.0 + s) * (1.0 + s) - 1.0), std::sqrt(2.0) * bin_noise);
  t.perimeter_stretch = static_cast<float>(std::sqrt(1.0 + (step / chord) * (step / chord)) - 1.0);
  return t;
}

}  // namespace seal
}  // namespace bag_perception
