// Preprocessing of the paper ("Preprocessing"): table removal by RANSAC, 5 mm voxel
// grid, keep the points nearest the camera, Euclidean clustering (eq. 1), largest cluster.
#pragma once

#include <string>
#include <vector>

#include "bag_perception/types.h"

namespace bag_perception {

struct PreprocessConfig {
  // RANSAC table plane: inlier band (m) and iterations.
  double plane_distance_threshold = 0.01;
  int plane_max_iterations = 200;
  // RANSAC fits on every n-th valid point (inliers are still counted on all points).
  // RANSAC's cost grows with the sample count, while a table of ~250k points is fixed
  // by far fewer: at 16 the normal matches the all-points fit to 1e-4 on the real
  // captures (bench). 1 = use all.
  int plane_fit_stride = 16;
  // A plane is accepted as the table only if it holds this fraction of the valid points.
  double min_plane_inlier_fraction = 0.1;
  // Voxel grid cube edge (m); the paper uses 5 mm.
  double voxel_leaf_size = 0.005;
  // Fraction of above-table voxels kept, nearest the camera first (paper: 25 %).
  double keep_nearest_fraction = 0.25;
  // Euclidean clustering distance threshold d_th (m), eq. 1. PCL's neighbour sphere r_c
  // is the same number, which satisfies the paper's r_c <= d_th.
  double cluster_tolerance = 0.02;
  int min_cluster_size = 30;
  int max_cluster_size = 1000000;
  // Clusters to pass over (multi-bag picking: a bag that would not seal): a cluster whose
  // centroid lies within exclude_radius (m) of one of exclude_points (cloud frame) is
  // skipped and the largest other one is the bag. Empty = the largest cluster.
  std::vector<Eigen::Vector3f> exclude_points;
  double exclude_radius = 0.06;
  // Camera centre in the cloud's frame (the optical frame origin for a D435 cloud).
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
};

// Empty string when valid, otherwise a message naming the offending field.
std::string validate(const PreprocessConfig& config);

struct PreprocessResult {
  Cloud::Ptr bag_cloud;         // largest cluster, unorganized
  PlaneModel table;             // inliers counted on the full cloud
  int valid_points = 0;         // finite input points
  int above_table_points = 0;   // before the voxel grid
  int voxel_points = 0;
  int kept_points = 0;          // after keep_nearest_fraction
  int clusters = 0;
  int excluded_clusters = 0;    // passed over for exclude_points
  StageTimings timings;
};

// Throws PerceptionError (kEmptyInput, kNoValidPoints, kNoPlane, kNoCluster, kBadConfig).
PreprocessResult preprocess(const Cloud& input, const PreprocessConfig& config);

// preprocess() in two halves, so that outputs differing only in keep_nearest_fraction,
// clustering or exclusions share one table fit and voxel grid of a frame.
struct AboveTable {
  PlaneModel table;
  Cloud::Ptr voxels;  // every above-table voxel
  int valid_points = 0;
  int above_table_points = 0;
  pcl::PCLHeader header;  // the input's
  StageTimings timings;
};
// Finite points, RANSAC table, above-table split, voxel grid (kEmptyInput, kNoValidPoints,
// kNoPlane, kBadConfig).
AboveTable voxelsAboveTable(const Cloud& input, const PreprocessConfig& config);
// The nearest fraction of those voxels and its largest cluster not excluded (kNoCluster,
// kBadConfig); timings continue the stage's.
PreprocessResult nearestCluster(const AboveTable& stage, const PreprocessConfig& config);
// Whether both configs give the same AboveTable for a frame.
bool sameTableAndVoxels(const PreprocessConfig& a, const PreprocessConfig& b);

// Building blocks, exposed for tests and for the other strategies.
// Every stride-th finite point of input; *finite_count = all finite points.
Cloud::Ptr sampleFinite(const Cloud& input, int stride, int* finite_count);
// RANSAC plane of the samples, normal toward config.viewpoint, inliers = the samples in
// its band (splitAtPlane recounts them on a full cloud); throws kNoPlane.
PlaneModel fitTablePlane(const Cloud::ConstPtr& samples, const PreprocessConfig& config);
// One pass over the raw input: sets plane->inliers to the points within `band` of it and
// returns those farther than `band` on the camera's side (NaN points fall out of both).
Cloud::Ptr splitAtPlane(const Cloud& input, double band, PlaneModel* plane);
Cloud::Ptr voxelDownsample(const Cloud::ConstPtr& cloud, double leaf_size);
Cloud::Ptr keepNearest(const Cloud& cloud, const Eigen::Vector3f& viewpoint, double fraction);
// Euclidean clusters (connected components of "closer than tolerance"), the same sets
// as pcl::EuclideanClusterExtraction: sorted indices per cluster, clusters with
// min_size..max_size points, largest first. A hash grid of tolerance-sized cells finds
// the neighbours (the 27 cells around a point) instead of a k-d tree radius search per
// point: ~4x faster on the 2-4 k voxels of a whole bag.
std::vector<std::vector<int>> euclideanClusters(const Cloud& cloud, double tolerance, int min_size, int max_size);
// Largest Euclidean cluster not excluded by config.exclude_points; throws kNoCluster
// when none has min_cluster_size points or every one is excluded.
Cloud::Ptr largestCluster(const Cloud::ConstPtr& cloud, const PreprocessConfig& config,
                          int* cluster_count = nullptr, int* excluded_count = nullptr);

}  // namespace bag_perception
