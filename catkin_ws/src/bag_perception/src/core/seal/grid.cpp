#include "bag_perception/seal/grid.h"

#include <algorithm>
#include <limits>

#include "bag_perception/seal/noise.h"
#include "bag_perception/seal/pca.h"

namespace bag_perception {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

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

}  // namespace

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

namespace seal {

namespace {

// Empty cells around the extreme points, so that the outline never touches the border.
constexpr int kPad = 2;
// Cells per side at most (distanceToOutside stays exact up to 1000x1000).
constexpr int kMaxCellsPerSide = 1000;
// The bag's top: this percentile of the heights along the plane normal.
constexpr double kTopPercentile = 0.95;
// Its flange level: this percentile of the occupied cells' top heights. Cells, not points:
// the flange level is where the film lies flat, whatever the point density there. Not the
// lowest cells: tubing draped off a support and a port end beyond a platform's edge hang
// below the flange (up to ~10 % of the cells of a bag on a tilted platform, measured on
// dev scenes), while the seam flange around the body is 25-40 % of them.
constexpr double kFlangePercentile = 0.2;
// A cluster without a clear thin axis (a cap seen edge-on): a thin axis this far from the
// table normal gives way to the table normal.
constexpr float kMaxPlaneTilt = 60.0f * static_cast<float>(M_PI) / 180.0f;

float percentile(std::vector<float> values, double q) {
  const std::size_t n = static_cast<std::size_t>(q * (values.size() - 1));
  std::nth_element(values.begin(), values.begin() + n, values.end());
  return values[n];
}

// origin = centroid, e3 = the thin axis toward the viewpoint, e1 = the long axis in the plane.
void setPrincipalFrame(const Cloud& cloud, const PlaneModel& table, const Eigen::Vector3f& viewpoint, PlaneGrid* g) {
  Eigen::Vector3f mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig = covarianceEigen(cloud, nullptr, &mean);
  g->origin = mean;
  g->e3 = eig.eigenvectors().col(0).normalized();
  if (g->e3.dot(viewpoint - mean) < 0) g->e3 = -g->e3;
  const Eigen::Vector3f up = table.normal.normalized();
  if (std::acos(std::clamp(g->e3.dot(up), -1.0f, 1.0f)) > kMaxPlaneTilt) g->e3 = up;
  g->e1 = (eig.eigenvectors().col(2) - eig.eigenvectors().col(2).dot(g->e3) * g->e3).normalized();
  if (!g->e1.allFinite()) g->e1 = g->e3.unitOrthogonal();
  g->e2 = g->e3.cross(g->e1);
}

// Sizes the grid to the cluster's extent in the plane and returns every point's height
// along e3 (from the origin).
std::vector<float> layOut(const Cloud& cloud, PlaneGrid* g) {
  float smin = kInf, smax = -kInf, tmin = kInf, tmax = -kInf;
  std::vector<float> heights;
  heights.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    const Eigen::Vector3f d = p.getVector3fMap() - g->origin;
    smin = std::min(smin, d.dot(g->e1));
    smax = std::max(smax, d.dot(g->e1));
    tmin = std::min(tmin, d.dot(g->e2));
    tmax = std::max(tmax, d.dot(g->e2));
    heights.push_back(d.dot(g->e3));
  }
  // Lattice-aligned: the extreme points fall on cell centres.
  g->s0 = smin - (kPad + 0.5f) * g->res;
  g->t0 = tmin - (kPad + 0.5f) * g->res;
  g->width = std::min(kMaxCellsPerSide, static_cast<int>(std::ceil((smax - smin) / g->res)) + 2 * kPad + 1);
  g->height = std::min(kMaxCellsPerSide, static_cast<int>(std::ceil((tmax - tmin) / g->res)) + 2 * kPad + 1);
  return heights;
}

// The highest point height of every occupied cell.
std::vector<float> cellTops(const Cloud& cloud, const std::vector<float>& heights, const PlaneGrid& g) {
  std::vector<float> top(static_cast<std::size_t>(g.width) * g.height, -kInf);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    int c;
    if (g.cell(cloud.points[i].getVector3fMap(), &c)) top[c] = std::max(top[c], heights[i]);
  }
  std::vector<float> occupied;
  for (float t : top)
    if (t > -kInf) occupied.push_back(t);
  return occupied;
}

struct Masks {
  std::vector<unsigned char> outline, body;
};

// The occupied cells (outline) and those reaching the body floor (body), closed.
Masks outlineAndBody(const Cloud& cloud, const std::vector<float>& heights, const PlaneGrid& g) {
  const int cells = g.width * g.height;
  std::vector<unsigned char> occupied(cells, 0), body(cells, 0);
  const float body_floor = g.body_floor;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    int c;
    if (!g.cell(cloud.points[i].getVector3fMap(), &c)) continue;
    occupied[c] = 1;
    if (heights[i] >= body_floor) body[c] = 1;
  }
  // Cells without depth (specular highlights, dropouts) enclosed by the bag belong to the
  // outline; they count against the seal through the rim projection's holes instead.
  Masks m;
  m.outline = fillEnclosed(close3x3(occupied, g.width, g.height), g.width, g.height, nullptr);
  // The body mask only gains enclosed cells that had no points (unseen), never low ones.
  m.body = fillEnclosed(close3x3(body, g.width, g.height), g.width, g.height, &occupied);
  for (int c = 0; c < cells; ++c) m.body[c] = m.body[c] && m.outline[c];
  return m;
}

// To the centre of the outermost inside cell (conservative by half a cell), in metres.
std::vector<float> metresToOutside(const std::vector<unsigned char>& mask, const PlaneGrid& g) {
  std::vector<float> d = distanceToOutside(mask, g.width, g.height);
  for (float& v : d) v = std::max(0.0f, (v - 1.0f) * g.res);
  return d;
}

}  // namespace

// Closing fills the one-cell gaps of the voxel sampling seen through the projection.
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

float bodyFloor(float top, float flange_level, float noise_band, double body_fraction) {
  const float floor = flange_level + static_cast<float>(body_fraction) * (top - flange_level);
  return std::min(floor, top - noise_band);
}

PlaneGrid buildGrid(const Cloud& cloud, const PlaneModel& table, const Eigen::Vector3f& viewpoint,
                    const SealAwareConfig& config) {
  PlaneGrid g;
  g.res = static_cast<float>(config.grid_resolution);
  setPrincipalFrame(cloud, table, viewpoint, &g);
  const std::vector<float> heights = layOut(cloud, &g);
  g.top = percentile(heights, kTopPercentile);
  g.flange_level = percentile(cellTops(cloud, heights, g), kFlangePercentile);
  g.depth = static_cast<float>(depthFrom(viewpoint, g.origin));
  g.body_floor = bodyFloor(g.top, g.flange_level, static_cast<float>(noiseBand(config, g.depth)), config.body_fraction);
  const Masks masks = outlineAndBody(cloud, heights, g);
  g.outline_distance = metresToOutside(masks.outline, g);
  g.body_distance = metresToOutside(masks.body, g);
  return g;
}

}  // namespace seal
}  // namespace bag_perception
