#include "bag_perception/pcl_reference.h"

#include <pcl/filters/extract_indices.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "bag_perception/stage_timer.h"

namespace bag_perception {

PclReferenceResult pclReferenceChain(const Cloud& input, const PclReferenceConfig& config) {
  PclReferenceResult result;
  StageTimer timer(&result.timings);
  const Cloud::ConstPtr in(new Cloud(input));  // pcl_ros holds each stage's input as a shared cloud
  Cloud::Ptr finite(new Cloud);
  pcl::PassThrough<Point> pass;
  pass.setInputCloud(in);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(0.0f, 10.0f);
  pass.filter(*finite);
  timer.mark("passthrough");

  pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
  pcl::ModelCoefficients coefficients;
  pcl::SACSegmentation<Point> sac;
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(config.plane_distance_threshold);
  sac.setMaxIterations(config.plane_max_iterations);
  sac.setInputCloud(finite);
  sac.segment(*inliers, coefficients);
  timer.mark("sac_segmentation");

  Cloud::Ptr above(new Cloud);
  pcl::ExtractIndices<Point> extract;
  extract.setInputCloud(finite);
  extract.setIndices(inliers);
  extract.setNegative(true);
  extract.filter(*above);
  timer.mark("extract_indices");

  Cloud::Ptr voxels(new Cloud);
  pcl::VoxelGrid<Point> grid;
  grid.setInputCloud(above);
  const auto leaf = static_cast<float>(config.voxel_leaf_size);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*voxels);
  timer.mark("voxel_grid");

  std::vector<pcl::PointIndices> clusters;
  pcl::search::KdTree<Point>::Ptr tree(new pcl::search::KdTree<Point>);
  pcl::EuclideanClusterExtraction<Point> ece;
  ece.setClusterTolerance(config.cluster_tolerance);
  ece.setMinClusterSize(config.min_cluster_size);
  ece.setSearchMethod(tree);
  ece.setInputCloud(voxels);
  ece.extract(clusters);  // sorted largest first
  result.clusters = static_cast<int>(clusters.size());
  result.largest_cluster.reset(new Cloud);
  if (!clusters.empty()) pcl::copyPointCloud(*voxels, clusters.front(), *result.largest_cluster);
  timer.mark("euclidean_clusters");
  return result;
}

}  // namespace bag_perception
