// The covariance PCA that seal_aware's grid and cup axes share.
//
// Not fitPlanePca (normals.h): that one takes PCL's one-pass covariance and its closed-form
// 3x3 eigen solver, which round differently (as the cup axis it changes 13 of
// grasp_snapshot's 43 answers, same best positions); seal_aware keeps this two-pass float
// covariance and Eigen's SelfAdjointEigenSolver.
#pragma once

#include <vector>

#include <Eigen/Eigenvalues>

#include "bag_perception/types.h"

namespace bag_perception {
namespace seal {

// Eigen decomposition (eigenvalues ascending) of the covariance of cloud[indices], or of
// the whole cloud when indices is null; *mean = their centroid.
Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> covarianceEigen(const Cloud& cloud, const std::vector<int>* indices,
                                                                Eigen::Vector3f* mean);

// Least-squares plane normal of cloud[indices] (smallest covariance eigenvector), oriented
// like `toward`; `toward` itself when there are too few points.
Eigen::Vector3f neighbourhoodNormal(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& toward);

}  // namespace seal
}  // namespace bag_perception
