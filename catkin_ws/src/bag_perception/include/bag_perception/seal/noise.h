// The depth noise seal_aware's rim checks see at a candidate, from the sensor's noise
// model, and the seal limits widened by it: a flat face far from the camera must not read
// as a rim the cup cannot seal.
#pragma once

#include <Eigen/Core>

#include "bag_perception/seal/config.h"

namespace bag_perception {
namespace seal {

struct SealTolerances {
  float bin_noise = 0;  // m, standard deviation of one rim bin's mean height
  float rim_deviation = 0, interior_rise = 0, perimeter_stretch = 0;  // the limits applied
};

// sigma_z = depth_noise * z^2 per pixel at the footprint centre's depth z (along the cloud
// frame's z: an optical frame, as every organized cloud of the nodelets and grasp_cli);
// a rim bin (or interior cell) of area A on a surface whose normal is theta off the line
// of sight holds A f^2 cos(theta) / z^2 pixels (at least one), and its mean height their
// mean. Each limit L becomes sqrt(L^2 + (k sigma)^2), k = 3: the seal limits are what the
// lip bridges, the measured deviation is that plus the noise; the stretch limit widens by
// the noise of the height step between two bins. depth_noise = 0 leaves the limits.
// The depth along the line of sight from viewpoint to p (its z in an optical frame, else
// the distance).
double depthFrom(const Eigen::Vector3f& viewpoint, const Eigen::Vector3f& p);

// Per-pixel depth noise sigma_z = depth_noise * z^2 (m) at depth z (0 where z is not
// positive and finite).
double depthSigma(const SealAwareConfig& config, double z);

// The height difference (m) the depth noise cannot resolve at depth z: the same 3 sigma_z
// the seal limits absorb.
double noiseBand(const SealAwareConfig& config, double z);

// The margin (m) the footprint needs beyond the cup radius at depth z: edge_pixels pixel
// footprints z / focal_px, less the half grid cell by which the outline and body distances
// fall short already; never negative.
double outlineMargin(const SealAwareConfig& config, double z);

SealTolerances sealTolerances(const SealAwareConfig& config, const Eigen::Vector3f& centre,
                              const Eigen::Vector3f& axis, const Eigen::Vector3f& viewpoint, int interior_cells);

}  // namespace seal
}  // namespace bag_perception
