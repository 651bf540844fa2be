#include "bag_perception/preprocess.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>

#include <pcl/filters/voxel_grid.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "bag_perception/stage_timer.h"

namespace bag_perception {

std::string validate(const PreprocessConfig& c) {
  std::ostringstream err;
  if (!(c.plane_distance_threshold > 0.0 && c.plane_distance_threshold < 0.2))
    err << "plane_distance_threshold must be in (0, 0.2) m, got " << c.plane_distance_threshold;
  else if (c.plane_max_iterations < 1)
    err << "plane_max_iterations must be >= 1, got " << c.plane_max_iterations;
  else if (c.plane_fit_stride < 1)
    err << "plane_fit_stride must be >= 1, got " << c.plane_fit_stride;
  else if (!(c.min_plane_inlier_fraction >= 0.0 && c.min_plane_inlier_fraction < 1.0))
    err << "min_plane_inlier_fraction must be in [0, 1), got " << c.min_plane_inlier_fraction;
  else if (!(c.voxel_leaf_size >= 0.0005 && c.voxel_leaf_size <= 0.1))
    err << "voxel_leaf_size must be in [0.0005, 0.1] m, got " << c.voxel_leaf_size;
  else if (!(c.keep_nearest_fraction > 0.0 && c.keep_nearest_fraction <= 1.0))
    err << "keep_nearest_fraction must be in (0, 1], got " << c.keep_nearest_fraction;
  else if (!(c.cluster_tolerance > 0.0 && c.cluster_tolerance <= 0.5))
    err << "cluster_tolerance must be in (0, 0.5] m, got " << c.cluster_tolerance;
  else if (c.min_cluster_size < 1)
    err << "min_cluster_size must be >= 1, got " << c.min_cluster_size;
  else if (!(c.exclude_radius > 0.0 && c.exclude_radius <= 1.0))
    err << "exclude_radius must be in (0, 1] m, got " << c.exclude_radius;
  else if (c.max_cluster_size < c.min_cluster_size)
    err << "max_cluster_size must be >= min_cluster_size, got " << c.max_cluster_size;
  else if (!c.viewpoint.allFinite())
    err << "viewpoint must be finite";
  return err.str();
}

Cloud::Ptr sampleFinite(const Cloud& input, int stride, int* finite_count) {
  Cloud::Ptr samples(new Cloud);
  samples->reserve(input.size() / stride + 1);
  int finite = 0;
  for (const auto& p : input.points) {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) continue;
    if (finite++ % stride == 0) samples->push_back(p);
  }
  *finite_count = finite;
  return samples;
}

PlaneModel fitTablePlane(const Cloud::ConstPtr& samples, const PreprocessConfig& config) {
  pcl::SACSegmentation<Point> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(config.plane_distance_threshold);
  seg.setMaxIterations(config.plane_max_iterations);
  seg.setOptimizeCoefficients(true);
  seg.setInputCloud(samples);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  if (samples->size() >= 3) seg.segment(inliers, coefficients);
  if (coefficients.values.size() != 4 || inliers.indices.empty()) {
    throw PerceptionError(ErrorCode::kNoPlane, "RANSAC found no plane in " +
                                                   std::to_string(samples->size()) + " sampled points");
  }
  PlaneModel plane;
  const Eigen::Vector3f n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  const float norm = n.norm();
  plane.normal = n / norm;
  plane.d = coefficients.values[3] / norm;
  plane.inliers = static_cast<int>(inliers.indices.size());
  // Orient toward the camera so "above the table" is the positive side.
  if (plane.signedDistance(config.viewpoint) < 0.0f) {
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
  return plane;
}

Cloud::Ptr splitAtPlane(const Cloud& input, double band, PlaneModel* plane) {
  Cloud::Ptr above(new Cloud);
  const float b = static_cast<float>(band);
  int inliers = 0;
  for (const auto& p : input.points) {
    const float d = plane->signedDistance(p.getVector3fMap());
    if (std::abs(d) <= b) {
      ++inliers;
    } else if (d > b) {
      above->push_back(p);
    }
  }
  plane->inliers = inliers;
  above->header = input.header;
  return above;
}

Cloud::Ptr voxelDownsample(const Cloud::ConstPtr& cloud, double leaf_size) {
  Cloud::Ptr out(new Cloud);
  pcl::VoxelGrid<Point> grid;
  const float leaf = static_cast<float>(leaf_size);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(cloud);
  grid.filter(*out);
  return out;
}

Cloud::Ptr keepNearest(const Cloud& cloud, const Eigen::Vector3f& viewpoint, double fraction) {
  const std::size_t n = cloud.size();
  std::size_t keep = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(n)));
  keep = std::min(std::max<std::size_t>(keep, n > 0 ? 1 : 0), n);
  std::vector<float> range2(n);
  for (std::size_t i = 0; i < n; ++i) {
    range2[i] = (cloud.points[i].getVector3fMap() - viewpoint).squaredNorm();
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::nth_element(order.begin(), order.begin() + keep, order.end(),
                   [&](int a, int b) { return range2[a] < range2[b]; });
  order.resize(keep);
  std::sort(order.begin(), order.end());  // keep the input's point order
  Cloud::Ptr out(new Cloud);
  out->reserve(keep);
  for (int i : order) out->push_back(cloud.points[i]);
  out->header = cloud.header;
  return out;
}

namespace {

// Union-find with path halving.
int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

std::vector<std::vector<int>> euclideanClusters(const Cloud& cloud, double tolerance, int min_size, int max_size) {
  const int n = static_cast<int>(cloud.size());
  std::vector<std::vector<int>> clusters;
  if (n == 0 || !(tolerance > 0.0)) return clusters;
  const float cell = static_cast<float>(tolerance);
  const float tol2 = cell * cell;
  // Cell key of every point; the points sorted by key give each cell's run.
  std::vector<std::array<int, 3>> keys(n);
  for (int i = 0; i < n; ++i) {
    const Point& p = cloud.points[i];
    keys[i] = {static_cast<int>(std::floor(p.x / cell)), static_cast<int>(std::floor(p.y / cell)),
               static_cast<int>(std::floor(p.z / cell))};
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return keys[a] < keys[b] || (keys[a] == keys[b] && a < b); });
  std::vector<int> run_start;
  std::vector<std::array<int, 3>> run_key;
  for (int k = 0; k < n; ++k) {
    if (k == 0 || keys[order[k]] != keys[order[k - 1]]) {
      run_start.push_back(k);
      run_key.push_back(keys[order[k]]);
    }
  }
  run_start.push_back(n);
  // The points in cell order: the pair checks below read them contiguously.
  std::vector<Eigen::Vector3f> sorted(n);
  for (int k = 0; k < n; ++k) sorted[k] = cloud.points[order[k]].getVector3fMap();
  auto findRun = [&](const std::array<int, 3>& key) {
    const auto it = std::lower_bound(run_key.begin(), run_key.end(), key);
    return it != run_key.end() && *it == key ? static_cast<int>(it - run_key.begin()) : -1;
  };
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t r = 0; r + 1 < run_start.size(); ++r) {
    const std::array<int, 3>& key = run_key[r];
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const std::array<int, 3> other{key[0] + dx, key[1] + dy, key[2] + dz};
          if (other < key) continue;  // each pair of cells once
          const int o = other == key ? static_cast<int>(r) : findRun(other);
          if (o < 0) continue;
          for (int a = run_start[r]; a < run_start[r + 1]; ++a) {
            const Eigen::Vector3f pa = sorted[a];
            int ra = -1;  // a's root, looked up at its first close pair; stays a root below
            for (int b = (o == static_cast<int>(r) ? a + 1 : run_start[o]); b < run_start[o + 1]; ++b) {
              if ((sorted[b] - pa).squaredNorm() > tol2) continue;
              if (ra < 0) ra = findRoot(parent, order[a]);
              const int rb = findRoot(parent, order[b]);
              if (ra == rb) continue;
              parent[std::max(ra, rb)] = std::min(ra, rb);
              ra = std::min(ra, rb);
            }
          }
        }
      }
    }
  }
  std::vector<int> slot(n, -1);
  for (int i = 0; i < n; ++i) {  // ascending i: indices come out sorted per cluster
    const int root = findRoot(parent, i);
    if (slot[root] < 0) {
      slot[root] = static_cast<int>(clusters.size());
      clusters.emplace_back();
    }
    clusters[slot[root]].push_back(i);
  }
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                [&](const std::vector<int>& c) {
                                  return static_cast<int>(c.size()) < min_size || static_cast<int>(c.size()) > max_size;
                                }),
                 clusters.end());
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() > b.size(); });
  return clusters;
}

Cloud::Ptr largestCluster(const Cloud::ConstPtr& cloud, const PreprocessConfig& config,
                          int* cluster_count, int* excluded_count) {
  const std::vector<std::vector<int>> clusters =
      euclideanClusters(*cloud, config.cluster_tolerance, config.min_cluster_size, config.max_cluster_size);
  if (cluster_count != nullptr) *cluster_count = static_cast<int>(clusters.size());
  if (clusters.empty()) {
    throw PerceptionError(ErrorCode::kNoCluster,
                          "no cluster of >= " + std::to_string(config.min_cluster_size) +
                              " points among " + std::to_string(cloud->size()) +
                              " points above the table (min_cluster_size)");
  }
  const float radius = static_cast<float>(config.exclude_radius);
  int excluded = 0;
  for (const auto& cluster : clusters) {  // largest first
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (int i : cluster) centroid += cloud->points[i].getVector3fMap();
    centroid /= static_cast<float>(cluster.size());
    const bool skip = std::any_of(config.exclude_points.begin(), config.exclude_points.end(),
                                  [&](const Eigen::Vector3f& e) { return (e - centroid).norm() <= radius; });
    if (skip) {
      ++excluded;
      continue;
    }
    if (excluded_count != nullptr) *excluded_count = excluded;
    Cloud::Ptr out(new Cloud);
    out->reserve(cluster.size());
    for (int i : cluster) out->push_back(cloud->points[i]);
    out->header = cloud->header;
    return out;
  }
  if (excluded_count != nullptr) *excluded_count = excluded;
  throw PerceptionError(ErrorCode::kNoCluster, "all " + std::to_string(clusters.size()) +
                                                   " clusters lie within exclude_radius of an excluded point");
}

AboveTable voxelsAboveTable(const Cloud& input, const PreprocessConfig& config) {
  const std::string problem = validate(config);
  if (!problem.empty()) throw PerceptionError(ErrorCode::kBadConfig, problem);
  if (input.empty()) throw PerceptionError(ErrorCode::kEmptyInput, "input cloud has no points");

  AboveTable stage;
  stage.header = input.header;
  StageTimer timer(&stage.timings);
  // No NaN-free copy of the full cloud: the plane fits on a finite sample and the one
  // pass of splitAtPlane drops NaN points by itself.
  const Cloud::Ptr samples = sampleFinite(input, config.plane_fit_stride, &stage.valid_points);
  if (stage.valid_points == 0) {
    throw PerceptionError(ErrorCode::kNoValidPoints,
                          "all " + std::to_string(input.size()) + " input points are NaN/inf");
  }
  timer.mark("nan_removal");

  stage.table = fitTablePlane(samples, config);
  Cloud::Ptr above = splitAtPlane(input, config.plane_distance_threshold, &stage.table);
  const double needed = config.min_plane_inlier_fraction * static_cast<double>(stage.valid_points);
  if (stage.table.inliers < 3 || stage.table.inliers < needed) {
    std::ostringstream msg;
    msg << "largest plane holds " << stage.table.inliers << " of " << stage.valid_points
        << " points, below min_plane_inlier_fraction " << config.min_plane_inlier_fraction;
    throw PerceptionError(ErrorCode::kNoPlane, msg.str());
  }
  stage.above_table_points = static_cast<int>(above->size());
  timer.mark("table_removal");

  stage.voxels = voxelDownsample(above, config.voxel_leaf_size);
  timer.mark("voxel_grid");
  return stage;
}

PreprocessResult nearestCluster(const AboveTable& stage, const PreprocessConfig& config) {
  const std::string problem = validate(config);
  if (!problem.empty()) throw PerceptionError(ErrorCode::kBadConfig, problem);
  PreprocessResult result;
  result.table = stage.table;
  result.valid_points = stage.valid_points;
  result.above_table_points = stage.above_table_points;
  result.voxel_points = static_cast<int>(stage.voxels->size());
  result.timings = stage.timings;
  StageTimer timer(&result.timings);
  Cloud::Ptr nearest = keepNearest(*stage.voxels, config.viewpoint, config.keep_nearest_fraction);
  result.kept_points = static_cast<int>(nearest->size());
  timer.mark("keep_nearest");

  result.bag_cloud = largestCluster(nearest, config, &result.clusters, &result.excluded_clusters);
  result.bag_cloud->header = stage.header;
  timer.mark("clustering");
  return result;
}

PreprocessResult preprocess(const Cloud& input, const PreprocessConfig& config) {
  return nearestCluster(voxelsAboveTable(input, config), config);
}

bool sameTableAndVoxels(const PreprocessConfig& a, const PreprocessConfig& b) {
  return a.plane_distance_threshold == b.plane_distance_threshold &&
         a.plane_max_iterations == b.plane_max_iterations && a.plane_fit_stride == b.plane_fit_stride &&
         a.min_plane_inlier_fraction == b.min_plane_inlier_fraction && a.voxel_leaf_size == b.voxel_leaf_size &&
         a.viewpoint == b.viewpoint;
}

}  // namespace bag_perception
