#include "bag_perception/strategies.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

namespace bag_perception {

namespace {

float angleBetween(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.dot(b), -1.0f, 1.0f));
}

Eigen::Vector3f normalAt(const NormalCloud& normals, int i) {
  return normals.points[i].getNormalVector3fMap();
}

}  // namespace

// The one list of strategy names (the `strategy` parameter's values).
constexpr std::pair<Strategy, const char*> kStrategyNames[] = {
    {Strategy::kNormalError, "normal_error"}, {Strategy::kZError, "z_error"}, {Strategy::kAscc, "ascc"},
    {Strategy::kYoloBox, "yolo_box"}, {Strategy::kSealAware, "seal_aware"}};

bool parseStrategy(const std::string& name, Strategy* strategy) {
  for (const auto& [value, text] : kStrategyNames) {
    if (name == text) {
      *strategy = value;
      return true;
    }
  }
  return false;
}

std::string toString(Strategy strategy) {
  for (const auto& [value, text] : kStrategyNames) {
    if (value == strategy) return text;
  }
  return "unknown";
}

std::string strategyChoices() {
  std::string out;
  for (const auto& entry : kStrategyNames) out += (out.empty() ? "" : " | ") + std::string(entry.second);
  return out;
}

std::string validate(const ScoringConfig& c) {
  std::ostringstream err;
  if (!(c.query_radius > 0.0 && c.query_radius <= 0.2))
    err << "query_radius must be in (0, 0.2] m, got " << c.query_radius;
  else if (c.min_neighbours < 0)
    err << "min_neighbours must be >= 0, got " << c.min_neighbours;
  else if (c.max_candidates < 1)
    err << "max_candidates must be >= 1, got " << c.max_candidates;
  return err.str();
}

PointScores scorePoints(const SurfaceFeatures& features, Strategy strategy,
                        const Eigen::Vector3f& table_normal, double query_radius) {
  if (strategy == Strategy::kYoloBox || strategy == Strategy::kSealAware) {
    throw PerceptionError(ErrorCode::kBadConfig, toString(strategy) + " does not score cloud points one by one");
  }
  const Cloud& cloud = *features.points;
  const NormalCloud& normals = *features.normals;
  const std::size_t n = cloud.size();
  if (strategy == Strategy::kAscc && features.small_plane_curvature.size() != n) {
    throw PerceptionError(ErrorCode::kBadConfig, "ascc needs features computed with small planes");
  }
  const Eigen::Vector3f z_ref = table_normal.normalized();
  PointScores scores;
  scores.score.assign(n, std::numeric_limits<float>::quiet_NaN());
  scores.neighbours.assign(n, 0);

  std::vector<int> sphere;
  std::vector<float> sq_dist;
  for (std::size_t q = 0; q < n; ++q) {
    const Eigen::Vector3f n_q = normalAt(normals, static_cast<int>(q));
    if (!n_q.allFinite()) continue;
    features.tree->radiusSearch(cloud.points[q], query_radius, sphere, sq_dist);
    double sum = 0.0;
    int k = 0;
    for (int i : sphere) {
      const Eigen::Vector3f n_i = normalAt(normals, i);
      if (!n_i.allFinite()) continue;
      switch (strategy) {
        case Strategy::kNormalError: sum += angleBetween(n_q, n_i); break;   // eq. 7
        case Strategy::kZError: sum += angleBetween(z_ref, n_i); break;      // eq. 9
        case Strategy::kAscc: sum += features.small_plane_curvature[i]; break;  // eq. 11
        case Strategy::kYoloBox:
        case Strategy::kSealAware: break;
      }
      ++k;
    }
    scores.neighbours[q] = k;
    if (k > 0) scores.score[q] = static_cast<float>(sum / k);
  }
  return scores;
}

std::vector<GraspCandidate> selectCandidates(const SurfaceFeatures& features,
                                             const PointScores& scores,
                                             const ScoringConfig& config) {
  std::vector<int> eligible;
  for (std::size_t i = 0; i < scores.score.size(); ++i) {
    if (std::isfinite(scores.score[i]) && scores.neighbours[i] > config.min_neighbours) {
      eligible.push_back(static_cast<int>(i));
    }
  }
  if (eligible.empty()) {
    throw PerceptionError(ErrorCode::kNoCandidate,
                          "no point has more than min_neighbours=" +
                              std::to_string(config.min_neighbours) + " neighbours within r_q among " +
                              std::to_string(scores.score.size()) + " bag points");
  }
  const std::size_t count = std::min<std::size_t>(eligible.size(), config.max_candidates);
  // Ties broken by index so the ranking is deterministic.
  std::partial_sort(eligible.begin(), eligible.begin() + count, eligible.end(), [&](int a, int b) {
    return scores.score[a] != scores.score[b] ? scores.score[a] < scores.score[b] : a < b;
  });
  std::vector<GraspCandidate> out;
  out.reserve(count);
  for (std::size_t r = 0; r < count; ++r) {
    const int i = eligible[r];
    GraspCandidate c;
    c.position = features.points->points[i].getVector3fMap();
    c.normal = normalAt(*features.normals, i).normalized();
    c.score = scores.score[i];
    c.neighbours = scores.neighbours[i];
    c.index = i;
    out.push_back(c);
  }
  return out;
}

}  // namespace bag_perception
