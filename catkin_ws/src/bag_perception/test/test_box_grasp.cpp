// YOLO box centre -> 3D point (nearest valid pixel when NaN) -> normal.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "bag_perception/box_grasp.h"
#include "synthetic_scenes.h"

namespace bp = bag_perception;
namespace bt = bag_perception::testing;

namespace {

bt::Scene tiltedTable() {
  bt::Scene scene;
  scene.table_normal = bt::tiltedNormal(15.0f * M_PI / 180.0);
  return scene;
}

bp::ErrorCode codeOf(const bp::Cloud& cloud, const bp::PixelBox& box) {
  try {
    bp::boxCentreGrasp(cloud, box, bp::BoxGraspConfig());
  } catch (const bp::PerceptionError& e) {
    return e.code();
  }
  ADD_FAILURE() << "no exception";
  return bp::ErrorCode::kBadConfig;
}

}  // namespace

TEST(BoxGrasp, CentrePixelAndItsNormal) {
  const bt::Scene scene = tiltedTable();
  const bp::Cloud::Ptr cloud = bt::render(scene);
  const bp::BoxGraspResult r = bp::boxCentreGrasp(*cloud, {300, 200, 360, 260}, bp::BoxGraspConfig());
  EXPECT_EQ(r.pixel_u, 330);
  EXPECT_EQ(r.pixel_v, 230);
  EXPECT_EQ((r.candidate.position - cloud->at(330, 230).getVector3fMap()).norm(), 0.0f);
  const float cos_angle = r.candidate.normal.dot(scene.table_normal.normalized());
  EXPECT_GT(cos_angle, std::cos(2.0f * M_PI / 180.0f));  // within 2 deg, facing the camera
  EXPECT_LT(r.candidate.score, 1e-4f);                    // a plane
}

TEST(BoxGrasp, NaNCentreUsesNearestValidPixel) {
  const bp::Cloud::Ptr cloud = bt::render(tiltedTable());
  // A NaN disc of radius 6 px at the centre (330, 230): the nearest valid pixels are the
  // first ones outside it, at squared pixel distance 37.
  for (int v = 200; v <= 260; ++v) {
    for (int u = 300; u <= 360; ++u) {
      if ((u - 330) * (u - 330) + (v - 230) * (v - 230) <= 36) {
        cloud->at(u, v).x = cloud->at(u, v).y = cloud->at(u, v).z = std::numeric_limits<float>::quiet_NaN();
      }
    }
  }
  const bp::BoxGraspResult r = bp::boxCentreGrasp(*cloud, {300, 200, 360, 260}, bp::BoxGraspConfig());
  const int du = r.pixel_u - 330, dv = r.pixel_v - 230;
  EXPECT_EQ(du * du + dv * dv, 37);  // the first integer radius^2 outside the disc
  EXPECT_TRUE(r.candidate.position.allFinite());
}

TEST(BoxGrasp, BoxPartlyOutsideIsClipped) {
  const bp::Cloud::Ptr cloud = bt::render(tiltedTable());
  const bp::BoxGraspResult r = bp::boxCentreGrasp(*cloud, {600, 400, 700, 500}, bp::BoxGraspConfig());
  EXPECT_EQ(r.centre_u, (600 + 639) / 2);
  EXPECT_EQ(r.centre_v, (400 + 479) / 2);
}

TEST(BoxGrasp, Errors) {
  const bp::Cloud::Ptr cloud = bt::render(tiltedTable());
  EXPECT_EQ(codeOf(*cloud, {700, 10, 800, 50}), bp::ErrorCode::kBoxOutsideImage);
  EXPECT_EQ(codeOf(*cloud, {-50, -50, -1, -1}), bp::ErrorCode::kBoxOutsideImage);
  EXPECT_EQ(codeOf(*cloud, {50, 50, 40, 60}), bp::ErrorCode::kBoxOutsideImage);

  bp::Cloud unorganized;
  unorganized.push_back(bp::Point(0, 0, 1));
  EXPECT_EQ(codeOf(unorganized, {0, 0, 1, 1}), bp::ErrorCode::kNotOrganized);

  bp::Cloud holes = *cloud;
  for (int v = 100; v <= 120; ++v)
    for (int u = 100; u <= 120; ++u) holes.at(u, v).x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(codeOf(holes, {100, 100, 120, 120}), bp::ErrorCode::kNoValidPixel);
}

// The region the nodelet converts instead of the whole frame: on the cropped cloud, with
// the box moved by the region's corner, the grasp is the same, bit for bit, for boxes in
// the middle, at every edge, partly outside, and with the centre on a NaN hole.
TEST(BoxGrasp, SameResultOnTheBoxRegionOnly) {
  const bt::Scene scene = tiltedTable();
  const bp::Cloud::Ptr cloud = bt::render(scene);
  for (int v = 215; v <= 245; ++v) {
    for (int u = 315; u <= 345; ++u) cloud->at(u, v).z = std::numeric_limits<float>::quiet_NaN();
  }
  const int W = static_cast<int>(cloud->width), H = static_cast<int>(cloud->height);
  const bp::BoxGraspConfig config;
  const std::vector<bp::PixelBox> boxes = {{300, 200, 360, 260}, {0, 0, 40, 30},        {W - 41, H - 31, W - 1, H - 1},
                                           {-50, 100, 30, 180},  {W - 20, -40, W + 60, 50}, {10, 10, 10, 10}};
  for (const bp::PixelBox& box : boxes) {
    const auto region = bp::boxGraspRegion(box, W, H, config);
    ASSERT_TRUE(region.has_value());
    EXPECT_GE(region->xmin, 0);
    EXPECT_LE(region->xmax, W - 1);
    bp::Cloud crop(region->xmax - region->xmin + 1, region->ymax - region->ymin + 1);
    for (int v = region->ymin; v <= region->ymax; ++v) {
      for (int u = region->xmin; u <= region->xmax; ++u) crop.at(u - region->xmin, v - region->ymin) = cloud->at(u, v);
    }
    const bp::BoxGraspResult full = bp::boxCentreGrasp(*cloud, box, config);
    const bp::BoxGraspResult part = bp::boxCentreGrasp(crop, bp::relativeTo(box, *region), config);
    EXPECT_EQ(part.pixel_u + region->xmin, full.pixel_u);
    EXPECT_EQ(part.pixel_v + region->ymin, full.pixel_v);
    EXPECT_EQ(part.centre_u + region->xmin, full.centre_u);
    EXPECT_EQ(part.candidate.position, full.candidate.position);
    EXPECT_EQ(part.candidate.normal, full.candidate.normal);
    EXPECT_EQ(part.candidate.score, full.candidate.score);
    EXPECT_EQ(part.candidate.neighbours, full.candidate.neighbours);
  }
  // A 60x60 box needs (60 + 2 * 25)^2 pixels, not the frame.
  const auto r = bp::boxGraspRegion({300, 200, 359, 259}, W, H, config);
  EXPECT_EQ(r->xmin, 275);
  EXPECT_EQ(r->xmax, 384);
  EXPECT_FALSE(bp::boxGraspRegion({W, 0, W + 10, 10}, W, H, config).has_value());
  EXPECT_FALSE(bp::boxGraspRegion({-20, -20, -1, 5}, W, H, config).has_value());
  EXPECT_FALSE(bp::boxGraspRegion({20, 20, 10, 30}, W, H, config).has_value());
}
