#include "bag_perception/seal/ranking.h"

#include <algorithm>
#include <numeric>

namespace bag_perception {
namespace seal {

bool ranksBefore(const std::vector<Evaluated>& candidates, int a, int b) {
  const Evaluated& x = candidates[a];
  const Evaluated& y = candidates[b];
  if (x.tier != y.tier) return x.tier < y.tier;
  if (x.tier == RankTier::kRejectedAfterRim && x.terms.seal_cost != y.terms.seal_cost) {
    return x.terms.seal_cost < y.terms.seal_cost;
  }
  if (x.terms.total != y.terms.total) return x.terms.total < y.terms.total;
  return a < b;
}

std::vector<int> spreadRanking(const std::vector<Evaluated>& candidates, float min_separation) {
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ranksBefore(candidates, a, b); });
  std::vector<int> spread, skipped;
  for (int k : order) {
    const Eigen::Vector3f& p = candidates[k].grasp.position;
    const bool apart = std::all_of(spread.begin(), spread.end(), [&](int j) {
      return (candidates[j].grasp.position - p).norm() >= min_separation;
    });
    const bool projected = candidates[k].tier != RankTier::kRejectedBeforeRim;
    (apart && projected ? spread : skipped).push_back(k);
  }
  spread.insert(spread.end(), skipped.begin(), skipped.end());
  return spread;
}

}  // namespace seal
}  // namespace bag_perception
