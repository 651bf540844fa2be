// Streaming core: frame-folder reading, the replay clock and the tracer's statistics.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <png.h>

#include "bag_perception/pcl_reference.h"
#include "bag_perception/stream.h"
#include "synthetic_scenes.h"

namespace bp = bag_perception;
namespace fs = std::filesystem;
namespace bt = bag_perception::testing;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bagpick_stream_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void touch(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }

void writePng(const fs::path& p, int w, int h, png_uint_32 format, const std::vector<uint8_t>& data) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = w;
  img.height = h;
  img.format = format;
  ASSERT_TRUE(png_image_write_to_file(&img, p.c_str(), 0, data.data(), 0, nullptr)) << img.message;
}

}  // namespace

TEST(FrameFolder, PairsCloudsWithImagesSortedByName) {
  const fs::path d = freshDir("pairs");
  touch(d / "b.pcd");
  touch(d / "b_color.png");
  touch(d / "a.pcd");
  touch(d / "a_color.png");
  touch(d / "a.json");
  touch(d / "lonely.pcd");        // no image: not a frame
  touch(d / "c_color.png");       // no cloud: not a frame
  touch(d / "a_depth_vis.png");   // other pictures are ignored
  const auto frames = bp::listFrameFolder(d.string());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].name, "a");
  EXPECT_EQ(frames[0].color, (d / "a_color.png").string());
  EXPECT_EQ(frames[0].info, (d / "a.json").string());
  EXPECT_EQ(frames[1].name, "b");
  EXPECT_EQ(frames[1].info, "");
  fs::remove_all(d);
}

TEST(FrameFolder, EmptyOrMissingFolderIsRefusedByName) {
  const fs::path d = freshDir("empty");
  touch(d / "only.pcd");
  EXPECT_THROW(bp::listFrameFolder(d.string()), std::runtime_error);
  try {
    bp::listFrameFolder((d / "missing").string());
    FAIL() << "a missing folder was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(FrameFolder, IntrinsicsFromTheFrameJson) {
  const fs::path d = freshDir("json");
  touch(d / "a.json", R"({"camera": {"width": 848, "height": 480, "fx": 421.5, "fy": 420.0, "cx": 424, "cy": 240.5}})");
  touch(d / "b.json", R"({"camera": {"width": 848}})");
  touch(d / "c.json", "not json");
  const auto k = bp::readIntrinsics((d / "a.json").string());
  ASSERT_TRUE(k.has_value());
  EXPECT_EQ(k->width, 848);
  EXPECT_EQ(k->height, 480);
  EXPECT_DOUBLE_EQ(k->fx, 421.5);
  EXPECT_DOUBLE_EQ(k->cy, 240.5);
  EXPECT_FALSE(bp::readIntrinsics((d / "b.json").string()).has_value());
  EXPECT_FALSE(bp::readIntrinsics((d / "c.json").string()).has_value());
  EXPECT_FALSE(bp::readIntrinsics((d / "none.json").string()).has_value());
  fs::remove_all(d);
}

TEST(FrameFolder, PngReadAsRgb8WhateverItsFormat) {
  const fs::path d = freshDir("png");
  writePng(d / "rgb.png", 3, 2, PNG_FORMAT_RGB, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18});
  writePng(d / "grey.png", 2, 1, PNG_FORMAT_GRAY, {0, 255});
  const bp::RgbImage rgb = bp::readRgbPng((d / "rgb.png").string());
  EXPECT_EQ(rgb.width, 3);
  EXPECT_EQ(rgb.height, 2);
  EXPECT_EQ(rgb.data, std::vector<uint8_t>({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18}));
  const bp::RgbImage grey = bp::readRgbPng((d / "grey.png").string());
  EXPECT_EQ(grey.data, std::vector<uint8_t>({0, 0, 0, 255, 255, 255}));
  touch(d / "bad.png", "not a png");
  EXPECT_THROW(bp::readRgbPng((d / "bad.png").string()), std::runtime_error);
  fs::remove_all(d);
}

TEST(RateSchedule, TicksAtFixedTimesWithoutDrift) {
  bp::RateSchedule s(30.0);
  s.start(100.0);
  // Each publish is found a little late; the deadlines stay on the t0 + k/30 grid.
  double now = 100.0;
  for (int k = 0; k < 90; ++k) {
    const double deadline = s.next(now);
    EXPECT_NEAR(deadline, 100.0 + k / 30.0, 1e-9) << k;
    now = deadline + 0.004;
  }
  EXPECT_EQ(s.skipped(), 0);
  EXPECT_EQ(s.ticks(), 90);
}

TEST(RateSchedule, LateTicksAreSkippedNotBurst) {
  bp::RateSchedule s(10.0);
  s.start(0.0);
  EXPECT_NEAR(s.next(0.0), 0.0, 1e-12);
  // A 0.35 s stall: ticks 0.1, 0.2 and 0.3 are due; only the latest (0.3) is published.
  EXPECT_NEAR(s.next(0.35), 0.3, 1e-12);
  EXPECT_EQ(s.skipped(), 2);
  EXPECT_NEAR(s.next(0.36), 0.4, 1e-12);  // back on the grid
  EXPECT_EQ(s.skipped(), 2);
  EXPECT_THROW(bp::RateSchedule(0.0), std::invalid_argument);
  EXPECT_THROW(bp::RateSchedule(NAN), std::invalid_argument);
}

TEST(TracerStatistics, NearestRankPercentile) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(bp::percentile(v, 50), 50);
  EXPECT_DOUBLE_EQ(bp::percentile(v, 99), 99);
  EXPECT_DOUBLE_EQ(bp::percentile(v, 100), 100);
  EXPECT_DOUBLE_EQ(bp::percentile(v, 0), 1);
  EXPECT_DOUBLE_EQ(bp::percentile({7}, 99), 7);
  EXPECT_TRUE(std::isnan(bp::percentile({}, 50)));
}

TEST(TracerStatistics, HistogramPercentilesWithinOnePercent) {
  bp::DurationHistogram h;
  EXPECT_TRUE(std::isnan(h.percentile(50)));
  for (int i = 1; i <= 1000; ++i) h.add(0.1 * i);  // 0.1 .. 100 ms
  EXPECT_NEAR(h.percentile(50), 50.0, 0.5);
  EXPECT_NEAR(h.percentile(99), 99.0, 0.99);
  EXPECT_NEAR(h.percentile(0), 0.1, 0.001);
  EXPECT_NEAR(h.mean(), 50.05, 1e-9);
  EXPECT_EQ(h.count(), 1000);
  h.add(5e6);  // beyond the last bin: counted there, not lost
  EXPECT_EQ(h.count(), 1001);
}

TEST(TracerStatistics, LatencyDropsAndErrorsPerStage) {
  constexpr int64_t ms = 1000000;
  bp::StreamTracer t("replay", 0.1, 0.5);  // 100 ms warm-up, frames settle 0.5 s after publishing
  // 40 frames at 10 Hz from t = 1 s; warm-up keeps frame 0 (1.0 s) out, frame 1 (1.1 s) in.
  for (int k = 0; k < 40; ++k) {
    const int64_t stamp = 1000 * ms + k * 100 * ms;
    t.add({"replay", stamp, stamp, stamp, 0, "published", {}});
    // /grasp_ne answers every frame but those with k % 10 == 3 (dropped): 5 ms wait,
    // k ms of work, 2 ms CPU; every 7th frame is an error.
    if (k % 10 != 3) {
      t.add({"/grasp_ne", stamp, stamp + 5 * ms, stamp + (5 + k) * ms, 2 * ms, k % 7 == 0 ? "no_cluster" : "pose",
             {{"to_cloud", 1 * ms}, {"grasp", k * ms}}});
    }
  }
  // A second report of a settled frame is late, not counted twice.
  t.add({"/grasp_ne", 1000 * ms + 100 * ms, 0, 0, 0, "pose", {}});
  nlohmann::json j = t.summary();
  // Frames 1..39 are in the window; up to 3.9 s - 0.5 s = 3.4 s (k <= 34) they settled.
  EXPECT_EQ(j["published"], 39);
  EXPECT_NEAR(j["published_rate_hz"].get<double>(), 10.0, 1e-6);
  EXPECT_EQ(j["settled"], 34);  // k = 1..34
  auto s = j["stages"]["/grasp_ne"];
  // k in 1..34 with k % 10 == 3: 3, 13, 23, 33 dropped.
  EXPECT_EQ(s["dropped"], 4);
  EXPECT_EQ(s["answered"], 30);
  EXPECT_EQ(s["late"], 1);
  // errors: k in 1..34, k % 7 == 0, k % 10 != 3: 7, 14, 21, 28 -> 4.
  EXPECT_EQ(s["errors"]["no_cluster"], 4);
  EXPECT_EQ(s["outputs"], 26);
  EXPECT_NEAR(s["wait_ms_p50"].get<double>(), 5.0, 0.05);
  EXPECT_NEAR(s["cpu_ms_mean"].get<double>(), 2.0, 1e-9);
  // Work = k ms over the 30 answered k; latency = 5 + k ms. The nearest-rank median of
  // {1,2,4,...,12,14,...,22,24,...,32,34} (30 values) is the 15th: 17.
  EXPECT_NEAR(s["work_ms_p50"].get<double>(), 17.0, 0.17);
  EXPECT_NEAR(s["latency_ms_p50"].get<double>(), 22.0, 0.22);
  EXPECT_NEAR(s["latency_ms_p99"].get<double>(), 39.0, 0.39);
  EXPECT_NEAR(s["steps_ms_p50"]["to_cloud"].get<double>(), 1.0, 0.01);
  EXPECT_NEAR(s["steps_ms_p50"]["grasp"].get<double>(), 17.0, 0.17);
  EXPECT_NEAR(s["answered_rate_hz"].get<double>(), 10.0 * 30 / 34, 1e-6);
  // The stream's end: advancing the clock settles the rest (k = 35..39, 39 % 10 != 3).
  t.advance(1000 * ms + 39 * 100 * ms + 500 * ms);
  j = t.summary();
  EXPECT_EQ(j["settled"], 39);
  EXPECT_EQ(j["stages"]["/grasp_ne"]["answered"], 35);
  EXPECT_EQ(j["stages"]["/grasp_ne"]["dropped"], 4);
}

// The benchmark's PCL-class anchor finds what Preprocess finds on a table with two boxes:
// the larger box as the largest cluster, every point of it above the table.
TEST(PclReference, LargestClusterIsTheLargerBox) {
  bt::Scene scene;
  scene.boxes.push_back(bt::boxOnTable(scene, {0.10f, 0.0f}, {0.16f, 0.12f, 0.06f}, 0.3f));
  scene.boxes.push_back(bt::boxOnTable(scene, {-0.15f, 0.05f}, {0.06f, 0.06f, 0.04f}, 0.0f));
  const bp::Cloud::Ptr cloud = bt::render(scene);
  const bp::PclReferenceResult r = bp::pclReferenceChain(*cloud, bp::PclReferenceConfig());
  EXPECT_EQ(r.clusters, 2);
  ASSERT_FALSE(r.largest_cluster->empty());
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : *r.largest_cluster) {
    EXPECT_LT(p.z, 0.8f - 0.005f);  // above the table (the camera looks down +z)
    centroid += p.getVector3fMap();
  }
  centroid /= static_cast<float>(r.largest_cluster->size());
  // The table normal is the camera's -z, so the box centres differ in x/y only.
  EXPECT_LT((centroid - scene.boxes[0].centre).head<2>().norm(), 0.02f);
  ASSERT_EQ(r.timings.size(), 5u);
  EXPECT_EQ(r.timings.back().first, "euclidean_clusters");
}
