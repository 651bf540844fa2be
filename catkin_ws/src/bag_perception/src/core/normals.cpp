#include "bag_perception/normals.h"

#include <cmath>
#include <sstream>

#include <pcl/common/centroid.h>
#include <pcl/features/normal_3d.h>

namespace bag_perception {

std::string validate(const NormalConfig& c) {
  std::ostringstream err;
  if (!(c.normal_radius > 0.0 && c.normal_radius <= 0.2))
    err << "normal_radius must be in (0, 0.2] m, got " << c.normal_radius;
  else if (c.curvature_neighbours < 3)
    err << "curvature_neighbours must be >= 3, got " << c.curvature_neighbours;
  else if (!c.viewpoint.allFinite())
    err << "viewpoint must be finite";
  return err.str();
}

SurfaceFeatures computeSurfaceFeatures(const Cloud::ConstPtr& cloud, const NormalConfig& config,
                                       bool with_small_planes) {
  SurfaceFeatures features;
  features.points = cloud;
  features.tree.reset(new pcl::search::KdTree<Point>(false));
  features.tree->setInputCloud(cloud);

  pcl::NormalEstimation<Point, pcl::Normal> estimator;
  estimator.setInputCloud(cloud);
  estimator.setSearchMethod(features.tree);
  estimator.setViewPoint(config.viewpoint.x(), config.viewpoint.y(), config.viewpoint.z());
  estimator.setRadiusSearch(config.normal_radius);
  features.normals.reset(new NormalCloud);
  estimator.compute(*features.normals);

  if (!config.small_planes) return features;
  if (!with_small_planes) return features;
  // ASCC's small planes: the same PCA over the k nearest points; only curvature is kept.
  NormalCloud small_planes;
  estimator.setRadiusSearch(0.0);
  estimator.setKSearch(config.curvature_neighbours);
  estimator.compute(small_planes);
  features.small_plane_curvature.resize(small_planes.size());
  for (std::size_t i = 0; i < small_planes.size(); ++i) {
    features.small_plane_curvature[i] = small_planes.points[i].curvature;
  }
  return features;
}

bool fitPlanePca(const Cloud& cloud, const std::vector<int>& indices, Eigen::Vector3f* normal,
                 float* curvature) {
  if (indices.size() < 3) return false;
  Eigen::Matrix3f covariance;
  Eigen::Vector4f centroid;
  if (pcl::computeMeanAndCovarianceMatrix(cloud, indices, covariance, centroid) < 3) return false;
  float nx, ny, nz, curv;
  pcl::solvePlaneParameters(covariance, nx, ny, nz, curv);
  const Eigen::Vector3f n(nx, ny, nz);
  if (!n.allFinite() || !std::isfinite(curv)) return false;
  *normal = n.normalized();
  *curvature = curv;
  return true;
}

Eigen::Vector3f orientToward(const Eigen::Vector3f& normal, const Eigen::Vector3f& p,
                             const Eigen::Vector3f& viewpoint) {
  return normal.dot(viewpoint - p) < 0.0f ? Eigen::Vector3f(-normal) : normal;
}

}  // namespace bag_perception
