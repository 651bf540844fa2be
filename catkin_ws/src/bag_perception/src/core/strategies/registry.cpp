// The strategy registry (name -> one instance; strategies hold no state, their settings come
// with each call) and GraspStrategy's defaults.
#include <map>

#include "bag_perception/grasp.h"
#include "bag_perception/grasp_strategy.h"

namespace bag_perception {

namespace {

// Built on first use, so a strategy file's StrategyRegistration may run before any other.
std::map<std::string, std::unique_ptr<GraspStrategy>>& registry() {
  static std::map<std::string, std::unique_ptr<GraspStrategy>> strategies;
  return strategies;
}

}  // namespace

bool registerStrategy(const std::string& name, const StrategyFactory& factory) {
  return registry().emplace(name, factory()).second;
}

const GraspStrategy* findStrategy(const std::string& name) {
  const auto it = registry().find(name);
  return it == registry().end() ? nullptr : it->second.get();
}

const GraspStrategy& strategyNamed(const std::string& name) {
  const GraspStrategy* strategy = findStrategy(name);
  if (strategy == nullptr) {
    throw PerceptionError(ErrorCode::kBadConfig, "strategy must be " + strategyChoices() + ", got '" + name + "'");
  }
  return *strategy;
}

std::vector<std::string> strategyNames() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry.first);
  return names;
}

std::string strategyChoices() {
  std::string out;
  for (const auto& name : strategyNames()) out += (out.empty() ? "" : " | ") + name;
  return out;
}

bool parseStrategy(const std::string& name, std::string* strategy) {
  if (findStrategy(name) == nullptr) return false;
  *strategy = name;
  return true;
}

bool GraspStrategy::bestPredictedToSeal(const GraspResult&) const { return true; }

std::string GraspStrategy::noSealReason(const GraspResult&) const { return ""; }

GraspResult GraspStrategy::graspBag(const Cloud::ConstPtr&, const PlaneModel&, const GraspConfig& config,
                                    const BoxPrior*) const {
  throw PerceptionError(ErrorCode::kBadConfig, config.strategy + " needs a box: use boxCentreGrasp");
}

BoxGraspResult GraspStrategy::graspBox(const Cloud&, const PixelBox&, const GraspConfig& config) const {
  throw PerceptionError(ErrorCode::kBadConfig, config.strategy + " does not grasp a box centre");
}

}  // namespace bag_perception
