#include "bag_perception/seal/config.h"

#include <cmath>
#include <sstream>

namespace bag_perception {

std::string validate(const SealAwareConfig& c) {
  std::ostringstream err;
  if (!(c.cup_radius > 0.0 && c.cup_radius <= 0.1))
    err << "seal_cup_radius must be in (0, 0.1] m, got " << c.cup_radius;
  else if (!(c.edge_pixels >= 0.0 && c.edge_pixels <= 20.0))
    err << "seal_edge_pixels must be in [0, 20] px, got " << c.edge_pixels;
  else if (!(c.grid_resolution >= 0.001 && c.grid_resolution <= 0.02))
    err << "seal_grid_resolution must be in [0.001, 0.02] m, got " << c.grid_resolution;
  else if (!(c.body_fraction > 0.0 && c.body_fraction < 1.0))
    err << "seal_body_fraction must be in (0, 1), got " << c.body_fraction;
  else if (c.candidate_stride < 1 || c.candidate_stride > 10)
    err << "seal_candidate_stride must be in [1, 10], got " << c.candidate_stride;
  else if (c.refine_candidates < 0 || c.refine_candidates > 1000)
    err << "seal_refine_candidates must be in [0, 1000], got " << c.refine_candidates;
  else if (c.rim_bins < 4 || c.rim_bins > 360)
    err << "seal_rim_bins must be in [4, 360], got " << c.rim_bins;
  else if (!(c.rim_band > 0.0 && c.rim_band < c.cup_radius))
    err << "seal_rim_band must be in (0, seal_cup_radius) m, got " << c.rim_band;
  else if (!(c.min_rim_coverage >= 0.0 && c.min_rim_coverage <= 1.0))
    err << "seal_min_rim_coverage must be in [0, 1], got " << c.min_rim_coverage;
  else if (!(c.max_rim_deviation > 0.0))
    err << "seal_max_rim_deviation must be > 0 m, got " << c.max_rim_deviation;
  else if (c.bag_priors < -1 || c.bag_priors > 1)
    err << "seal_bag_priors must be -1 (a bag when a detector box is given), 0 or 1, got " << c.bag_priors;
  else if (!(c.depth_noise >= 0.0 && c.depth_noise <= 0.05))
    err << "seal_depth_noise must be in [0, 0.05] 1/m, got " << c.depth_noise;
  else if (!(c.focal_px >= 50.0 && c.focal_px <= 5000.0))
    err << "seal_focal_px must be in [50, 5000] px, got " << c.focal_px;
  else if (!(c.max_perimeter_stretch > 0.0))
    err << "seal_max_perimeter_stretch must be > 0, got " << c.max_perimeter_stretch;
  else if (!(c.min_separation >= 0.0 && c.min_separation <= 0.2))
    err << "seal_min_separation must be in [0, 0.2] m, got " << c.min_separation;
  else if (!(c.max_interior_rise > 0.0))
    err << "seal_max_interior_rise must be > 0 m, got " << c.max_interior_rise;
  else if (!(c.max_hole_fraction >= 0.0 && c.max_hole_fraction <= 1.0))
    err << "seal_max_hole_fraction must be in [0, 1], got " << c.max_hole_fraction;
  else if (!(c.max_approach_angle > 0.0 && c.max_approach_angle <= M_PI / 2))
    err << "seal_max_approach_angle must be in (0, pi/2] rad, got " << c.max_approach_angle;
  else if (!(c.max_approach_tilt >= 0.0 && c.max_approach_tilt <= 0.5))
    err << "seal_max_approach_tilt must be in [0, 0.5] rad, got " << c.max_approach_tilt;
  else if (!(c.max_support_angle > 0.0 && c.max_support_angle <= M_PI / 2))
    err << "seal_max_support_angle must be in (0, pi/2] rad, got " << c.max_support_angle;
  else if (!(c.moment_arm_scale > 0.0))
    err << "seal_moment_arm_scale must be > 0 m, got " << c.moment_arm_scale;
  else if (!(c.box_centre_weight >= 0.0 && c.box_centre_weight <= 1.0))
    err << "seal_box_centre_weight must be in [0, 1], got " << c.box_centre_weight;
  else if (!(c.support_min_fraction > 0.0 && c.support_min_fraction <= 1.0))
    err << "seal_support_min_fraction must be in (0, 1], got " << c.support_min_fraction;
  else if (!(c.support_clearance > 0.0 && c.support_clearance <= 0.1))
    err << "seal_support_clearance must be in (0, 0.1] m, got " << c.support_clearance;
  else if (!(c.cluster_tolerance > 0.0 && c.cluster_tolerance <= 0.2))
    err << "seal_cluster_tolerance must be in (0, 0.2] m, got " << c.cluster_tolerance;
  else if (!(c.weight_seal >= 0.0 && c.weight_hold >= 0.0 && c.weight_angle >= 0.0))
    err << "seal_weight_seal, seal_weight_hold and seal_weight_angle must be >= 0";
  return err.str();
}

}  // namespace bag_perception
