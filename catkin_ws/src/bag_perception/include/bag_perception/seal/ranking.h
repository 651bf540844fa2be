// seal_aware's ranking: tiers, then costs, then the spread of the list over the surface.
#pragma once

#include <vector>

#include "bag_perception/seal/candidate.h"

namespace bag_perception {
namespace seal {

// Whether candidates[a] ranks before candidates[b]: by tier; within kRejectedAfterRim by
// the seal cost first (past a limit, what decides is whether the cup seals at all); then
// by total; ties by evaluation order (a < b).
bool ranksBefore(const std::vector<Evaluated>& candidates, int a, int b);

// Every candidate's index in rank order, spread: after the best, each next one whose rim
// was projected lies at least min_separation (m) from every one listed before it; the
// candidates this skips (and those rejected before projection) follow in rank order.
std::vector<int> spreadRanking(const std::vector<Evaluated>& candidates, float min_separation);

}  // namespace seal
}  // namespace bag_perception
