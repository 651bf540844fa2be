// suctionnet: SuctionNet-1Billion's analytic suction score (peer_strategies.h) at every
// contact of the bag cloud: seal x wrench, best first; contacts that score 0 are not listed.
#include <algorithm>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "bag_perception/grasp.h"
#include "bag_perception/stage_timer.h"

namespace bag_perception {

namespace {

bool lowerWrench(const std::pair<double, int>& a, const std::pair<double, int>& b) {
  return a.first != b.first ? a.first < b.first : a.second > b.second;
}

struct Scored {
  GraspCandidate candidate;
  PeerTerms terms;
};

// (wrench, contact) of every contact whose wrench is above 0; a heap of them, highest
// wrench on top (ties: the earlier contact).
std::vector<std::pair<double, int>> contactsByWrench(const Cloud& bag, const BagMassEstimate& mass,
                                                     const Eigen::Vector3f& up, double r,
                                                     const SuctionNetConfig& sn) {
  std::vector<std::pair<double, int>> contacts;
  contacts.reserve(bag.size());
  for (std::size_t q = 0; q < bag.size(); ++q) {
    const double wrench = suctionNetWrench(bag.points[q].getVector3fMap(), mass, up, r, sn);
    if (wrench > 0.0) contacts.emplace_back(wrench, static_cast<int>(q));
  }
  std::make_heap(contacts.begin(), contacts.end(), lowerWrench);
  return contacts;
}

// Every contact that can be among the list's max_candidates best (score desc, then cloud
// order), scored. Contacts are taken by falling wrench: seal <= 1, so a score is at most its
// wrench rounded to float, and once that is below the list's last score no later contact can
// enter the list; neither their patch nor their seal is computed. The list is the same as
// scoring every contact.
std::vector<Scored> scoreContacts(const Cloud::ConstPtr& bag, const BagMassEstimate& mass, const PlaneModel& table,
                                  const GraspConfig& config) {
  const double r = config.scoring.query_radius;
  const SuctionNetConfig& sn = config.suctionnet;
  CupPatchFinder patches(bag, r, sn.rim_band, config.scoring.min_neighbours, config.normals.viewpoint);
  std::vector<std::pair<double, int>> contacts = contactsByWrench(*bag, mass, table.normal, r, sn);
  std::priority_queue<float, std::vector<float>, std::greater<float>> best;
  const std::size_t list_size = static_cast<std::size_t>(config.scoring.max_candidates);
  std::vector<Scored> scored;
  CupPatch patch;
  for (auto end = contacts.end(); end != contacts.begin(); --end) {
    std::pop_heap(contacts.begin(), end, lowerWrench);
    const double wrench = (end - 1)->first;
    if (best.size() == list_size && static_cast<float>(wrench) < best.top()) break;
    if (!patches.find((end - 1)->second, &patch)) continue;
    const SuctionSeal seal = suctionNetSeal(*bag, *patch.reach, patch.position, patch.normal, r, sn);
    if (seal.seal <= 0.0) continue;
    Scored s;
    s.terms.seal = seal.seal;
    s.terms.fit = seal.fit;
    s.terms.deform = seal.deform;
    s.terms.wrench = wrench;
    s.candidate.position = patch.position;
    s.candidate.normal = patch.normal;
    s.candidate.score = static_cast<float>(s.terms.seal * s.terms.wrench);
    s.candidate.neighbours = patch.points;
    s.candidate.index = patch.index;
    if (s.candidate.score <= 0.0f) continue;
    scored.push_back(s);
    best.push(s.candidate.score);
    if (best.size() > list_size) best.pop();
  }
  return scored;
}

class SuctionNet : public GraspStrategy {
 public:
  StrategyInputs inputs() const override { return {}; }

  GraspResult graspBag(const Cloud::ConstPtr& bag, const PlaneModel& table, const GraspConfig& config,
                       const BoxPrior*) const override {
    GraspResult result;
    StageTimer timer(&result.timings);
    result.bag_mass = estimateBagMass(*bag, table, config.mass);
    timer.mark("bag_mass");
    std::vector<Scored> scored = scoreContacts(bag, *result.bag_mass, table, config);
    timer.mark("scoring");
    if (scored.empty()) {
      throw PerceptionError(ErrorCode::kNoCandidate,
                            "suctionnet: no contact scores above 0 (every rim has an empty bin, an interior rise "
                            "or a wrench past its limit)");
    }
    const std::size_t keep = std::min<std::size_t>(scored.size(), config.scoring.max_candidates);
    std::partial_sort(scored.begin(), scored.begin() + keep, scored.end(), [](const Scored& a, const Scored& b) {
      return a.candidate.score != b.candidate.score ? a.candidate.score > b.candidate.score
                                                    : a.candidate.index < b.candidate.index;
    });
    auto extras = std::make_shared<PeerExtras>();
    for (std::size_t i = 0; i < keep; ++i) {
      result.candidates.push_back(scored[i].candidate);
      extras->terms.push_back(scored[i].terms);
    }
    result.extras = extras;
    timer.mark("selection");
    return result;
  }
};

const StrategyRegistration kRegistration("suctionnet", [] { return std::make_unique<SuctionNet>(); });

}  // namespace

}  // namespace bag_perception
