// Presets (config/<method>.yaml) and the PerceptionPipeline built from them.
#include <gtest/gtest.h>

#include "bag_perception/pipeline.h"
#include "bag_perception/presets.h"
#include "synthetic_scenes.h"

namespace bp = bag_perception;
namespace bt = bag_perception::testing;

namespace {

bp::PipelineConfig fromPreset(const std::string& name) {
  bp::PipelineConfig config;
  const std::string problem =
      bp::applyPresetFile(bp::resolvePreset(name, bp::defaultPresetDirectory()), &config);
  EXPECT_EQ(problem, "") << name;
  return config;
}

std::string applyText(const std::string& yaml) {
  bp::PipelineConfig config;
  return bp::applyPresetText(yaml, "test.yaml", &config);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Presets, EveryShippedPresetLoadsAndBuildsAPipelineOfItsStrategy) {
  const std::vector<std::string> names = bp::listPresets(bp::defaultPresetDirectory());
  ASSERT_EQ(names, (std::vector<std::string>{"ascc", "normal_error", "seal_aware", "seal_aware_fused", "yolo_box",
                                             "z_error"}));
  for (const auto& name : names) {
    const bp::PerceptionPipeline pipeline(fromPreset(name));
    EXPECT_EQ(name.rfind(bp::toString(pipeline.strategy()), 0), 0u) << name;
  }
}

TEST(Presets, PaperPresetsKeepThePaperDefaultsAndSealAwareReadsEveryVoxel) {
  const bp::PipelineConfig defaults;
  for (const char* name : {"normal_error", "z_error", "ascc", "yolo_box"}) {
    EXPECT_EQ(fromPreset(name).preprocess.keep_nearest_fraction, defaults.preprocess.keep_nearest_fraction) << name;
    EXPECT_EQ(fromPreset(name).fusion.frames, 1) << name;
  }
  EXPECT_EQ(fromPreset("seal_aware").preprocess.keep_nearest_fraction, 1.0);
  EXPECT_EQ(fromPreset("seal_aware").fusion.frames, 1);
  EXPECT_EQ(fromPreset("seal_aware_fused").preprocess.keep_nearest_fraction, 1.0);
  EXPECT_EQ(fromPreset("seal_aware_fused").fusion.frames, 5);
}

TEST(Presets, ANameIsLookedUpInTheDirectoryAndAPathIsKept) {
  EXPECT_EQ(bp::resolvePreset("seal_aware", "/cfg"), "/cfg/seal_aware.yaml");
  EXPECT_EQ(bp::resolvePreset("./mine.yaml", "/cfg"), "./mine.yaml");
  EXPECT_EQ(bp::resolvePreset("mine.yaml", "/cfg"), "mine.yaml");
  EXPECT_EQ(bp::resolvePreset("/abs/x", "/cfg"), "/abs/x");
}

TEST(Presets, BadContentIsRefusedNamingTheFileAndKey) {
  EXPECT_TRUE(contains(applyText("no_such_key: 1"), "test.yaml: unknown key 'no_such_key'"));
  EXPECT_TRUE(contains(applyText("no_such_key: abc"), "unknown key 'no_such_key'"));
  EXPECT_TRUE(contains(applyText("voxel_leaf_size: fine"), "voxel_leaf_size must be a number"));
  EXPECT_TRUE(contains(applyText("min_cluster_size: 2.5"), "integer"));
  EXPECT_TRUE(contains(applyText("strategy: best"), "strategy must be"));
  EXPECT_TRUE(contains(applyText("fusion_method: mode"), "fusion_method must be"));
  EXPECT_TRUE(contains(applyText("query_radius: [1, 2]"), "query_radius must be a single value"));
  EXPECT_TRUE(contains(applyText("- a\n- b"), "must be a mapping"));
  EXPECT_TRUE(contains(applyText("a: [unclosed"), "not YAML"));
  bp::PipelineConfig config;
  EXPECT_TRUE(contains(bp::applyPresetFile("/nonexistent/p.yaml", &config), "/nonexistent/p.yaml: cannot be read"));
}

TEST(Presets, KeysSetTheirFieldsAndAnEmptyFileChangesNothing) {
  bp::PipelineConfig config;
  ASSERT_EQ(bp::applyPresetText("strategy: ascc\nquery_radius: 0.03\nfusion_method: mean\nfusion_frames: 3",
                                "t", &config), "");
  EXPECT_EQ(config.grasp.strategy, bp::Strategy::kAscc);
  EXPECT_DOUBLE_EQ(config.grasp.scoring.query_radius, 0.03);
  EXPECT_EQ(config.fusion.method, bp::FusionMethod::kMean);
  EXPECT_EQ(config.fusion.frames, 3);
  bp::PipelineConfig untouched;
  ASSERT_EQ(bp::applyPresetText("# only a comment\n", "t", &untouched), "");
  EXPECT_EQ(untouched.grasp.strategy, bp::Strategy::kNormalError);
  EXPECT_EQ(untouched.preprocess.keep_nearest_fraction, bp::PipelineConfig().preprocess.keep_nearest_fraction);
}

TEST(Pipeline, RefusesAnInvalidConfigAndMisusedStages) {
  bp::PipelineConfig bad;
  bad.preprocess.voxel_leaf_size = -1.0;
  try {
    bp::PerceptionPipeline pipeline(bad);
    FAIL() << "an invalid config was accepted";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kBadConfig);
    EXPECT_TRUE(contains(e.what(), "voxel_leaf_size"));
  }
  const bp::PerceptionPipeline yolo(fromPreset("yolo_box"));
  const bp::Cloud::Ptr cloud = bt::render(bt::Scene());
  EXPECT_THROW(yolo.run({cloud}, std::nullopt), bp::PerceptionError);
  const bp::PerceptionPipeline ne(fromPreset("normal_error"));
  EXPECT_THROW(ne.graspBox(*cloud, bp::PixelBox{0, 0, 10, 10}), bp::PerceptionError);
  EXPECT_THROW(ne.run({}, std::nullopt), bp::PerceptionError);
}

TEST(Pipeline, RunEqualsItsStagesCalledInTurn) {
  bt::Scene scene;
  scene.boxes = {bt::boxOnTable(scene, {0.0f, 0.0f}, {0.12f, 0.19f, 0.04f}, 0.3f)};
  const bp::Cloud::Ptr cloud = bt::render(scene);
  for (const char* name : {"normal_error", "seal_aware"}) {
    const bp::PerceptionPipeline pipeline(fromPreset(name));
    const bp::FrameResult whole = pipeline.run({cloud}, std::nullopt);
    const bp::PreprocessResult pre = pipeline.preprocess(*cloud);
    const bp::GraspResult grasp = pipeline.graspBag(pre.bag_cloud, pre.table);
    ASSERT_TRUE(whole.preprocess.has_value());
    EXPECT_EQ(whole.preprocess->bag_cloud->size(), pre.bag_cloud->size()) << name;
    ASSERT_EQ(whole.grasp.candidates.size(), grasp.candidates.size()) << name;
    EXPECT_TRUE(whole.grasp.candidates.front().position.isApprox(grasp.candidates.front().position)) << name;
    EXPECT_EQ(whole.timings.size(), pre.timings.size() + grasp.timings.size()) << name;
  }
}

TEST(Pipeline, FusesSeveralFramesAndPassesOneUnchanged) {
  const bp::PerceptionPipeline pipeline(fromPreset("seal_aware_fused"));
  const bp::Cloud::Ptr a = bt::render(bt::Scene(), 1), b = bt::render(bt::Scene(), 2), c = bt::render(bt::Scene(), 3);
  EXPECT_EQ(pipeline.fuse({a}).get(), a.get());
  const bp::Cloud::ConstPtr fused = pipeline.fuse({a, b, c});
  EXPECT_NE(fused.get(), a.get());
  EXPECT_EQ(fused->width, a->width);
  EXPECT_EQ(fused->height, a->height);
}
