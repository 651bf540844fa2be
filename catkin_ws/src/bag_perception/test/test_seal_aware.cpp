// seal_aware on constructed clouds with known answers: the distance transform,
// the graspable area from the outline, the rim projection (planarity on a cylinder,
// coverage, holes), port / seam rejection, the detector box, support removal, and the
// strategy on a ray-cast table scene through the normal pipeline.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "bag_perception/grasp.h"
#include "bag_perception/point_scoring.h"
#include "bag_perception/seal_aware_strategy.h"
#include "bag_perception/preprocess.h"
#include "bag_perception/seal/noise.h"
#include "bag_perception/seal_aware.h"
#include "synthetic_scenes.h"

namespace bp = bag_perception;
namespace bt = bag_perception::testing;

namespace {

// Camera at the origin looking along +z; the table is the plane z = 0.8 (normal toward
// the camera = -z). A height field above the table becomes z = 0.8 - h.
constexpr float kTableZ = 0.8f;

bp::PlaneModel tablePlane() {
  bp::PlaneModel plane;
  plane.normal = Eigen::Vector3f(0.0f, 0.0f, -1.0f);
  plane.d = kTableZ;  // n.p + d = -z + 0.8
  return plane;
}

// Samples h(x, y) on a `step` lattice over [x0,x1]x[y0,y1]; NaN heights are holes.
bp::Cloud::Ptr heightField(float x0, float x1, float y0, float y1, float step,
                           const std::function<float(float, float)>& h) {
  bp::Cloud::Ptr cloud(new bp::Cloud);
  const int nx = static_cast<int>(std::lround((x1 - x0) / step));
  const int ny = static_cast<int>(std::lround((y1 - y0) / step));
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const float x = x0 + i * step, y = y0 + j * step;
      const float z = h(x, y);
      if (std::isfinite(z)) cloud->push_back(bp::Point(x, y, kTableZ - z));
    }
  }
  return cloud;
}

// Every point a candidate (the default evaluates a 10 mm lattice), to check each one.
bp::SealAwareConfig everyPoint() {
  bp::SealAwareConfig c;
  c.candidate_stride = 1;
  return c;
}

bp::SealAwareResult run(const bp::Cloud::Ptr& cloud, const bp::SealAwareConfig& config = everyPoint(),
                        const bp::BoxPrior* box = nullptr, int max_candidates = 100000) {
  bp::ScoringConfig scoring;
  scoring.max_candidates = max_candidates;  // every point, to check each one
  return bp::sealAwareGrasps(cloud, tablePlane(), bp::NormalConfig(), scoring, config, box);
}

// The cup radius plus the outline margin at the depth of a face 30 mm above the table.
float footprint(const bp::SealAwareConfig& c = bp::SealAwareConfig()) {
  return static_cast<float>(c.cup_radius + bp::seal::outlineMargin(c, kTableZ - 0.03f));
}

}  // namespace

TEST(SealAwareGrid, DistanceTransformOfARectangleAndAHole) {
  const int w = 20, h = 10;
  std::vector<unsigned char> mask(w * h, 1);
  std::vector<float> d = bp::distanceToOutside(mask, w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      // Nearest outside cell: straight across to the border (outside the grid).
      const float expected = static_cast<float>(std::min(std::min(x + 1, w - x), std::min(y + 1, h - y)));
      EXPECT_FLOAT_EQ(d[y * w + x], expected) << x << "," << y;
    }
  }
  mask[5 * w + 10] = 0;
  d = bp::distanceToOutside(mask, w, h);
  EXPECT_FLOAT_EQ(d[5 * w + 10], 0.0f);
  EXPECT_FLOAT_EQ(d[5 * w + 12], 2.0f);
  EXPECT_FLOAT_EQ(d[3 * w + 12], std::sqrt(8.0f));  // diagonal to the hole, border is 4 away
}

TEST(SealAwareBoundary, ValidOnlyWhereTheFootprintFitsInsideTheOutline) {
  // A flat 200 x 120 mm patch 30 mm above the table: the footprint (30 mm) fits only in
  // the inner 140 x 60 mm rectangle.
  const float hx = 0.10f, hy = 0.06f;
  const auto cloud = heightField(-hx, hx, -hy, hy, 0.005f, [](float, float) { return 0.03f; });
  const bp::SealAwareResult r = run(cloud);
  EXPECT_FALSE(r.support_removed);
  ASSERT_EQ(r.candidates.size(), cloud->size());
  const float f = footprint();
  const float tol = 0.0025f;  // half a grid cell
  int valid = 0, edge = 0;
  for (std::size_t k = 0; k < r.candidates.size(); ++k) {
    const Eigen::Vector3f p = r.candidates[k].position;
    const float to_edge = std::min(hx - std::abs(p.x()), hy - std::abs(p.y()));
    EXPECT_NEAR(r.terms[k].boundary_distance, to_edge, 1e-4f) << p.transpose();
    if (r.terms[k].valid) {
      ++valid;
      EXPECT_GE(to_edge, f - tol) << p.transpose();
      EXPECT_GT(r.terms[k].rim_coverage, 0.99f);
      EXPECT_LT(r.terms[k].rim_max_deviation, 1e-4f);
      EXPECT_LT(r.terms[k].approach_angle, 0.01f);
    } else if (to_edge < f - tol) {
      ++edge;
      EXPECT_EQ(r.terms[k].reasons.rfind("rejected: edge", 0), 0u) << r.terms[k].reasons;
    }
    if (to_edge > f + tol) EXPECT_TRUE(r.terms[k].valid) << r.terms[k].reasons;
  }
  EXPECT_GT(valid, 100);
  EXPECT_GT(edge, 500);
  // Valid candidates come first; the best is at the centre of mass (the patch centre).
  EXPECT_TRUE(r.terms.front().valid);
  EXPECT_LT(r.candidates.front().position.head<2>().norm(), 0.004f);
  EXPECT_LT(r.terms.front().moment_arm, 0.004f);
  EXPECT_NEAR(r.candidates.front().normal.z(), -1.0f, 1e-3f);
  // The list is spread: valid entries up to the first one closer than min_separation to
  // an earlier entry are pairwise apart; without the spread it is in score order.
  std::size_t apart = 0;
  while (apart < r.terms.size() && r.terms[apart].valid) {
    bool far = true;
    for (std::size_t j = 0; j < apart; ++j)
      far = far && (r.candidates[j].position - r.candidates[apart].position).norm() >= 0.015f;
    if (!far) break;
    ++apart;
  }
  EXPECT_GT(apart, 10u);
  for (std::size_t k = 1; k < apart; ++k) EXPECT_LE(r.terms[k - 1].total, r.terms[k].total);
  bp::SealAwareConfig unspread = everyPoint();
  unspread.min_separation = 0.0;
  const bp::SealAwareResult ordered = run(cloud, unspread);
  for (std::size_t k = 1; k < ordered.terms.size(); ++k) {
    if (ordered.terms[k].valid) EXPECT_LE(ordered.terms[k - 1].total, ordered.terms[k].total);
  }
  // The 10 mm lattice alone: a quarter of the candidates, the same best point.
  bp::SealAwareConfig coarse;
  coarse.refine_candidates = 0;
  const bp::SealAwareResult lattice = run(cloud, coarse);
  EXPECT_NEAR(static_cast<double>(lattice.candidates.size()) / cloud->size(), 0.25, 0.03);
  EXPECT_LT(lattice.candidates.front().position.head<2>().norm(), 0.004f);
  // With the default refinement: the points around the 8 best lattice nodes join (up to
  // the 3x3 cells around each, the node itself already counted).
  const bp::SealAwareResult refined = run(cloud, bp::SealAwareConfig());
  EXPECT_GT(refined.candidates.size(), lattice.candidates.size());
  EXPECT_LE(refined.candidates.size(), lattice.candidates.size() + 8u * 12u);
  EXPECT_LT(refined.candidates.front().position.head<2>().norm(), 0.004f);
}

TEST(SealAwareRim, CylinderRimDeviationMatchesTheClosedForm) {
  // Cup on top of a cylinder of radius Rc (axis along x): the rim height is
  // -rho^2 sin^2(phi) / (2 Rc); its least-squares plane leaves R^2 cos(2 phi) / (4 Rc).
  const float Rc = 0.10f;
  const auto cloud = heightField(-0.05f, 0.05f, -0.05f, 0.05f, 0.0005f, [&](float, float y) {
    return std::sqrt(Rc * Rc - y * y) - Rc;
  });
  bp::SealAwareConfig config;
  config.rim_band = 0.00025;
  config.rim_bins = 36;
  std::vector<int> all(cloud->size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const Eigen::Vector3f centre(0.0f, 0.0f, kTableZ);
  const bp::RimProjection rim = bp::projectRim(*cloud, all, centre, Eigen::Vector3f(0, 0, -1), config);
  const float R = 0.025f;
  const float amplitude = R * R / (4.0f * Rc);  // 1.5625 mm
  EXPECT_NEAR(rim.max_deviation, amplitude, 0.06f * amplitude);
  EXPECT_NEAR(rim.rms, amplitude / std::sqrt(2.0f), 0.06f * amplitude);
  EXPECT_FLOAT_EQ(rim.coverage, 1.0f);
  EXPECT_FLOAT_EQ(rim.hole_fraction, 0.0f);
  // The crest (y = 0) rises above the rim plane by the same amplitude.
  EXPECT_NEAR(rim.interior_rise, amplitude, 0.06f * amplitude);
  EXPECT_LT(std::acos(std::min(1.0f, -rim.plane_normal.z())), 1e-3f);
}

TEST(SealAwareRim, DomeSealsOnItsRimAndRisesInside) {
  // Cup on top of a sphere of radius Rs: every rim point at rho = R lies in one plane, so
  // the rim deviation is ~0 even over the full 8 mm annulus (its points lie at heights
  // from -(R-band)^2/2Rs to -(R+band)^2/2Rs); the crest rises R^2 / (2 Rs) above it.
  const float Rs = 0.08f;
  const auto cloud = heightField(-0.05f, 0.05f, -0.05f, 0.05f, 0.001f, [&](float x, float y) {
    return std::sqrt(Rs * Rs - x * x - y * y) - Rs;
  });
  const bp::SealAwareConfig config;  // 4 mm band, 24 bins
  std::vector<int> all(cloud->size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const bp::RimProjection rim =
      bp::projectRim(*cloud, all, Eigen::Vector3f(0.0f, 0.0f, kTableZ), Eigen::Vector3f(0, 0, -1), config);
  const float R = 0.025f;
  EXPECT_LT(rim.max_deviation, 0.0001f);
  EXPECT_LT(rim.perimeter_stretch, 0.001f);
  // The interior cells' means: the inner ring (rho < 10.5 mm) lies 0.2-0.7 mm below the crest.
  const float crest = R * R / (2.0f * Rs);  // 3.9 mm
  EXPECT_LT(rim.interior_rise, crest);
  EXPECT_GT(rim.interior_rise, crest - 0.0008f);
  EXPECT_FLOAT_EQ(rim.coverage, 1.0f);
}

TEST(SealAwareRim, TiltedPlaneGivesItsNormalAndHolesCount) {
  // A plane tilted 20 deg about x; a 12 mm hole at the centre empties the whole inner ring
  // (radius (R - band) / 2 = 10.5 mm): half of the 16 interior cells.
  const float tilt = 20.0f * static_cast<float>(M_PI) / 180.0f;
  auto plane = [&](float, float y) { return std::tan(tilt) * y; };
  auto holed = [&](float x, float y) {
    return x * x + y * y < 0.012f * 0.012f ? std::numeric_limits<float>::quiet_NaN() : plane(x, y);
  };
  const bp::SealAwareConfig config;
  for (bool with_hole : {false, true}) {
    const auto cloud = heightField(-0.05f, 0.05f, -0.05f, 0.05f, 0.001f,
                                   with_hole ? std::function<float(float, float)>(holed) : plane);
    std::vector<int> all(cloud->size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    const Eigen::Vector3f centre(0.0f, 0.0f, kTableZ);
    // Projected along the table normal, not the surface normal: the rim plane still
    // recovers the 20 deg tilt.
    const bp::RimProjection rim = bp::projectRim(*cloud, all, centre, Eigen::Vector3f(0, 0, -1), config);
    const Eigen::Vector3f truth = Eigen::Vector3f(0.0f, -std::sin(tilt), -std::cos(tilt));
    EXPECT_LT(std::acos(std::min(1.0f, rim.plane_normal.dot(truth))), 1e-3f) << rim.plane_normal.transpose();
    EXPECT_LT(rim.max_deviation, 1e-5f);
    // Projected along the table normal the rim lands on the slope: between the 24 bins the
    // chord grows by up to 1 / cos(20 deg) - 1 = 6.4 % (a cup on this axis stretches so).
    EXPECT_NEAR(rim.perimeter_stretch, 1.0f / std::cos(tilt) - 1.0f, 0.004f);
    EXPECT_FLOAT_EQ(rim.coverage, 1.0f);
    EXPECT_FLOAT_EQ(rim.hole_fraction, with_hole ? 0.5f : 0.0f);
  }
}

TEST(SealAwarePorts, FlangeAndPortEndAreRejected) {
  // A frozen-bag-like height field: body 160 x 100 mm, flat top 35 mm above the table,
  // a 10 mm seam flange around it at 8 mm and a 30 mm port flange at +x carrying two
  // port tubes (radius 4 mm along x). Flat and parallel to the table, like the paper's
  // port failures; the outline alone would accept the port end.
  const float bx = 0.08f, by = 0.05f;
  auto h = [&](float x, float y) {
    if (std::abs(x) <= bx && std::abs(y) <= by) return 0.035f;
    if (x > bx && x <= bx + 0.030f && std::abs(y) <= by + 0.010f) {
      for (float yp : {-0.02f, 0.02f}) {
        const float dy = y - yp;
        if (std::abs(dy) < 0.004f) return 0.008f + std::sqrt(0.004f * 0.004f - dy * dy);
      }
      return 0.008f;
    }
    if (std::abs(x) <= bx + 0.010f && std::abs(y) <= by + 0.010f) return 0.008f;
    return std::numeric_limits<float>::quiet_NaN();
  };
  const auto cloud = heightField(-0.10f, 0.12f, -0.07f, 0.07f, 0.005f, h);
  bp::SealAwareConfig bag = everyPoint();
  bag.bag_priors = 1;  // a bag: its flange and port priors apply
  const bp::SealAwareResult r = run(cloud, bag);
  const float f = footprint(), tol = 0.0025f;
  int valid = 0, port_or_seam = 0;
  for (std::size_t k = 0; k < r.candidates.size(); ++k) {
    const Eigen::Vector3f p = r.candidates[k].position;
    const float to_body_edge = std::min(bx - std::abs(p.x()), by - std::abs(p.y()));
    if (r.terms[k].valid) {
      ++valid;
      EXPECT_GE(to_body_edge, f - tol) << p.transpose() << " " << r.terms[k].reasons;
      EXPECT_LT(p.x(), bx - f + tol);  // never toward the port flange
    }
    // On the flange (seam or port) with the footprint inside the outline: port_or_seam.
    if (r.terms[k].reasons.find("port_or_seam") != std::string::npos) ++port_or_seam;
    if (p.x() > bx + 0.005f && r.terms[k].boundary_distance >= f) {
      EXPECT_NE(r.terms[k].reasons.find("port_or_seam"), std::string::npos) << r.terms[k].reasons;
    }
    if (to_body_edge > f + tol) EXPECT_TRUE(r.terms[k].valid) << p.transpose() << " " << r.terms[k].reasons;
  }
  EXPECT_GT(valid, 50);
  EXPECT_GT(port_or_seam, 30);
  // The outline test alone passes points 30 mm inside the port flange's outer rim... it
  // is the body test that rejects them: pick one on the body edge next to the ports.
  EXPECT_TRUE(r.terms.front().valid);
}

TEST(SealAwareBox, CandidatesStayInsideTheDetectorBox) {
  const auto cloud = heightField(-0.10f, 0.10f, -0.06f, 0.06f, 0.005f, [](float, float) { return 0.03f; });
  bp::BoxPrior box;
  box.fx = box.fy = 500.0f;
  box.cx = 320.0f;
  box.cy = 240.0f;
  // Patch spans u in [320 - 500*0.1/0.77, ...]: the box keeps the left (x < 0) half.
  box.box = {0, 0, 320, 479};
  box.centre = Eigen::Vector3f(-0.05f, 0.0f, kTableZ - 0.03f);
  const bp::SealAwareResult r = run(cloud, everyPoint(), &box);
  int valid = 0;
  for (std::size_t k = 0; k < r.candidates.size(); ++k) {
    const Eigen::Vector3f p = r.candidates[k].position;
    const float u = 500.0f * p.x() / p.z() + 320.0f;
    const float ru = 500.0f * 0.025f / p.z();
    if (r.terms[k].valid) {
      ++valid;
      EXPECT_LE(u + ru, 320.0f + 1e-3f);
    } else if (u + ru > 320.5f) {
      EXPECT_NE(r.terms[k].reasons.find("outside_box"), std::string::npos) << r.terms[k].reasons;
    }
  }
  EXPECT_GT(valid, 20);
  // The centre of mass moves halfway to the box centre.
  EXPECT_NEAR(r.centre_of_mass.x(), -0.025f, 1e-3f);
}

TEST(SealAwareSupport, PlatformUnderTheBagIsRemoved) {
  // A 30 deg tilted platform (300 x 200 mm) with a flat-topped body on it: the plane is
  // removed, the body kept.
  const float tilt = 30.0f * static_cast<float>(M_PI) / 180.0f;
  const Eigen::Vector3f n(0.0f, std::sin(tilt), -std::cos(tilt));  // toward the camera
  const Eigen::Vector3f a(1.0f, 0.0f, 0.0f), b = n.cross(a);
  const Eigen::Vector3f origin(0.0f, 0.0f, 0.75f);
  bp::Cloud::Ptr cloud(new bp::Cloud);
  for (float s = -0.15f; s <= 0.15f; s += 0.005f) {
    for (float t = -0.10f; t <= 0.10f; t += 0.005f) {
      const bool on_body = std::abs(s) <= 0.06f && std::abs(t) <= 0.04f;
      const Eigen::Vector3f p = origin + s * a + t * b + (on_body ? 0.03f : 0.0f) * n;
      cloud->push_back(bp::Point(p.x(), p.y(), p.z()));
    }
  }
  // Body sides, so the cluster is connected as the real one is.
  for (float s = -0.06f; s <= 0.06f; s += 0.005f)
    for (float e = 0.005f; e < 0.03f; e += 0.005f)
      for (float t : {-0.04f, 0.04f}) {
        const Eigen::Vector3f p = origin + s * a + t * b + e * n;
        cloud->push_back(bp::Point(p.x(), p.y(), p.z()));
      }
  bp::PlaneModel table;
  table.normal = Eigen::Vector3f(0, 0, -1);
  table.d = 0.85f;
  bp::ScoringConfig scoring;
  const bp::SealAwareResult r =
      bp::sealAwareGrasps(cloud, table, bp::NormalConfig(), scoring, bp::SealAwareConfig());
  EXPECT_TRUE(r.support_removed);
  for (const auto& p : r.body_cloud->points) {
    EXPECT_GT(n.dot(p.getVector3fMap() - origin), 0.01f);
  }
  ASSERT_FALSE(r.candidates.empty());
  EXPECT_TRUE(r.terms.front().valid) << r.terms.front().reasons;
  // On the body top, whose normal is the platform's (30 deg off the table normal); the
  // approach is that normal turned toward the table normal by max_approach_tilt.
  EXPECT_NEAR(n.dot(r.candidates.front().position - origin), 0.03f, 1e-3f);
  const float turn = static_cast<float>(bp::SealAwareConfig().max_approach_tilt);
  EXPECT_NEAR(r.terms.front().approach_angle, tilt - turn, 0.02f);
  EXPECT_NEAR(r.terms.front().support_angle, turn, 0.02f);
  EXPECT_NEAR(std::acos(r.candidates.front().normal.dot(n)), turn, 0.02f);
}

TEST(SealAwareBadInput, TooSmallForTheCupGivesRankedRejections) {
  // 40 x 40 mm: no footprint fits; the list is still ranked and every entry says why.
  const auto cloud = heightField(-0.02f, 0.02f, -0.02f, 0.02f, 0.005f, [](float, float) { return 0.03f; });
  const bp::SealAwareResult r = run(cloud, everyPoint(), nullptr, 10);
  ASSERT_EQ(r.candidates.size(), 10u);
  for (const auto& t : r.terms) {
    EXPECT_FALSE(t.valid);
    EXPECT_EQ(t.reasons.rfind("rejected: edge", 0), 0u) << t.reasons;
  }
  bp::SealAwareConfig bad;
  bad.rim_band = 0.03;
  try {
    run(cloud, bad);
    FAIL() << "no exception";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kBadConfig);
    EXPECT_NE(std::string(e.what()).find("seal_rim_band"), std::string::npos);
  }
}

TEST(SealAwarePipeline, RayCastBoxTopThroughTheNormalPipeline) {
  bt::Scene scene;
  scene.boxes.push_back(bt::boxOnTable(scene, {0.02f, -0.03f}, {0.20f, 0.12f, 0.05f}, 0.3f));
  const bp::PreprocessResult pre = bp::preprocess(*bt::render(scene), bp::PreprocessConfig());
  bp::GraspConfig config;
  config.strategy = "seal_aware";
  // The default 10 mm lattice: the best is valid, on the top face, the cup inside it.
  const bp::GraspResult coarse = bp::computeCloudGrasps(pre.bag_cloud, pre.table, config);
  const auto* coarse_seal = coarse.extrasAs<bp::SealAwareExtras>();
  ASSERT_TRUE(coarse_seal != nullptr && !coarse_seal->terms.empty());
  EXPECT_TRUE(coarse_seal->terms.front().valid) << coarse_seal->terms.front().reasons;
  {
    const bt::Box& box = scene.boxes[0];
    const Eigen::Vector3f local = box.rotation.transpose() * (coarse.candidates.front().position - box.centre);
    EXPECT_GE(std::min(box.half_extents.x() - std::abs(local.x()), box.half_extents.y() - std::abs(local.y())),
              footprint() - 0.0025f);
  }
  // Every point: the ten best are all valid.
  config.seal.candidate_stride = 1;
  const bp::GraspResult r = bp::computeCloudGrasps(pre.bag_cloud, pre.table, config);
  ASSERT_EQ(r.candidates.size(), static_cast<std::size_t>(config.scoring.max_candidates));
  const auto* seal = r.extrasAs<bp::SealAwareExtras>();
  ASSERT_NE(seal, nullptr);
  ASSERT_EQ(seal->terms.size(), r.candidates.size());
  const bt::Box& box = scene.boxes[0];
  for (std::size_t k = 0; k < r.candidates.size(); ++k) {
    EXPECT_TRUE(seal->terms[k].valid) << seal->terms[k].reasons;
    const Eigen::Vector3f local = box.rotation.transpose() * (r.candidates[k].position - box.centre);
    EXPECT_NEAR(local.z(), box.half_extents.z(), 1e-3f);
    // The whole cup on the top face (the kept cluster may be smaller than the face).
    EXPECT_GE(std::min(box.half_extents.x() - std::abs(local.x()), box.half_extents.y() - std::abs(local.y())),
              footprint() - 0.0025f);
    EXPECT_LT(std::acos(std::min(1.0f, r.candidates[k].normal.dot(scene.table_normal.normalized()))), 0.035f);
    EXPECT_FLOAT_EQ(r.candidates[k].score, seal->terms[k].total);
  }
  // The four paper strategies refuse to be called per point with seal_aware's name.
  EXPECT_THROW(bp::scorePoints(bp::computeSurfaceFeatures(pre.bag_cloud, config.normals), "seal_aware",
                               pre.table.normal, 0.025),
               bp::PerceptionError);
  std::string parsed;
  ASSERT_TRUE(bp::parseStrategy("seal_aware", &parsed));
  EXPECT_EQ(parsed, "seal_aware");
  EXPECT_FALSE(bp::parseStrategy("seal_awareness", &parsed));
  EXPECT_EQ(parsed, "seal_aware");
}

TEST(SealAwareTurn, SmallerTurnWhenTheFullTurnBreaksASealLimit) {
  // A flat 200 x 160 mm face tilted 30 deg about x. Turned 15 deg toward the table normal
  // the rim stretches by 1/cos 15 - 1 = 3.5 %, half the turn 1/cos 7.5 - 1 = 0.9 %. With
  // a 2 % stretch limit no candidate passes the full turn, every one passes half of it.
  const float tilt = 30.0f * static_cast<float>(M_PI) / 180.0f;
  const auto cloud = heightField(-0.10f, 0.10f, -0.08f, 0.08f, 0.005f, [&](float, float y) {
    return 0.06f + std::tan(tilt) * y;
  });
  bp::SealAwareConfig config;
  config.max_perimeter_stretch = 0.02;
  config.depth_noise = 0.0;  // a noise-free cloud: the limit as set, not widened by a sensor's noise
  const bp::SealAwareResult r = run(cloud, config, nullptr, 50);
  ASSERT_TRUE(r.terms.front().valid) << r.terms.front().reasons;
  EXPECT_FLOAT_EQ(r.turn_scale, 0.5f);
  const float half = 0.5f * static_cast<float>(config.max_approach_tilt);
  EXPECT_NEAR(r.terms.front().approach_angle, tilt - half, 0.02f);
  EXPECT_NEAR(r.terms.front().perimeter_stretch, 1.0f / std::cos(half) - 1.0f, 0.004f);
  // The default limit (8 %) passes the full turn.
  const bp::SealAwareResult full = run(cloud, bp::SealAwareConfig(), nullptr, 50);
  EXPECT_FLOAT_EQ(full.turn_scale, 1.0f);
  EXPECT_NEAR(full.terms.front().approach_angle, tilt - 2.0f * half, 0.02f);
}

TEST(SealAwareRanking, WithoutAValidCandidateTheClosestToTheSealLimitsComeFirstAndApart) {
  // A trough across y whose radius of curvature grows along x (60 mm at x = -0.1 to
  // 140 mm at x = +0.1): the rim deviation and interior rise fall with x. With limits
  // no patch meets, the list starts with the flattest patch (largest x the footprint
  // allows), not the one nearest the centre of mass, and is ranked by the seal term.
  const auto cloud = heightField(-0.10f, 0.10f, -0.06f, 0.06f, 0.005f, [](float x, float y) {
    const float radius = 0.06f + 0.4f * (x + 0.10f);
    return 0.06f - y * y / (2.0f * radius);
  });
  bp::SealAwareConfig config;
  config.max_rim_deviation = 1e-5;
  config.max_interior_rise = 1e-5;
  config.weight_hold = 50.0;  // a total that favours the centre of mass over the seal
  const bp::SealAwareResult r = run(cloud, config, nullptr, 200);
  std::vector<std::size_t> projected;
  for (std::size_t k = 0; k < r.terms.size(); ++k) {
    EXPECT_FALSE(r.terms[k].valid);
    const std::string& why = r.terms[k].reasons;
    if (why.rfind("rejected: edge", 0) != 0 && why.rfind("rejected: port_or_seam", 0) != 0) projected.push_back(k);
  }
  ASSERT_GT(projected.size(), 5u) << r.terms.front().reasons;
  EXPECT_EQ(projected.front(), 0u);
  EXPECT_GT(r.candidates.front().position.x(), 0.05f) << r.terms.front().reasons;
  for (std::size_t k : projected) EXPECT_LE(r.terms.front().seal_cost, r.terms[k].seal_cost);
  // The head of the list: apart from each other by min_separation, in seal-term order.
  std::size_t apart = 1;
  while (apart < projected.size() && projected[apart] == apart) {
    bool far = true;
    for (std::size_t j = 0; j < apart; ++j)
      far = far && (r.candidates[j].position - r.candidates[apart].position).norm() >= 0.015f;
    if (!far) break;
    EXPECT_LE(r.terms[apart - 1].seal_cost, r.terms[apart].seal_cost);
    ++apart;
  }
  EXPECT_GE(apart, 3u);
}

TEST(SealAwareNeighbours, PointsUnderTheCupAreExactlyThoseWithinTheSearchRadius) {
  // A dome on a 4 mm lattice (not the 5 mm grid): each projected candidate's neighbour
  // count (from the grid-cell radius search) equals a brute-force count within
  // cup_radius + rim_band + 5 mm.
  const auto cloud = heightField(-0.09f, 0.09f, -0.06f, 0.06f, 0.004f, [](float x, float y) {
    return 0.05f - (x * x + y * y) / (2.0f * 0.15f);
  });
  const bp::SealAwareConfig config;
  const bp::SealAwareResult r = run(cloud, config, nullptr, 100000);
  const float radius = static_cast<float>(config.cup_radius + config.rim_band + 0.005);
  int checked = 0;
  for (const auto& c : r.candidates) {
    if (c.neighbours == 0) continue;  // rejected before projection
    int inside = 0;
    for (const auto& p : r.body_cloud->points) inside += (p.getVector3fMap() - c.position).squaredNorm() <= radius * radius;
    EXPECT_EQ(c.neighbours, inside) << c.position.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 50);
}
