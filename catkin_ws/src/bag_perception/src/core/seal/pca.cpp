#include "bag_perception/seal/pca.h"

namespace bag_perception {
namespace seal {

namespace {

// forEach(f) calls f(point) for every point of the set.
template <class ForEach>
Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eigenOf(ForEach forEach, std::size_t count, Eigen::Vector3f* mean) {
  Eigen::Vector3f m = Eigen::Vector3f::Zero();
  forEach([&](const Eigen::Vector3f& p) { m += p; });
  m /= static_cast<float>(count);
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  forEach([&](const Eigen::Vector3f& p) {
    const Eigen::Vector3f d = p - m;
    cov += d * d.transpose();
  });
  *mean = m;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f>(cov);
}

}  // namespace

Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> covarianceEigen(const Cloud& cloud, const std::vector<int>* indices,
                                                                Eigen::Vector3f* mean) {
  if (indices == nullptr) {
    return eigenOf([&](auto&& f) { for (const auto& p : cloud.points) f(p.getVector3fMap()); }, cloud.size(), mean);
  }
  return eigenOf([&](auto&& f) { for (int i : *indices) f(cloud.points[i].getVector3fMap()); }, indices->size(), mean);
}

Eigen::Vector3f neighbourhoodNormal(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& toward) {
  if (indices.size() < 3) return toward;
  Eigen::Vector3f mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig = covarianceEigen(cloud, &indices, &mean);
  Eigen::Vector3f n = eig.eigenvectors().col(0);
  if (!n.allFinite()) return toward;
  return n.dot(toward) < 0 ? Eigen::Vector3f(-n) : n;
}

}  // namespace seal
}  // namespace bag_perception
