// seal_aware (seal_aware.h, the seal/ module) as a GraspStrategy: it reads the bag cluster and
// a detector box as a prior, predicts each candidate's seal and returns its terms as extras.
#include "bag_perception/seal_aware.h"

#include "bag_perception/grasp.h"
#include "bag_perception/seal_aware_strategy.h"

namespace bag_perception {

namespace {

class SealAware : public GraspStrategy {
 public:
  StrategyInputs inputs() const override {
    StrategyInputs in;
    in.box_prior = true;
    return in;
  }
  bool predictsSeal() const override { return true; }

  bool bestPredictedToSeal(const GraspResult& result) const override {
    const auto* extras = result.extrasAs<SealAwareExtras>();
    return extras != nullptr && !extras->terms.empty() && extras->terms.front().valid;
  }

  std::string noSealReason(const GraspResult& result) const override {
    const auto* extras = result.extrasAs<SealAwareExtras>();
    return extras == nullptr || extras->terms.empty() ? "" : extras->terms.front().reasons;
  }

  GraspResult graspBag(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table, const GraspConfig& config,
                       const BoxPrior* box) const override {
    SealAwareResult seal = sealAwareGrasps(bag_cloud, table, config.normals, config.scoring, config.seal, box);
    auto extras = std::make_shared<SealAwareExtras>();
    extras->terms = std::move(seal.terms);
    extras->body_cloud = seal.body_cloud;
    extras->support_removed = seal.support_removed;
    extras->evaluated = seal.evaluated;
    extras->centre_of_mass = seal.centre_of_mass;
    GraspResult result;
    result.candidates = std::move(seal.candidates);
    result.timings = std::move(seal.timings);
    result.extras = std::move(extras);
    return result;
  }
};

const StrategyRegistration kRegistration("seal_aware", [] { return std::make_unique<SealAware>(); });

}  // namespace

}  // namespace bag_perception
