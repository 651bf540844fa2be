#include "bag_perception/strategies.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace bag_perception {

namespace {

Eigen::Vector3f normalAt(const NormalCloud& normals, int i) {
  return normals.points[i].getNormalVector3fMap();
}

}  // namespace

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
