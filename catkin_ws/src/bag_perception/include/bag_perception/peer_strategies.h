// The field's two best-known analytic suction planners, from their published definitions,
// scaled to the paper's 50 mm cup on a 5 mm voxel cloud (README, "Peer strategies"):
//  - suctionnet: SuctionNet-1Billion's analytic score (Cao et al., RA-L 2021): seal = fit x
//    deform over the cup's rim, times wrench from gravity on the bag's centroid;
//  - planarity_centroid: Dex-Net 3.0's classical baseline (Mahler et al., ICRA 2018): the
//    most planar candidates, ranked by distance to the object's centroid.
// Both look at each contact's cup patch: the points within the cup radius (query_radius)
// and the plane fitted to them, whose normal is the approach (toward the camera).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bag_perception/bag_mass.h"
#include "bag_perception/grasp_strategy.h"
#include "bag_perception/types.h"

namespace bag_perception {

struct SuctionNetConfig {
  // Angular bins of the rim. Published: 72 at r = 10 mm on a dense cloud; here each bin must
  // hold a 5 mm voxel: an arc of 2 voxels (10 mm) on the 25 mm rim, 2 pi 25 / 10 ~ 16.
  int rim_bins = 16;
  // m: half width of the rim annulus, one voxel each way: a voxel's centroid lies anywhere
  // in its 5 mm cube, so with half a voxel a bin falls between centroids on oblique or
  // distant faces (the milk capture at 1.6 m); one voxel always holds the nearest row.
  double rim_band = 0.005;
  // m: a point inside the rim this far above the contact fails the seal. Published 5 mm at
  // r = 10 mm, scaled with the rim radius (a geometrically similar cup): 12.5 mm.
  double max_interior_rise = 0.0125;
  // 1/m^2: fit = exp(-fit_scale x variance of the bins' heights). Published 1e5 at r = 10 mm;
  // a surface's height spread over the rim grows with r, its variance with r^2: 1e5 (10/25)^2.
  double fit_scale = 1.6e4;
  // N/m: wrench = 1 - min(torque / (k pi r), 1). Published k = 15.6; the formula scales the
  // limit with r itself (0.49 N m at 10 mm, 1.23 N m at 25 mm).
  double wrench_k = 15.6;
};

std::string validate(const SuctionNetConfig& config);

struct PlanarityCentroidConfig {
  // Candidates whose approach-plane residual is at or below this percentile of all
  // candidates' residuals count as planar (Dex-Net 3.0: the most planar quarter).
  double planarity_percentile = 25.0;
};

std::string validate(const PlanarityCentroidConfig& config);

// One contact's cup patch: the plane fitted (PCA) to the points within the cup radius.
struct CupPatch {
  int index = -1;  // the contact point in the cloud
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, toward the viewpoint
  float residual = 0.0f;  // mean squared distance of those points to the plane (m^2)
  int points = 0;         // points within the cup radius
  const std::vector<int>* reach = nullptr;  // indices within radius + margin (valid in the visit)
};

// The cup patches of one cloud, contact by contact. The points are sorted into vertical
// columns half the reach wide (z sorted within a column), so a contact's neighbours are a few
// contiguous runs; a point is in reach by the same float test as PCL's k-d tree radius
// search (squared distance summed x, y, z below the squared reach), so the sets are the same.
class CupPatchFinder {
 public:
  // `margin` widens the indices handed over beyond `radius` (suctionnet's rim band).
  CupPatchFinder(const Cloud::ConstPtr& cloud, double radius, double margin, int min_neighbours,
                 const Eigen::Vector3f& viewpoint);
  // Contact q's patch, its `reach` valid until the next call; false where q has
  // min_neighbours or fewer points (or under 3) within the radius, or is not finite.
  bool find(int q, CupPatch* patch);

 private:
  struct GridPoint {
    float x, y, z;
    int index;
  };
  void gather(const Point& query);
  int column(float x, float y) const;
  int columnAxis(float value, float origin, int size) const;

  Cloud::ConstPtr cloud_;
  int min_neighbours_;
  Eigen::Vector3f viewpoint_;
  float sq_reach_ = 0.0f, sq_radius_ = 0.0f;
  float window_ = 0.0f;  // m: reach plus a slack that no float rounding crosses
  float cell_ = 1.0f, origin_x_ = 0.0f, origin_y_ = 0.0f;
  int columns_x_ = 0, columns_y_ = 0;
  std::vector<int> column_start_;   // columns_x_ * columns_y_ + 1 offsets into points_
  std::vector<GridPoint> points_;   // finite points by column (x major), z ascending within one
  std::vector<int> reach_, inside_;
};

// Every point with more than min_neighbours points within `radius` as a CupPatch, in cloud
// order; `margin` widens the indices handed over (suctionnet's rim band).
void forEachCupPatch(const Cloud::ConstPtr& cloud, double radius, double margin, int min_neighbours,
                     const Eigen::Vector3f& viewpoint, const std::function<void(const CupPatch&)>& visit);

struct SuctionSeal {
  double fit = 0.0;
  double deform = 0.0;
  double seal = 0.0;          // fit x deform; 0 when rejected
  int empty_bins = 0;         // rim bins without a point (any: rejected)
  double interior_rise = 0.0;  // highest interior point above the contact along the axis (m)
};

// SuctionNet's seal of a cup of rim radius r at `contact` along unit `axis` (toward the
// camera) over cloud[indices].
SuctionSeal suctionNetSeal(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& contact,
                           const Eigen::Vector3f& axis, double rim_radius, const SuctionNetConfig& config);

// SuctionNet's wrench: gravity (along -up) on the bag's mass at its centroid, torque about
// the contact, 1 - min(torque / (k pi r), 1). A bag of no estimated mass gives 1.
double suctionNetWrench(const Eigen::Vector3f& contact, const BagMassEstimate& bag, const Eigen::Vector3f& up,
                        double rim_radius, const SuctionNetConfig& config);

constexpr double kGravity = 9.81;  // m/s^2

// Per candidate, same order as the candidates.
struct PeerTerms {
  double seal = 0.0, fit = 0.0, deform = 0.0, wrench = 0.0;  // suctionnet
  double planarity_residual = 0.0, centroid_distance = 0.0;  // planarity_centroid (m^2, m)
};

struct PeerExtras : GraspExtras {
  std::vector<PeerTerms> terms;
};

}  // namespace bag_perception
