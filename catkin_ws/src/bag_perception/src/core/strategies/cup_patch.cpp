// What both peer strategies share (peer_strategies.h): each contact's cup patch, its
// settings' ranges, and SuctionNet's seal and wrench as functions a test can call.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "bag_perception/peer_strategies.h"
#include "bag_perception/seal/rim.h"

namespace bag_perception {

namespace {

constexpr double kPi = 3.14159265358979323846;

// PCA plane of cloud[indices]: normal toward the viewpoint, mean squared residual. One pass,
// about the contact (coordinates within the cup radius of it keep the sums well conditioned).
void fitPlane(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& viewpoint, CupPatch* patch) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d d = (cloud.points[i].getVector3fMap() - patch->position).cast<double>();
    sum += d;
    outer.noalias() += d * d.transpose();
  }
  const double n = static_cast<double>(indices.size());
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d covariance = outer / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);  // closed form for 3x3 (double keeps it accurate on flat patches)
  Eigen::Vector3f normal = solver.eigenvectors().col(0).cast<float>().normalized();
  if (normal.dot(viewpoint - patch->position) < 0.0f) normal = -normal;
  patch->normal = normal;
  // Below (1 um)^2 is the float coordinates' rounding (8e-8 m at 0.8 m), not the surface: 0,
  // so exactly flat patches tie at 0 instead of ranking by rounding noise.
  const double residual = solver.eigenvalues()(0);
  patch->residual = residual < 1e-12 ? 0.0f : static_cast<float>(residual);
}

}  // namespace

std::string validate(const SuctionNetConfig& c) {
  if (c.rim_bins < 4 || c.rim_bins > 360) return "sn_rim_bins must be in [4, 360], got " + std::to_string(c.rim_bins);
  if (!(c.rim_band > 0.0 && c.rim_band <= 0.02)) return "sn_rim_band must be in (0, 0.02] m";
  if (!(c.max_interior_rise > 0.0 && c.max_interior_rise <= 0.1)) return "sn_max_interior_rise must be in (0, 0.1] m";
  if (!(c.fit_scale >= 0.0 && c.fit_scale <= 1e8)) return "sn_fit_scale must be in [0, 1e8] 1/m^2";
  if (!(c.wrench_k > 0.0 && c.wrench_k <= 1e4)) return "sn_wrench_k must be in (0, 1e4] N/m";
  return "";
}

std::string validate(const PlanarityCentroidConfig& c) {
  if (!(c.planarity_percentile > 0.0 && c.planarity_percentile <= 100.0)) {
    return "pc_planarity_percentile must be in (0, 100], got " + std::to_string(c.planarity_percentile);
  }
  return "";
}

CupPatchFinder::CupPatchFinder(const Cloud::ConstPtr& cloud, double radius, double margin, int min_neighbours,
                               const Eigen::Vector3f& viewpoint)
    : cloud_(cloud), min_neighbours_(min_neighbours), viewpoint_(viewpoint) {
  // The k-d tree's thresholds exactly: PCL squares the double radius, then casts to float.
  const double reach = radius + margin;
  sq_reach_ = static_cast<float>(reach * reach);
  sq_radius_ = static_cast<float>(radius * radius);
  window_ = static_cast<float>(reach + 1e-4);
  Eigen::Vector3f low = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f high = -low;
  for (const Point& p : cloud->points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    low = low.cwiseMin(p.getVector3fMap());
    high = high.cwiseMax(p.getVector3fMap());
  }
  if (!(low.x() <= high.x())) return;  // no finite point: no column, every find() false
  // Half the reach wide, wider where the cloud would need more than 2^20 columns.
  const float extent = std::max(high.x() - low.x(), high.y() - low.y());
  cell_ = std::max(static_cast<float>(reach / 2.0), extent / 1024.0f);
  origin_x_ = low.x();
  origin_y_ = low.y();
  columns_x_ = static_cast<int>((high.x() - low.x()) / cell_) + 1;
  columns_y_ = static_cast<int>((high.y() - low.y()) / cell_) + 1;
  column_start_.assign(static_cast<std::size_t>(columns_x_) * columns_y_ + 1, 0);
  std::vector<int> column_of(cloud->size(), -1);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const Point& p = cloud->points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    column_of[i] = column(p.x, p.y);
    ++column_start_[column_of[i] + 1];
  }
  for (std::size_t c = 1; c < column_start_.size(); ++c) column_start_[c] += column_start_[c - 1];
  points_.resize(column_start_.back());
  std::vector<int> fill(column_start_.begin(), column_start_.end() - 1);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    if (column_of[i] < 0) continue;
    const Point& p = cloud->points[i];
    points_[fill[column_of[i]]++] = GridPoint{p.x, p.y, p.z, static_cast<int>(i)};
  }
  for (std::size_t c = 0; c + 1 < column_start_.size(); ++c) {
    std::sort(points_.begin() + column_start_[c], points_.begin() + column_start_[c + 1],
              [](const GridPoint& a, const GridPoint& b) { return a.z < b.z; });
  }
}

int CupPatchFinder::columnAxis(float value, float origin, int size) const {
  // Monotone in value, so a window's ends bound the columns of every point inside it.
  const float cell = std::floor((value - origin) / cell_);
  return static_cast<int>(std::min(std::max(cell, 0.0f), static_cast<float>(size - 1)));
}

int CupPatchFinder::column(float x, float y) const {
  return columnAxis(x, origin_x_, columns_x_) * columns_y_ + columnAxis(y, origin_y_, columns_y_);
}

void CupPatchFinder::gather(const Point& query) {
  reach_.clear();
  inside_.clear();
  const int x0 = columnAxis(query.x - window_, origin_x_, columns_x_);
  const int x1 = columnAxis(query.x + window_, origin_x_, columns_x_);
  const int y0 = columnAxis(query.y - window_, origin_y_, columns_y_);
  const int y1 = columnAxis(query.y + window_, origin_y_, columns_y_);
  const auto below = [](const GridPoint& p, float z) { return p.z < z; };
  for (int cx = x0; cx <= x1; ++cx) {
    for (int cy = y0; cy <= y1; ++cy) {
      const int c = cx * columns_y_ + cy;
      const auto end = points_.begin() + column_start_[c + 1];
      auto it = std::lower_bound(points_.begin() + column_start_[c], end, query.z - window_, below);
      for (; it != end && it->z <= query.z + window_; ++it) {
        // FLANN's L2_Simple in its order: query minus point, squares summed x, y, z in float.
        float d = query.x - it->x;
        float sq = d * d;
        d = query.y - it->y;
        sq += d * d;
        d = query.z - it->z;
        sq += d * d;
        if (!(sq < sq_reach_)) continue;
        reach_.push_back(it->index);
        if (sq <= sq_radius_) inside_.push_back(it->index);
      }
    }
  }
}

bool CupPatchFinder::find(int q, CupPatch* patch) {
  const Point& query = cloud_->points[q];
  if (columns_x_ == 0 || !std::isfinite(query.x) || !std::isfinite(query.y) || !std::isfinite(query.z)) return false;
  gather(query);
  if (static_cast<int>(inside_.size()) <= min_neighbours_ || inside_.size() < 3) return false;
  *patch = CupPatch();
  patch->index = q;
  patch->position = query.getVector3fMap();
  patch->points = static_cast<int>(inside_.size());
  patch->reach = &reach_;
  fitPlane(*cloud_, inside_, viewpoint_, patch);
  return true;
}

void forEachCupPatch(const Cloud::ConstPtr& cloud, double radius, double margin, int min_neighbours,
                     const Eigen::Vector3f& viewpoint, const std::function<void(const CupPatch&)>& visit) {
  CupPatchFinder finder(cloud, radius, margin, min_neighbours, viewpoint);
  CupPatch patch;
  for (std::size_t q = 0; q < cloud->size(); ++q) {
    if (finder.find(static_cast<int>(q), &patch)) visit(patch);
  }
}

SuctionSeal suctionNetSeal(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& contact,
                           const Eigen::Vector3f& axis, double rim_radius, const SuctionNetConfig& config) {
  const Eigen::Vector3d n = axis.cast<double>().normalized();
  const Eigen::Vector3d e1 = n.unitOrthogonal();
  const Eigen::Vector3d e2 = n.cross(e1);
  const int bins = config.rim_bins;
  std::vector<double> height_sum(bins, 0.0);
  std::vector<int> count(bins, 0);
  SuctionSeal seal;
  for (int i : indices) {
    const Eigen::Vector3d d = (cloud.points[i].getVector3fMap() - contact).cast<double>();
    const double h = n.dot(d);
    const Eigen::Vector3d radial = d - h * n;
    const double rho = radial.norm();
    if (rho < rim_radius - config.rim_band) {
      seal.interior_rise = std::max(seal.interior_rise, h);
    } else if (rho <= rim_radius + config.rim_band) {
      const double angle = seal::fullAngle(static_cast<float>(e2.dot(radial)), static_cast<float>(e1.dot(radial)));
      const int bin = std::min(bins - 1, static_cast<int>(angle / (2.0 * kPi) * bins));
      height_sum[bin] += h;
      ++count[bin];
    }
  }
  std::vector<double> heights(bins, 0.0);
  double mean = 0.0;
  for (int b = 0; b < bins; ++b) {
    if (count[b] == 0) ++seal.empty_bins;
    heights[b] = count[b] > 0 ? height_sum[b] / count[b] : 0.0;
    mean += heights[b] / bins;
  }
  if (seal.empty_bins > 0 || seal.interior_rise > config.max_interior_rise) return seal;
  double variance = 0.0;
  const double ideal = 2.0 * rim_radius * std::sin(kPi / bins);
  seal.deform = 1.0;
  for (int b = 0; b < bins; ++b) {
    variance += (heights[b] - mean) * (heights[b] - mean) / bins;
    const double step = heights[b] - heights[(b + 1) % bins];
    seal.deform = std::min(seal.deform, ideal / std::sqrt(ideal * ideal + step * step));
  }
  seal.fit = std::exp(-config.fit_scale * variance);
  seal.seal = seal.fit * seal.deform;
  return seal;
}

double suctionNetWrench(const Eigen::Vector3f& contact, const BagMassEstimate& bag, const Eigen::Vector3f& up,
                        double rim_radius, const SuctionNetConfig& config) {
  if (bag.mass <= 0.0) return 1.0;
  const Eigen::Vector3d lever = (bag.centroid - contact).cast<double>();
  const Eigen::Vector3d weight = -bag.mass * kGravity * up.cast<double>().normalized();
  const double torque = lever.cross(weight).norm();
  return 1.0 - std::min(torque / (config.wrench_k * kPi * rim_radius), 1.0);
}

}  // namespace bag_perception
