// seal_aware (beyond the paper): candidates whose whole cup footprint lies on the
// bag's body, scored by the predicted seal (the cup rim projected onto the observed
// surface), the predicted hold (moment arm to the centre of mass) and the approach angle,
// with the ports and seam flange rejected by geometry (and a detector box when present).
// Returns a ranked list with the reasons behind every score.
#pragma once

#include <string>
#include <vector>

#include "bag_perception/box_grasp.h"
#include "bag_perception/normals.h"
#include "bag_perception/strategies.h"
#include "bag_perception/types.h"

namespace bag_perception {

struct SealAwareConfig {
  // Cup rim radius (m): the paper's 50 mm cup.
  double cup_radius = 0.025;
  // The footprint (cup_radius + edge_margin) must lie inside the outline and the body.
  // 0 by default: both distances already run to the centre of the outermost inside cell
  // (half a cell short), and a rim that leaves the bag loses coverage and planarity; a
  // 5 mm margin rejected small-bag patches that seal.
  double edge_margin = 0.0;
  // Cell edge (m) of the outline grid in the bag's principal plane.
  double grid_resolution = 0.005;
  // Body = cells within body_drop (m) of the bag's top (95th height percentile along
  // the plane normal); the seam flange and ports lie lower (a frozen 500 ml bag's top is
  // 30-40 mm above its flange). The body's slopes are left to the rim checks.
  double body_drop = 0.02;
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
  // Largest angle (rad) between the rim plane's normal and the table normal.
  double max_approach_angle = 0.70;
  // Largest angle (rad) between the approach and the support's normal (the removed
  // support plane, else the bag's principal plane): the push of the cup's spring
  // tangential to the support slides the bag once tan(angle) exceeds about the bag's
  // friction on its support (0.1-0.3 for wet frozen PVC, DESIGN.md).
  double max_support_angle = 0.52;
  // The approach is the rim plane's normal turned toward the table normal by up to this
  // (rad): a retractable cup seats within ~20-30 deg of the surface (catalogues), and
  // 15 deg of turn stretches the rim by 3.5 % (the stretch check sees it).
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

std::string validate(const SealAwareConfig& config);

// What a detector adds: the box (pixels) with the camera intrinsics to project into it,
// and the 3D point at its centre pixel.
struct BoxPrior {
  PixelBox box;
  float fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
};

// Intrinsics fitted to the organized cloud (u = fx x/z + cx, least squares) and the box
// centre point (nearest valid pixel). Throws like boxCentreGrasp's pixel lookup, or
// kNotOrganized when the cloud cannot give intrinsics.
BoxPrior makeBoxPrior(const Cloud& organized, const PixelBox& box);

struct SealAwareTerms {
  bool valid = false;
  std::string reasons;            // why rejected / the numbers behind the score
  float boundary_distance = 0;    // m, footprint centre to the projected outline
  float body_distance = 0;        // m, to the nearest low (flange / port) or outside cell
  float rim_coverage = 0;         // fraction of rim bins holding a point
  float rim_rms = 0;              // m, rim points about their plane
  float rim_max_deviation = 0;    // m
  float perimeter_stretch = 0;    // largest rim stretch between neighbouring bins
  float hole_fraction = 0;        // empty interior cells
  float interior_rise = 0;        // m, highest interior point above the rim plane
  float approach_angle = 0;       // rad, rim-plane normal vs table normal
  float support_angle = 0;        // rad, rim-plane normal vs the support's normal
  float moment_arm = 0;           // m, horizontal distance to the centre of mass
  float seal_cost = 0, hold_cost = 0, angle_cost = 0, total = 0;
};

struct SealAwareResult {
  std::vector<GraspCandidate> candidates;  // ranked: valid first, then by total
  std::vector<SealAwareTerms> terms;       // same order
  Cloud::Ptr body_cloud;                   // the cluster after support removal
  Eigen::Vector3f centre_of_mass = Eigen::Vector3f::Zero();
  Eigen::Vector3f support_normal = Eigen::Vector3f::Zero();  // toward the camera
  bool support_removed = false;
  int evaluated = 0;  // candidates whose rim was projected (every search pass)
  float turn_scale = 1.0f;  // of max_approach_tilt in the pass that gave the list (1, 0.5, 0)
  StageTimings timings;
};

// Grid pieces, exposed for tests. A mask is row-major, width*height, 1 = inside.
// Euclidean distance (in cells) from each cell to the nearest outside cell (or the grid
// border, which counts as outside); 0 for outside cells.
std::vector<float> distanceToOutside(const std::vector<unsigned char>& mask, int width, int height);

struct RimProjection {
  float coverage = 0, rms = 0, max_deviation = 0, hole_fraction = 1, interior_rise = 0, perimeter_stretch = 0;
  Eigen::Vector3f plane_normal = Eigen::Vector3f::UnitZ();  // rim plane, oriented like `normal`
  int rim_points = 0;
};
// Projects the rim (radius, band, bins) centred on `centre` with axis `normal` onto
// the points (indices = a neighbourhood of centre).
RimProjection projectRim(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& centre,
                         const Eigen::Vector3f& normal, const SealAwareConfig& config);

// The strategy on the preprocessed bag cluster. box may be null.
SealAwareResult sealAwareGrasps(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table,
                                const NormalConfig& normals, const ScoringConfig& scoring,
                                const SealAwareConfig& config, const BoxPrior* box = nullptr);

}  // namespace bag_perception
