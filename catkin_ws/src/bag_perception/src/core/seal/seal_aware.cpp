// sealAwareGrasps: the seal/ module's stages in order (support removal, outline grid,
// search, ranking), each timed.
#include "bag_perception/seal_aware.h"

#include <algorithm>
#include <string>

#include "bag_perception/seal/explain.h"
#include "bag_perception/seal/noise.h"
#include "bag_perception/seal/ranking.h"
#include "bag_perception/seal/search.h"
#include "bag_perception/seal/support.h"
#include "bag_perception/stage_timer.h"

namespace bag_perception {

namespace {

void throwOnBadConfig(const SealAwareConfig& config, const NormalConfig& normals, const ScoringConfig& scoring) {
  std::string problem = validate(config);
  if (problem.empty()) problem = validate(normals);
  if (problem.empty()) problem = validate(scoring);
  if (!problem.empty()) throw PerceptionError(ErrorCode::kBadConfig, problem);
}

// The body's centroid, blended with the detector box's centre point when there is a box.
Eigen::Vector3f centreOfMass(const Cloud& body, const SealAwareConfig& config, const BoxPrior* box) {
  Eigen::Vector3f com = Eigen::Vector3f::Zero();
  for (const auto& p : body.points) com += p.getVector3fMap();
  com /= static_cast<float>(body.size());
  if (box != nullptr) {
    const float w = static_cast<float>(config.box_centre_weight);
    com = (1.0f - w) * com + w * box->centre;
  }
  return com;
}

// The first max_candidates of the spread ranking, each with its reasons text.
void listRanked(const seal::SearchContext& ctx, std::vector<seal::Evaluated>* candidates, SealAwareResult* result) {
  const std::vector<int> ranked = seal::spreadRanking(*candidates, static_cast<float>(ctx.config.min_separation));
  const std::size_t count = std::min<std::size_t>(ranked.size(), ctx.scoring.max_candidates);
  for (std::size_t r = 0; r < count; ++r) {
    seal::Evaluated& e = (*candidates)[ranked[r]];
    e.terms.reasons = seal::describe(e, ctx.footprint, ctx.bag_priors, ctx.config);
    result->candidates.push_back(e.grasp);
    result->terms.push_back(e.terms);
  }
}

}  // namespace

SealAwareResult sealAwareGrasps(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table,
                                const NormalConfig& normal_config, const ScoringConfig& scoring,
                                const SealAwareConfig& config, const BoxPrior* box) {
  throwOnBadConfig(config, normal_config, scoring);
  if (!bag_cloud || bag_cloud->empty()) throw PerceptionError(ErrorCode::kEmptyInput, "bag cloud has no points");
  SealAwareResult result;
  StageTimer timer(&result.timings);
  const seal::SupportRemoval support = seal::removeSupport(bag_cloud, normal_config.viewpoint, config);
  const Cloud& body = *support.body;
  result.support_removed = support.removed;
  result.body_cloud.reset(new Cloud(body));
  timer.mark("support_removal");
  const seal::PlaneGrid grid = seal::buildGrid(body, table, normal_config.viewpoint, config);
  timer.mark("outline");
  const seal::CellNeighbours neighbours(body, grid);
  timer.mark("search_grid");

  // What the bag rests on: the removed support plane, else the bag's own principal plane
  // (a flat bag lies parallel to its support). A push off its normal slides the bag.
  result.support_normal = support.removed ? support.normal : grid.e3;
  result.centre_of_mass = centreOfMass(body, config, box);
  result.bag_priors = config.bag_priors == 1 || (config.bag_priors == -1 && box != nullptr);
  const seal::SearchContext context{body, grid, neighbours, config, scoring, box, table.normal.normalized(),
                                    result.support_normal, result.centre_of_mass,
                                    static_cast<float>(config.cup_radius + seal::outlineMargin(config, grid.depth)),
                                    normal_config.viewpoint, result.bag_priors};
  seal::TurnSearch search = seal::searchWithTurnFallback(context, &timer);
  result.evaluated = search.projected;
  result.turn_scale = search.turn_scale;
  if (search.turn_scale < 1.0f) timer.mark("turn_fallback");
  listRanked(context, &search.state.candidates, &result);
  timer.mark("ranking");
  return result;
}

}  // namespace bag_perception
