// Normals by PCA of the neighbourhood covariance (eq. 2-3) and the surface curvature
// change lambda0 / (lambda0 + lambda1 + lambda2) (eq. 10).
#pragma once

#include <string>
#include <vector>

#include <pcl/search/kdtree.h>

#include "bag_perception/types.h"

namespace bag_perception {

struct NormalConfig {
  // Radius (m) of the neighbourhood P^k whose covariance gives each normal.
  double normal_radius = 0.015;
  // k of ASCC's "small planes" (paper: 10 points).
  int curvature_neighbours = 10;
  // Normals are flipped to face this point (the camera centre).
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
  // ASCC's small-plane curvature (a second PCA pass); seal_aware does without it.
  bool small_planes = true;
};

std::string validate(const NormalConfig& config);

struct SurfaceFeatures {
  Cloud::ConstPtr points;
  NormalCloud::Ptr normals;                  // NaN where the neighbourhood has < 3 points
  std::vector<float> small_plane_curvature;  // eq. 10 over the k nearest points
  pcl::search::KdTree<Point>::Ptr tree;      // built once, reused by the scoring
};

// with_small_planes: also the k-nearest curvature (only ASCC reads it; a third kd-tree
// search per point that the other strategies need not pay for).
SurfaceFeatures computeSurfaceFeatures(const Cloud::ConstPtr& cloud, const NormalConfig& config,
                                       bool with_small_planes = true);

// Eq. 2-3 on cloud[indices]: unit normal (sign arbitrary) and eq. 10 curvature.
// Returns false when fewer than 3 points or the covariance is degenerate.
bool fitPlanePca(const Cloud& cloud, const std::vector<int>& indices, Eigen::Vector3f* normal,
                 float* curvature);

// Flips normal so that it points from p toward the viewpoint.
Eigen::Vector3f orientToward(const Eigen::Vector3f& normal, const Eigen::Vector3f& p,
                             const Eigen::Vector3f& viewpoint);

}  // namespace bag_perception
