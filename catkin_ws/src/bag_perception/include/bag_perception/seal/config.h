// seal_aware's parameters (the seal_* entries of parameters.cpp) and their check.
#pragma once

#include <string>

namespace bag_perception {

struct SealAwareConfig {
  // Cup rim radius (m): the paper's 50 mm cup.
  double cup_radius = 0.025;
  // The footprint (cup_radius + the outline margin) must lie inside the outline and the
  // body. The margin is the outline's own uncertainty from the sensor (seal/noise.h,
  // outlineMargin): a depth silhouette is placed to about a pixel either way (the mixed
  // pixels at a depth edge), so edge_pixels pixel footprints z / focal_px at the cluster's
  // depth z, less the half cell by which the distances already fall short (they run to
  // the centre of the outermost inside cell). 2 px at 0.55-0.65 m is 2.5-2.9 mm: a margin
  // of 0-0.4 mm on the 5 mm grid, 4 mm at 1.5 m.
  double edge_pixels = 2.0;
  // Cell edge (m) of the outline grid in the bag's principal plane.
  double grid_resolution = 0.005;
  // Body = cells whose top rises at least body_fraction of the cluster's own relief above
  // its flange level (seal/grid.h, bodyFloor): the relief is the top (95th percentile of
  // the point heights along the plane normal) less the flange level (20th percentile of
  // the cells' top heights: the seam flange around the body is a quarter to a third of a
  // bag's cells; tubing and ports hanging below it are fewer). Measured per cloud, so it
  // holds for any dome height: 0.5 puts the floor midway, a 50 mm bag keeps its upper
  // 25 mm, a 15 mm dome its flat top. A floor within 3 sigma_z of the top (a relief the
  // depth noise cannot resolve) drops to top - 3 sigma_z: a flange 10 mm below a flat top
  // at 0.8 m lies 3.3 mm under it. The body's slopes are left to the rim checks. A bag
  // prior: only applied (the port_or_seam check) where bag_priors says the object is a bag.
  double body_fraction = 0.5;
  // Whether the object is a blood bag, so that the bag priors hold (port_or_seam: cells
  // below the body floor are the seam flange and ports; a carton or box seen obliquely has faces
  // that low): 1 = a bag, 0 = not a bag, -1 = a bag exactly when a detector box comes with
  // the frame (bag_detector_py detects bags). The detector box's own priors (the footprint
  // inside the box, its centre in the centre of mass) apply with a box only, hence to bags.
  int bag_priors = -1;
  // Candidates: the points of every n-th grid cell in both directions (1 = every point;
  // 2 = a 10 mm lattice at the default 5 mm grid, a quarter of the rim projections).
  int candidate_stride = 2;
  // Then every point between the lattice nodes around the best refine_candidates of the
  // lattice (0 = lattice only): a patch that seals can be narrower than the lattice.
  int refine_candidates = 8;
  // Rim projection: angular bins and half width (m) of the rim annulus.
  int rim_bins = 24;
  double rim_band = 0.004;
  // Hard seal limits of a stiff-lipped cup (2.5 mm lip compliance, 5 mm interior
  // clearance, 10 % perimeter stretch: Dex-Net 3.0 / SuctionNet), less a margin for the
  // depth noise left after voxel averaging. Deliberately stricter than a bellows cup
  // needs: a patch that passes these seals on any cup of the kind. Frozen values, tuned on
  // dev seeds only: fraction of rim bins with a
  // point, largest rim deviation from the rim plane (per-bin means), highest interior
  // cell above that plane, largest stretch between neighbouring rim bins, fraction of
  // empty interior cells (holes).
  double min_rim_coverage = 0.9;
  double max_rim_deviation = 0.002;
  double max_interior_rise = 0.004;
  double max_perimeter_stretch = 0.08;
  double max_hole_fraction = 0.2;
  // The depth sensor's noise model, which widens the deviation, rise and stretch limits at
  // each candidate's depth (seal/noise.h): per-pixel sigma_z = depth_noise * z^2 (m, z in
  // m: a stereo or structured-light depth is a disparity, whose error grows as z^2), and
  // the focal length (px) that sets how many pixels a rim bin averages. Defaults: Intel's
  // D435 RMS error z^2 * subpixel / (f * baseline) = 0.08 / (447 px * 0.05 m) at 848x480
  // (Intel, "Tuning depth cameras for best performance"); a Kinect v1 (f ~ 525-580 px) is
  // ~1.4e-3..1.9e-3 1/m in 0.5-3 m (Khoshelham & Elberink, Sensors 2012; Nguyen, Izadi &
  // Lovell, 3DIMPVT 2012). 0 = the limits as they are.
  double depth_noise = 3.6e-3;
  double focal_px = 447.0;
  // Largest angle (rad) between the rim plane's normal and the table normal.
  double max_approach_angle = 0.70;
  // Largest angle (rad) between the approach and the support's normal (the removed
  // support plane, else the bag's principal plane): the push of the cup's spring
  // tangential to the support slides the bag once tan(angle) exceeds about the bag's
  // friction on its support (0.1-0.3 for wet frozen PVC, DESIGN.md).
  double max_support_angle = 0.52;
  // The approach is the rim plane's normal turned toward the table normal by up to this
  // (rad): a retractable cup seats within ~20-30 deg of the surface (catalogues), and
  // 15 deg of turn stretches the rim by 3.5 % (the stretch check sees it). The seal_aware
  // presets set 0: a turned cup has less angular tolerance left for the bag's rocking
  // under the push (README, "Predicted seal").
  double max_approach_tilt = 0.26;
  // Moment arm (m) that costs 1 in the hold term (distance from the centre of mass).
  double moment_arm_scale = 0.06;
  // Weight of the detector box centre in the centre-of-mass estimate (0..1).
  double box_centre_weight = 0.5;
  // A plane holding this fraction of the cluster with the rest on its camera side is a
  // support (tilting platform) and is removed with what lies within support_clearance.
  double support_min_fraction = 0.2;
  double support_clearance = 0.01;
  double cluster_tolerance = 0.02;
  // Ranked list: after the best, each next candidate lies at least min_separation (m)
  // from every one listed before it (then the rest in score order), so that a seal
  // retry tries another patch of the surface, not the neighbour of the one that failed.
  double min_separation = 0.015;
  // Ranking = weight_seal*seal + weight_hold*hold + weight_angle*angle (lower is better).
  double weight_seal = 1.0;
  double weight_hold = 1.0;
  double weight_angle = 0.5;
};

// Empty string when valid, otherwise a message naming the offending seal_* parameter.
std::string validate(const SealAwareConfig& config);

}  // namespace bag_perception
