#include "bag_perception/seal_aware.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "bag_perception/preprocess.h"
#include "bag_perception/stage_timer.h"

namespace bag_perception {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

bool isFinite(const Point& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// atan2(y, x) mapped to [0, 2 pi), within 2e-6 rad (a minimax polynomial for atan on
// [0, 1], Hastings 1955): every point under the cup needs its angle for the rim bins,
// and std::atan2 took 7 % of a frame.
float fullAngle(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float big = std::max(ax, ay);
  if (!(big > 0.0f)) return 0.0f;
  const float t = std::min(ax, ay) / big, t2 = t * t;
  float a = t * (0.99997726f +
                 t2 * (-0.33262347f + t2 * (0.19354346f + t2 * (-0.11643287f + t2 * (0.05265332f - t2 * 0.01172120f)))));
  const float pi = static_cast<float>(M_PI);
  if (ay > ax) a = 0.5f * pi - a;
  if (x < 0.0f) a = pi - a;
  if (y < 0.0f) a = 2.0f * pi - a;
  return a;
}

// 1D squared Euclidean distance transform (Felzenszwalb & Huttenlocher 2012) of f.
// Every f must be finite (inside cells carry a value above any squared distance).
void squaredDistance1d(const std::vector<float>& f, std::vector<float>& d, std::vector<int>& v,
                       std::vector<float>& z) {
  const int n = static_cast<int>(f.size());
  d.resize(n);
  v.assign(n, 0);
  z.assign(n + 1, 0.0f);
  int k = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    float s = 0.0f;
    while (true) {
      const int p = v[k];
      s = ((f[q] + static_cast<float>(q) * q) - (f[p] + static_cast<float>(p) * p)) / (2.0f * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    if (s <= z[k]) {  // k == 0: q replaces the only parabola
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = static_cast<float>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

std::string mm(float metres) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << metres * 1000.0f << " mm";
  return s.str();
}

std::string deg(float rad) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << rad * 180.0f / static_cast<float>(M_PI) << " deg";
  return s.str();
}

std::string pct(float fraction) {
  std::ostringstream s;
  s << static_cast<int>(std::lround(fraction * 100.0f)) << " %";
  return s.str();
}

// Morphological closing (3x3 dilation then erosion) fills one-cell gaps of the voxel
// sampling seen through the projection.
std::vector<unsigned char> close3x3(const std::vector<unsigned char>& m, int w, int h) {
  auto pass = [&](const std::vector<unsigned char>& in, bool dilate) {
    std::vector<unsigned char> out(in.size(), 0);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        bool any = false, all = true;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            const bool v = xx >= 0 && yy >= 0 && xx < w && yy < h && in[yy * w + xx];
            any = any || v;
            all = all && v;
          }
        }
        out[y * w + x] = dilate ? any : all;
      }
    }
    return out;
  };
  return pass(pass(m, true), false);
}

// Sets the outside cells not connected to the grid border (enclosed holes) to inside;
// with `seen`, only those cells where seen is 0.
std::vector<unsigned char> fillEnclosed(std::vector<unsigned char> m, int w, int h,
                                        const std::vector<unsigned char>* seen) {
  std::vector<unsigned char> outside(m.size(), 0);
  std::vector<int> stack;
  for (int x = 0; x < w; ++x) {
    stack.push_back(x);
    stack.push_back((h - 1) * w + x);
  }
  for (int y = 0; y < h; ++y) {
    stack.push_back(y * w);
    stack.push_back(y * w + w - 1);
  }
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    if (m[c] || outside[c]) continue;
    outside[c] = 1;
    const int x = c % w, y = c / w;
    if (x > 0) stack.push_back(c - 1);
    if (x + 1 < w) stack.push_back(c + 1);
    if (y > 0) stack.push_back(c - w);
    if (y + 1 < h) stack.push_back(c + w);
  }
  for (std::size_t c = 0; c < m.size(); ++c) {
    if (!m[c] && !outside[c] && (seen == nullptr || !(*seen)[c])) m[c] = 1;
  }
  return m;
}

// Removes a support plane (tilting platform) that the preprocessing left in the cluster:
// a plane holding a large part of the cluster with (almost) everything else on its
// camera side. Returns the largest cluster of what lies above it, or the input.
Cloud::ConstPtr removeSupport(const Cloud::ConstPtr& cloud, const Eigen::Vector3f& viewpoint,
                              const SealAwareConfig& config, bool* removed, Eigen::Vector3f* support_normal) {
  *removed = false;
  if (cloud->size() < 50) return cloud;
  // RANSAC on every 4th point (a support is large); inliers counted on all.
  Cloud::Ptr samples(new Cloud);
  for (std::size_t i = 0; i < cloud->size(); i += 4) samples->push_back(cloud->points[i]);
  pcl::SACSegmentation<Point> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(0.006);
  seg.setMaxIterations(100);
  seg.setOptimizeCoefficients(true);
  seg.setInputCloud(samples);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients k;
  seg.segment(inliers, k);
  if (k.values.size() != 4 ||
      inliers.indices.size() < config.support_min_fraction * static_cast<double>(samples->size())) {
    return cloud;
  }
  PlaneModel plane;
  const Eigen::Vector3f n(k.values[0], k.values[1], k.values[2]);
  plane.normal = n / n.norm();
  plane.d = k.values[3] / n.norm();
  if (plane.signedDistance(viewpoint) < 0.0f) {
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
  const float clearance = static_cast<float>(config.support_clearance);
  int above = 0, below = 0;
  for (const auto& p : cloud->points) {
    const float s = plane.signedDistance(p.getVector3fMap());
    if (s > clearance) ++above;
    else if (s < -clearance) ++below;
  }
  // A bag's own top face has the body sides and the flange below it, a support has the bag above.
  if (above < 50 || above < 4 * below) return cloud;
  Cloud::Ptr rest(new Cloud);
  for (const auto& p : cloud->points) {
    if (plane.signedDistance(p.getVector3fMap()) > clearance) rest->push_back(p);
  }
  const std::vector<std::vector<int>> clusters =
      euclideanClusters(*rest, config.cluster_tolerance, 30, std::numeric_limits<int>::max());
  if (clusters.empty()) return cloud;
  Cloud::Ptr out(new Cloud);
  out->reserve(clusters.front().size());
  for (int i : clusters.front()) out->push_back(rest->points[i]);
  out->header = cloud->header;
  *removed = true;
  *support_normal = plane.normal;
  return out;
}

struct PlaneGrid {
  Eigen::Vector3f origin, e1, e2, e3;  // e3: plane normal toward the camera
  float res = 0.005f;
  float s0 = 0, t0 = 0;
  int width = 0, height = 0;
  std::vector<float> outline_distance;  // m
  std::vector<float> body_distance;     // m
  float top = 0;                        // 95th height percentile (m along e3)

  bool onLattice(int index, int stride) const {
    return (index % width) % stride == 0 && (index / width) % stride == 0;
  }

  bool cell(const Eigen::Vector3f& p, int* index) const {
    const Eigen::Vector3f d = p - origin;
    const int x = static_cast<int>(std::floor((d.dot(e1) - s0) / res));
    const int y = static_cast<int>(std::floor((d.dot(e2) - t0) / res));
    if (x < 0 || y < 0 || x >= width || y >= height) return false;
    *index = y * width + x;
    return true;
  }
};

PlaneGrid buildGrid(const Cloud& cloud, const PlaneModel& table, const Eigen::Vector3f& viewpoint,
                    const SealAwareConfig& config) {
  PlaneGrid g;
  g.res = static_cast<float>(config.grid_resolution);
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (const auto& p : cloud.points) mean += p.getVector3fMap();
  mean /= static_cast<float>(cloud.size());
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const auto& p : cloud.points) {
    const Eigen::Vector3f d = p.getVector3fMap() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(cov);
  g.origin = mean;
  g.e3 = eig.eigenvectors().col(0).normalized();
  if (g.e3.dot(viewpoint - mean) < 0) g.e3 = -g.e3;
  // A cluster without a clear thin axis (a cap seen edge-on) falls back to the table.
  const Eigen::Vector3f up = table.normal.normalized();
  if (std::acos(std::clamp(g.e3.dot(up), -1.0f, 1.0f)) > 60.0f * static_cast<float>(M_PI) / 180.0f) g.e3 = up;
  g.e1 = (eig.eigenvectors().col(2) - eig.eigenvectors().col(2).dot(g.e3) * g.e3).normalized();
  if (!g.e1.allFinite()) g.e1 = g.e3.unitOrthogonal();
  g.e2 = g.e3.cross(g.e1);

  float smin = kInf, smax = -kInf, tmin = kInf, tmax = -kInf;
  std::vector<float> heights;
  heights.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    const Eigen::Vector3f d = p.getVector3fMap() - mean;
    smin = std::min(smin, d.dot(g.e1));
    smax = std::max(smax, d.dot(g.e1));
    tmin = std::min(tmin, d.dot(g.e2));
    tmax = std::max(tmax, d.dot(g.e2));
    heights.push_back(d.dot(g.e3));
  }
  const int pad = 2;
  // Lattice-aligned: the extreme points fall on cell centres.
  g.s0 = smin - (pad + 0.5f) * g.res;
  g.t0 = tmin - (pad + 0.5f) * g.res;
  g.width = std::min(1000, static_cast<int>(std::ceil((smax - smin) / g.res)) + 2 * pad + 1);
  g.height = std::min(1000, static_cast<int>(std::ceil((tmax - tmin) / g.res)) + 2 * pad + 1);
  const std::size_t n95 = static_cast<std::size_t>(0.95 * (heights.size() - 1));
  std::vector<float> sorted = heights;
  std::nth_element(sorted.begin(), sorted.begin() + n95, sorted.end());
  g.top = sorted[n95];

  const int cells = g.width * g.height;
  std::vector<unsigned char> occupied(cells, 0), body(cells, 0);
  const float body_floor = g.top - static_cast<float>(config.body_drop);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    int c;
    if (!g.cell(cloud.points[i].getVector3fMap(), &c)) continue;
    occupied[c] = 1;
    if (heights[i] >= body_floor) body[c] = 1;
  }
  // Cells without depth (specular highlights, dropouts) enclosed by the bag belong to the
  // outline; they count against the seal through the rim projection's holes instead.
  const std::vector<unsigned char> seen = occupied;
  occupied = fillEnclosed(close3x3(occupied, g.width, g.height), g.width, g.height, nullptr);
  // The body mask only gains enclosed cells that had no points (unseen), never low ones.
  body = fillEnclosed(close3x3(body, g.width, g.height), g.width, g.height, &seen);
  for (int c = 0; c < cells; ++c) body[c] = body[c] && occupied[c];
  auto toMetres = [&](const std::vector<unsigned char>& mask) {
    std::vector<float> d = distanceToOutside(mask, g.width, g.height);
    // To the centre of the outermost inside cell (conservative by half a cell).
    for (float& v : d) v = std::max(0.0f, (v - 1.0f) * g.res);
    return d;
  };
  g.outline_distance = toMetres(occupied);
  g.body_distance = toMetres(body);
  return g;
}

// Radius search over the points bucketed by the grid's cells: the ball of radius r lies
// inside the cells within r of the query in the plane, so only those are scanned.
// Replaces a k-d tree (its build and its searches were ~8 % of a frame).
class CellNeighbours {
 public:
  CellNeighbours(const Cloud& cloud, const PlaneGrid& grid) : cloud_(cloud), grid_(grid) {
    const int cells = grid.width * grid.height;
    std::vector<int> cell_of(cloud.size(), -1);
    start_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      int c;
      if (grid.cell(cloud.points[i].getVector3fMap(), &c)) {
        cell_of[i] = c;
        ++start_[c + 1];
      } else {
        complete_ = false;  // a capped grid: search every point instead
      }
    }
    for (int c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    points_.resize(start_[cells]);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (cell_of[i] >= 0) points_[fill[cell_of[i]]++] = static_cast<int>(i);
    }
  }

  void radiusSearch(const Eigen::Vector3f& q, float radius, std::vector<int>* out) const {
    out->clear();
    const float r2 = radius * radius;
    if (!complete_) {
      for (std::size_t i = 0; i < cloud_.size(); ++i) {
        if ((cloud_.points[i].getVector3fMap() - q).squaredNorm() <= r2) out->push_back(static_cast<int>(i));
      }
      return;
    }
    const Eigen::Vector3f d = q - grid_.origin;
    const float s = d.dot(grid_.e1) - grid_.s0, t = d.dot(grid_.e2) - grid_.t0;
    const int x0 = std::max(0, static_cast<int>(std::floor((s - radius) / grid_.res)));
    const int x1 = std::min(grid_.width - 1, static_cast<int>(std::floor((s + radius) / grid_.res)));
    const int y0 = std::max(0, static_cast<int>(std::floor((t - radius) / grid_.res)));
    const int y1 = std::min(grid_.height - 1, static_cast<int>(std::floor((t + radius) / grid_.res)));
    for (int y = y0; y <= y1; ++y) {
      for (int k = start_[y * grid_.width + x0]; k < start_[y * grid_.width + x1 + 1]; ++k) {
        const int i = points_[k];
        if ((cloud_.points[i].getVector3fMap() - q).squaredNorm() <= r2) out->push_back(i);
      }
    }
  }

 private:
  const Cloud& cloud_;
  const PlaneGrid& grid_;
  std::vector<int> start_, points_;  // points of cell c: points_[start_[c] .. start_[c + 1])
  bool complete_ = true;
};

// Least-squares plane normal of the points (smallest covariance eigenvector), oriented
// like `toward`; `toward` itself when there are too few points.
Eigen::Vector3f neighbourhoodNormal(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& toward) {
  if (indices.size() < 3) return toward;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (int i : indices) mean += cloud.points[i].getVector3fMap();
  mean /= static_cast<float>(indices.size());
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (int i : indices) {
    const Eigen::Vector3f d = cloud.points[i].getVector3fMap() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(cov);
  Eigen::Vector3f n = eig.eigenvectors().col(0);
  if (!n.allFinite()) return toward;
  return n.dot(toward) < 0 ? Eigen::Vector3f(-n) : n;
}

bool insideBox(const BoxPrior& prior, const Eigen::Vector3f& p, float radius) {
  if (!(p.z() > 0.0f)) return false;
  const float u = prior.fx * p.x() / p.z() + prior.cx;
  const float v = prior.fy * p.y() / p.z() + prior.cy;
  const float ru = prior.fx * radius / p.z(), rv = prior.fy * radius / p.z();
  return u - ru >= prior.box.xmin && u + ru <= prior.box.xmax && v - rv >= prior.box.ymin &&
         v + rv <= prior.box.ymax;
}

// Which limits a candidate broke (none = valid).
struct Verdict {
  bool edge = false, port = false, outside_box = false, sparse = false, coverage = false, deviation = false,
       stretch = false, rise = false, holes = false, approach = false, slide = false;
  bool any() const {
    return edge || port || outside_box || sparse || coverage || deviation || stretch || rise || holes || approach ||
           slide;
  }
};

// The reasons text of a candidate: the numbers behind a valid one's score, else every
// limit it broke.
std::string describe(const SealAwareTerms& t, const Verdict& why, int neighbours, float footprint,
                     const SealAwareConfig& config) {
  std::ostringstream reasons;
  if (!why.any()) {
    reasons << "valid: outline " << mm(t.boundary_distance) << ", body " << mm(t.body_distance) << ", rim "
            << pct(t.rim_coverage) << " covered, deviation " << mm(t.rim_max_deviation) << " (rms " << mm(t.rim_rms)
            << "), stretch " << pct(t.perimeter_stretch) << ", rise " << mm(t.interior_rise) << ", holes "
            << pct(t.hole_fraction) << ", approach " << deg(t.approach_angle) << " (support " << deg(t.support_angle)
            << "), moment arm " << mm(t.moment_arm);
    return reasons.str();
  }
  std::vector<std::string> list;
  if (why.edge)
    list.push_back("edge: footprint centre " + mm(t.boundary_distance) + " from the outline < " + mm(footprint));
  if (why.port)
    list.push_back("port_or_seam: " + mm(t.body_distance) + " from a low flange/port region < " + mm(footprint));
  if (why.outside_box) list.push_back("outside_box: the footprint leaves the detector box");
  if (why.sparse)
    list.push_back("sparse: " + std::to_string(neighbours) + " points under the cup <= min_neighbours");
  if (why.coverage)
    list.push_back("rim_coverage " + pct(t.rim_coverage) + " < " + pct(static_cast<float>(config.min_rim_coverage)));
  if (why.deviation)
    list.push_back("rim_planarity: rim deviates " + mm(t.rim_max_deviation) + " (rms " + mm(t.rim_rms) +
                   ") from its plane > " + mm(static_cast<float>(config.max_rim_deviation)));
  if (why.stretch)
    list.push_back("rim_stretch " + pct(t.perimeter_stretch) + " > " +
                   pct(static_cast<float>(config.max_perimeter_stretch)));
  if (why.rise) list.push_back("interior_bump " + mm(t.interior_rise) + " above the rim plane");
  if (why.holes) list.push_back("holes: " + pct(t.hole_fraction) + " of the interior has no points");
  if (why.approach)
    list.push_back("approach_angle " + deg(t.approach_angle) + " > " + deg(static_cast<float>(config.max_approach_angle)));
  if (why.slide)
    list.push_back("push_slide: approach " + deg(t.support_angle) + " off the support normal > " +
                   deg(static_cast<float>(config.max_support_angle)));
  reasons << "rejected: ";
  for (std::size_t k = 0; k < list.size(); ++k) reasons << (k ? "; " : "") << list[k];
  return reasons.str();
}

}  // namespace

std::string validate(const SealAwareConfig& c) {
  std::ostringstream err;
  if (!(c.cup_radius > 0.0 && c.cup_radius <= 0.1))
    err << "seal_cup_radius must be in (0, 0.1] m, got " << c.cup_radius;
  else if (!(c.edge_margin >= 0.0 && c.edge_margin <= 0.1))
    err << "seal_edge_margin must be in [0, 0.1] m, got " << c.edge_margin;
  else if (!(c.grid_resolution >= 0.001 && c.grid_resolution <= 0.02))
    err << "seal_grid_resolution must be in [0.001, 0.02] m, got " << c.grid_resolution;
  else if (!(c.body_drop > 0.0 && c.body_drop <= 0.2))
    err << "seal_body_drop must be in (0, 0.2] m, got " << c.body_drop;
  else if (c.candidate_stride < 1 || c.candidate_stride > 10)
    err << "seal_candidate_stride must be in [1, 10], got " << c.candidate_stride;
  else if (c.refine_candidates < 0 || c.refine_candidates > 1000)
    err << "seal_refine_candidates must be in [0, 1000], got " << c.refine_candidates;
  else if (c.rim_bins < 4 || c.rim_bins > 360)
    err << "seal_rim_bins must be in [4, 360], got " << c.rim_bins;
  else if (!(c.rim_band > 0.0 && c.rim_band < c.cup_radius))
    err << "seal_rim_band must be in (0, seal_cup_radius) m, got " << c.rim_band;
  else if (!(c.min_rim_coverage >= 0.0 && c.min_rim_coverage <= 1.0))
    err << "seal_min_rim_coverage must be in [0, 1], got " << c.min_rim_coverage;
  else if (!(c.max_rim_deviation > 0.0))
    err << "seal_max_rim_deviation must be > 0 m, got " << c.max_rim_deviation;
  else if (!(c.max_perimeter_stretch > 0.0))
    err << "seal_max_perimeter_stretch must be > 0, got " << c.max_perimeter_stretch;
  else if (!(c.min_separation >= 0.0 && c.min_separation <= 0.2))
    err << "seal_min_separation must be in [0, 0.2] m, got " << c.min_separation;
  else if (!(c.max_interior_rise > 0.0))
    err << "seal_max_interior_rise must be > 0 m, got " << c.max_interior_rise;
  else if (!(c.max_hole_fraction >= 0.0 && c.max_hole_fraction <= 1.0))
    err << "seal_max_hole_fraction must be in [0, 1], got " << c.max_hole_fraction;
  else if (!(c.max_approach_angle > 0.0 && c.max_approach_angle <= M_PI / 2))
    err << "seal_max_approach_angle must be in (0, pi/2] rad, got " << c.max_approach_angle;
  else if (!(c.max_approach_tilt >= 0.0 && c.max_approach_tilt <= 0.5))
    err << "seal_max_approach_tilt must be in [0, 0.5] rad, got " << c.max_approach_tilt;
  else if (!(c.max_support_angle > 0.0 && c.max_support_angle <= M_PI / 2))
    err << "seal_max_support_angle must be in (0, pi/2] rad, got " << c.max_support_angle;
  else if (!(c.moment_arm_scale > 0.0))
    err << "seal_moment_arm_scale must be > 0 m, got " << c.moment_arm_scale;
  else if (!(c.box_centre_weight >= 0.0 && c.box_centre_weight <= 1.0))
    err << "seal_box_centre_weight must be in [0, 1], got " << c.box_centre_weight;
  else if (!(c.support_min_fraction > 0.0 && c.support_min_fraction <= 1.0))
    err << "seal_support_min_fraction must be in (0, 1], got " << c.support_min_fraction;
  else if (!(c.support_clearance > 0.0 && c.support_clearance <= 0.1))
    err << "seal_support_clearance must be in (0, 0.1] m, got " << c.support_clearance;
  else if (!(c.cluster_tolerance > 0.0 && c.cluster_tolerance <= 0.2))
    err << "seal_cluster_tolerance must be in (0, 0.2] m, got " << c.cluster_tolerance;
  else if (!(c.weight_seal >= 0.0 && c.weight_hold >= 0.0 && c.weight_angle >= 0.0))
    err << "seal_weight_seal, seal_weight_hold and seal_weight_angle must be >= 0";
  return err.str();
}

std::vector<float> distanceToOutside(const std::vector<unsigned char>& mask, int width, int height) {
  // Pad by one outside cell so the grid border counts as outside.
  const int w = width + 2, h = height + 2;
  std::vector<float> grid(static_cast<std::size_t>(w) * h, 0.0f);
  // "Infinite" inside value: larger than any squared distance, small enough that sums
  // of it with squared indices stay exact in float (grids are capped at 1000x1000).
  const float big = static_cast<float>(w) * w + static_cast<float>(h) * h + 1.0f;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) grid[(y + 1) * w + x + 1] = mask[y * width + x] ? big : 0.0f;
  std::vector<float> f, d, z;
  std::vector<int> v;
  for (int x = 0; x < w; ++x) {
    f.resize(h);
    for (int y = 0; y < h; ++y) f[y] = grid[y * w + x];
    squaredDistance1d(f, d, v, z);
    for (int y = 0; y < h; ++y) grid[y * w + x] = d[y];
  }
  for (int y = 0; y < h; ++y) {
    f.assign(grid.begin() + y * w, grid.begin() + (y + 1) * w);
    squaredDistance1d(f, d, v, z);
    for (int x = 0; x < w; ++x) grid[y * w + x] = d[x];
  }
  std::vector<float> out(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) out[y * width + x] = std::sqrt(grid[(y + 1) * w + x + 1]);
  return out;
}

RimProjection projectRim(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& centre,
                         const Eigen::Vector3f& normal, const SealAwareConfig& config) {
  RimProjection r;
  const Eigen::Vector3f n = normal.normalized();
  const Eigen::Vector3f u = n.unitOrthogonal();
  const Eigen::Vector3f v = n.cross(u);
  const float R = static_cast<float>(config.cup_radius), band = static_cast<float>(config.rim_band);
  const int bins = config.rim_bins;
  constexpr int kRings = 2, kSectors = 8;
  std::vector<int> bin_count(bins, 0);
  std::vector<int> interior_count(kRings * kSectors, 0);
  std::vector<double> interior_sum(kRings * kSectors, 0.0);
  // Rim model h = k0 + k1 x + k2 y + k3 (rho^2 - R^2): the plane the rim seats on plus the
  // surface's mean rise across the annulus, so that the annulus' width does not count as
  // deviation (on a dome every rim point at rho = R lies in one plane).
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  struct Sample {
    float x, y, h;
    int bin;
  };
  // Reused across calls (hundreds per frame): no allocation per projection.
  thread_local std::vector<Sample> rim, interior;
  rim.clear();
  interior.clear();
  const float two_pi = 2.0f * static_cast<float>(M_PI);
  for (int i : indices) {
    const Eigen::Vector3f d = cloud.points[i].getVector3fMap() - centre;
    const float x = d.dot(u), y = d.dot(v), h = d.dot(n);
    const float rho = std::sqrt(x * x + y * y);
    if (rho > R + band) continue;  // beyond the rim: no angle needed
    const float angle = fullAngle(y, x);
    if (std::abs(rho - R) <= band) {
      const int bin = std::min(bins - 1, static_cast<int>(angle / two_pi * bins));
      ++bin_count[bin];
      rim.push_back({x, y, h, bin});
      const Eigen::Vector4d a(1.0, x, y, static_cast<double>(rho) * rho - static_cast<double>(R) * R);
      ata += a * a.transpose();
      atb += a * h;
    } else if (rho < R - band) {
      const int ring = std::min(kRings - 1, static_cast<int>(rho / (R - band) * kRings));
      const int sector = std::min(kSectors - 1, static_cast<int>(angle / two_pi * kSectors));
      interior.push_back({x, y, h, ring * kSectors + sector});
    }
  }
  r.rim_points = static_cast<int>(rim.size());
  const int covered = static_cast<int>(std::count_if(bin_count.begin(), bin_count.end(), [](int c) { return c > 0; }));
  r.coverage = static_cast<float>(covered) / bins;
  for (const auto& s : interior) ++interior_count[s.bin];
  r.hole_fraction = static_cast<float>(std::count(interior_count.begin(), interior_count.end(), 0)) /
                    static_cast<float>(interior_count.size());
  Eigen::LDLT<Eigen::Matrix4d> solver(ata);
  if (covered < 4 || solver.info() != Eigen::Success || std::abs(ata.determinant()) < 1e-24) {
    r.rms = r.max_deviation = r.perimeter_stretch = std::numeric_limits<float>::infinity();
    r.plane_normal = n;
    return r;
  }
  const Eigen::Vector4d k = solver.solve(atb);
  auto rimPlane = [&](float x, float y) { return k[0] + k[1] * x + k[2] * y; };
  // Deviation per angular bin (the mean residual of its points): what the lip must
  // bridge, with the sensor noise of single points averaged out.
  std::vector<double> bin_residual(bins, 0.0);
  for (const auto& s : rim) {
    const double rho2 = static_cast<double>(s.x) * s.x + static_cast<double>(s.y) * s.y;
    bin_residual[s.bin] += s.h - rimPlane(s.x, s.y) - k[3] * (rho2 - static_cast<double>(R) * R);
  }
  double sq = 0.0, worst = 0.0;
  for (int b = 0; b < bins; ++b) {
    if (bin_count[b] == 0) continue;
    bin_residual[b] /= bin_count[b];
    sq += bin_residual[b] * bin_residual[b];
    worst = std::max(worst, std::abs(bin_residual[b]));
  }
  r.rms = static_cast<float>(std::sqrt(sq / covered));
  r.max_deviation = static_cast<float>(worst);
  // Stretch of the rim between neighbouring covered bins: the chord across the cup's
  // axis vs the chord on the surface (its height change along the axis: the rim plane's
  // tilt against the axis plus the deviation).
  const double chord = 2.0 * R * std::sin(M_PI / bins);
  auto binHeight = [&](int b) {
    const double phi = (b + 0.5) * 2.0 * M_PI / bins;
    return k[1] * R * std::cos(phi) + k[2] * R * std::sin(phi) + bin_residual[b];
  };
  double stretch = 0.0;
  for (int b = 0; b < bins; ++b) {
    const int next = (b + 1) % bins;
    if (bin_count[b] == 0 || bin_count[next] == 0) continue;
    const double dh = binHeight(next) - binHeight(b);
    stretch = std::max(stretch, std::sqrt(chord * chord + dh * dh) / chord - 1.0);
  }
  r.perimeter_stretch = static_cast<float>(stretch);
  // Interior rise: the highest cell mean above the rim plane (toward the cup).
  for (const auto& s : interior) interior_sum[s.bin] += s.h - rimPlane(s.x, s.y);
  float rise = 0.0f;
  for (std::size_t c = 0; c < interior_sum.size(); ++c) {
    if (interior_count[c] > 0) rise = std::max(rise, static_cast<float>(interior_sum[c] / interior_count[c]));
  }
  r.interior_rise = rise;
  r.plane_normal = (n - static_cast<float>(k[1]) * u - static_cast<float>(k[2]) * v).normalized();
  return r;
}

BoxPrior makeBoxPrior(const Cloud& organized, const PixelBox& box) {
  if (!organized.isOrganized() || organized.width < 2) {
    throw PerceptionError(ErrorCode::kNotOrganized, "seal_aware's detector box needs the organized cloud");
  }
  // u = fx * (x/z) + cx and v = fy * (y/z) + cy by least squares over a pixel lattice.
  double sx = 0, sxx = 0, su = 0, sxu = 0, sy = 0, syy = 0, sv = 0, syv = 0;
  int n = 0;
  for (int v = 0; v < static_cast<int>(organized.height); v += 8) {
    for (int u = 0; u < static_cast<int>(organized.width); u += 8) {
      const Point& p = organized.at(u, v);
      if (!isFinite(p) || !(p.z > 0)) continue;
      const double a = p.x / p.z, b = p.y / p.z;
      sx += a; sxx += a * a; su += u; sxu += a * u;
      sy += b; syy += b * b; sv += v; syv += b * v;
      ++n;
    }
  }
  const double dx = n * sxx - sx * sx, dy = n * syy - sy * sy;
  if (n < 10 || dx < 1e-12 || dy < 1e-12) {
    throw PerceptionError(ErrorCode::kNotOrganized, "too few valid pixels to fit the camera intrinsics");
  }
  BoxPrior prior;
  prior.box = box;
  prior.fx = static_cast<float>((n * sxu - sx * su) / dx);
  prior.cx = static_cast<float>((su - prior.fx * sx) / n);
  prior.fy = static_cast<float>((n * syv - sy * sv) / dy);
  prior.cy = static_cast<float>((sv - prior.fy * sy) / n);
  BoxGraspConfig lookup;
  lookup.min_normal_points = 3;
  try {
    prior.centre = boxCentreGrasp(organized, box, lookup).candidate.position;
  } catch (const PerceptionError& e) {
    if (e.code() != ErrorCode::kNoCandidate) throw;
    throw PerceptionError(ErrorCode::kNoValidPixel, std::string("box centre: ") + e.what());
  }
  return prior;
}

SealAwareResult sealAwareGrasps(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table,
                                const NormalConfig& normal_config, const ScoringConfig& scoring,
                                const SealAwareConfig& config, const BoxPrior* box) {
  std::string problem = validate(config);
  if (problem.empty()) problem = validate(normal_config);
  if (problem.empty()) problem = validate(scoring);
  if (!problem.empty()) throw PerceptionError(ErrorCode::kBadConfig, problem);
  if (!bag_cloud || bag_cloud->empty()) throw PerceptionError(ErrorCode::kEmptyInput, "bag cloud has no points");
  SealAwareResult result;
  StageTimer timer(&result.timings);
  Eigen::Vector3f support_normal = Eigen::Vector3f::Zero();
  const Cloud::ConstPtr body =
      removeSupport(bag_cloud, normal_config.viewpoint, config, &result.support_removed, &support_normal);
  result.body_cloud.reset(new Cloud(*body));
  timer.mark("support_removal");
  const PlaneGrid grid = buildGrid(*body, table, normal_config.viewpoint, config);
  timer.mark("outline");
  const CellNeighbours neighbours_of(*body, grid);
  timer.mark("search_grid");

  const Eigen::Vector3f up = table.normal.normalized();
  // What the bag rests on: the removed support plane, else the bag's own principal plane
  // (a flat bag lies parallel to its support). A push off its normal slides the bag.
  result.support_normal = result.support_removed ? support_normal : grid.e3;
  Eigen::Vector3f com = Eigen::Vector3f::Zero();
  for (const auto& p : body->points) com += p.getVector3fMap();
  com /= static_cast<float>(body->size());
  if (box != nullptr) {
    const float w = static_cast<float>(config.box_centre_weight);
    com = (1.0f - w) * com + w * box->centre;
  }
  result.centre_of_mass = com;

  const float footprint = static_cast<float>(config.cup_radius + config.edge_margin);
  const float search = static_cast<float>(config.cup_radius + config.rim_band + 0.005);
  std::vector<SealAwareTerms> terms;
  std::vector<GraspCandidate> candidates;
  std::vector<int> tier;  // 0 valid, 1 rim projected but rejected, 2 rejected before projection
  std::vector<Verdict> verdicts;  // why each was rejected; the reasons text only for the list
  std::vector<unsigned char> visited(body->size(), 0);
  float turn_scale = 1.0f;  // of max_approach_tilt, see the search below
  // What does not depend on the turn, per point, kept across the search passes: the
  // points under the cup, their plane normal (the first cup axis) and the rim projected
  // along it.
  struct Footprint {
    bool ready = false;
    std::vector<int> sphere;
    Eigen::Vector3f axis = Eigen::Vector3f::Zero();
    RimProjection rim;
  };
  std::vector<Footprint> footprints(body->size());
  auto footprintOf = [&](std::size_t i) -> const Footprint& {
    Footprint& f = footprints[i];
    if (!f.ready) {
      neighbours_of.radiusSearch(body->points[i].getVector3fMap(), search, &f.sphere);
      f.axis = neighbourhoodNormal(*body, f.sphere, grid.e3);
      f.rim = projectRim(*body, f.sphere, body->points[i].getVector3fMap(), f.axis, config);
      f.ready = true;
    }
    return f;
  };
  // Scores body point i as a cup centre. The cup axis starts as the normal of the
  // points under the cup (PCA of the neighbourhood) and becomes the rim plane's normal.
  auto evaluate = [&](std::size_t i) {
    visited[i] = 1;
    const Eigen::Vector3f p = body->points[i].getVector3fMap();
    int c;
    if (!grid.cell(p, &c)) return;
    SealAwareTerms t;
    t.boundary_distance = grid.outline_distance[c];
    t.body_distance = grid.body_distance[c];
    const Eigen::Vector3f arm = p - com;
    t.moment_arm = (arm - arm.dot(up) * up).norm();
    // Cheap geometric rejections first; their rim is not projected.
    Verdict why;
    why.edge = t.boundary_distance + 1e-4f < footprint;
    why.port = !why.edge && t.body_distance + 1e-4f < footprint;
    why.outside_box = box != nullptr && !insideBox(*box, p, static_cast<float>(config.cup_radius));
    int neighbours = 0;
    Eigen::Vector3f normal = grid.e3;
    const bool projected = !why.any();
    if (projected) {
      const Footprint& under = footprintOf(i);
      neighbours = static_cast<int>(under.sphere.size());
      Eigen::Vector3f axis = under.axis;
      RimProjection rim = under.rim;
      if (rim.plane_normal.allFinite()) {
        // The cup seats along the rim plane's normal, turned toward the table normal by
        // up to max_approach_tilt: a more vertical push presses the bag onto what holds
        // it instead of sliding it sideways. The rim is re-projected along that axis.
        const Eigen::Vector3f seat = rim.plane_normal.dot(axis) < 0 ? Eigen::Vector3f(-rim.plane_normal)
                                                                    : rim.plane_normal;
        const float off = std::acos(std::clamp(seat.dot(up), -1.0f, 1.0f));
        const float turn = std::min(off, turn_scale * static_cast<float>(config.max_approach_tilt));
        Eigen::Vector3f final_axis = seat;
        if (turn > 1e-4f && off > 1e-4f) {
          const Eigen::Vector3f k_axis = seat.cross(up).normalized();
          final_axis = Eigen::AngleAxisf(turn, k_axis) * seat;
        }
        if (final_axis.dot(axis) < std::cos(0.02f)) {
          axis = final_axis;
          rim = projectRim(*body, under.sphere, p, axis, config);
        }
      }
      ++result.evaluated;
      t.rim_coverage = rim.coverage;
      t.rim_rms = rim.rms;
      t.rim_max_deviation = rim.max_deviation;
      t.perimeter_stretch = rim.perimeter_stretch;
      t.hole_fraction = rim.hole_fraction;
      t.interior_rise = rim.interior_rise;
      normal = axis;
      t.approach_angle = std::acos(std::clamp(normal.dot(up), -1.0f, 1.0f));
      t.support_angle = std::acos(std::clamp(normal.dot(result.support_normal), -1.0f, 1.0f));
      why.sparse = neighbours <= scoring.min_neighbours;
      why.coverage = t.rim_coverage < config.min_rim_coverage;
      why.deviation = !(t.rim_max_deviation <= config.max_rim_deviation);
      why.stretch = !(t.perimeter_stretch <= config.max_perimeter_stretch);
      why.rise = t.interior_rise > config.max_interior_rise;
      why.holes = t.hole_fraction > config.max_hole_fraction;
      why.approach = t.approach_angle > config.max_approach_angle;
      why.slide = t.support_angle > config.max_support_angle;
      // Seal utilisation: the tightest of the three limits (1 = at the limit).
      const float use = std::max({t.rim_max_deviation / static_cast<float>(config.max_rim_deviation),
                                  t.interior_rise / static_cast<float>(config.max_interior_rise),
                                  t.perimeter_stretch / static_cast<float>(config.max_perimeter_stretch)});
      t.seal_cost = (std::isfinite(use) ? std::max(0.0f, use) : 4.0f) + (1.0f - t.rim_coverage) + t.hole_fraction;
      t.angle_cost = std::max(t.approach_angle / static_cast<float>(config.max_approach_angle),
                              t.support_angle / static_cast<float>(config.max_support_angle));
    } else {
      t.seal_cost = 10.0f;  // unknown: never projected
      t.angle_cost = std::acos(std::clamp(normal.dot(up), -1.0f, 1.0f)) / static_cast<float>(config.max_approach_angle);
    }
    t.hold_cost = t.moment_arm / static_cast<float>(config.moment_arm_scale);
    t.total = static_cast<float>(config.weight_seal * t.seal_cost + config.weight_hold * t.hold_cost +
                                 config.weight_angle * t.angle_cost);
    t.valid = !why.any();
    verdicts.push_back(why);
    GraspCandidate g;
    g.position = p;
    g.normal = normal;
    g.score = t.total;
    g.neighbours = neighbours;
    g.index = static_cast<int>(i);
    candidates.push_back(g);
    terms.push_back(t);
    tier.push_back(t.valid ? 0 : (projected ? 1 : 2));
  };
  // Valid first, then those whose rim was projected, then the rest; by total within a
  // tier, except that a projected invalid one is ranked by its seal term first (closest
  // to the seal limits); ties by index.
  auto better = [&](int a, int b) {
    if (tier[a] != tier[b]) return tier[a] < tier[b];
    // Past a limit, what decides is whether the cup seals at all: the seal term first.
    if (tier[a] == 1 && terms[a].seal_cost != terms[b].seal_cost) return terms[a].seal_cost < terms[b].seal_cost;
    if (terms[a].total != terms[b].total) return terms[a].total < terms[b].total;
    return a < b;
  };
  // The search, with the approach turned by the full max_approach_tilt first. When no
  // candidate passes, again with half the turn, then none: on a steep small dome the
  // turned rim's stretch and interior rise can leave no patch that seals, while the
  // rim plane's own normal still has one.
  for (const float scale : {1.0f, 0.5f, 0.0f}) {
    turn_scale = scale;
    candidates.clear();
    terms.clear();
    tier.clear();
    verdicts.clear();
    std::fill(visited.begin(), visited.end(), 0);
    // Coarse: the lattice of every candidate_stride-th cell.
    for (std::size_t i = 0; i < body->size(); ++i) {
      int c;
      if (grid.cell(body->points[i].getVector3fMap(), &c) && grid.onLattice(c, config.candidate_stride)) evaluate(i);
    }
    if (scale == 1.0f) timer.mark("rim_projection");
    if (candidates.empty()) {
      throw PerceptionError(ErrorCode::kNoCandidate, "no bag point falls on the candidate lattice among " +
                                                         std::to_string(body->size()) + " points");
    }
    // Fine: every point between the lattice nodes around the best refine_candidates.
    if (config.candidate_stride > 1 && config.refine_candidates > 0) {
      std::vector<int> order(candidates.size());
      std::iota(order.begin(), order.end(), 0);
      const std::size_t best = std::min<std::size_t>(order.size(), config.refine_candidates);
      std::partial_sort(order.begin(), order.begin() + best, order.end(), better);
      const float reach = static_cast<float>(config.candidate_stride * config.grid_resolution);
      std::vector<int> around;
      for (std::size_t r = 0; r < best; ++r) {
        if (tier[order[r]] == 2) break;
        neighbours_of.radiusSearch(body->points[candidates[order[r]].index].getVector3fMap(), reach, &around);
        for (int i : around) {
          if (!visited[i]) evaluate(static_cast<std::size_t>(i));
        }
      }
      if (scale == 1.0f) timer.mark("refinement");
    }
    if (std::find(tier.begin(), tier.end(), 0) != tier.end() || !(config.max_approach_tilt > 0.0)) break;
  }
  result.turn_scale = turn_scale;
  if (turn_scale < 1.0f) timer.mark("turn_fallback");
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), better);
  // Spread the list: each next projected entry (valid or not) at least min_separation
  // from those listed before it; the entries this skips follow in score order.
  const float separation = static_cast<float>(config.min_separation);
  std::vector<int> spread, skipped;
  for (int k : order) {
    const Eigen::Vector3f& p = candidates[k].position;
    const bool apart = std::all_of(spread.begin(), spread.end(), [&](int j) {
      return (candidates[j].position - p).norm() >= separation;
    });
    (apart && tier[k] < 2 ? spread : skipped).push_back(k);
  }
  spread.insert(spread.end(), skipped.begin(), skipped.end());
  const std::size_t count = std::min<std::size_t>(spread.size(), scoring.max_candidates);
  for (std::size_t r = 0; r < count; ++r) {
    const int k = spread[r];
    terms[k].reasons = describe(terms[k], verdicts[k], candidates[k].neighbours, footprint, config);
    result.candidates.push_back(candidates[k]);
    result.terms.push_back(terms[k]);
  }
  timer.mark("ranking");
  return result;
}

}  // namespace bag_perception
