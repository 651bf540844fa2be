// Collisions, safety envelope, trajectory limits, Cartesian line continuity.
#include <gtest/gtest.h>
#include "test_common.h"

using namespace ur5sc;
using namespace ur5sc_test;

TEST(Collision, SegmentBoxDistanceKnownValues) {
  Box b{"unit", Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 2, 2)};
  EXPECT_NEAR(segmentBoxDistance({3, 0, 0}, {3, 5, 0}, b), 2.0, 1e-8);
  EXPECT_NEAR(segmentBoxDistance({-3, 0, 0}, {3, 0, 0}, b), 0.0, 1e-12);  // passes through
  EXPECT_NEAR(segmentBoxDistance({2, 2, 0}, {2, 2, 0}, b), std::sqrt(2.0), 1e-12);  // point
  EXPECT_NEAR(segmentBoxDistance({2, -3, 2}, {2, 3, 2}, b), std::sqrt(2.0), 1e-8);  // edge
}

TEST(Collision, HomeIsFreeTableAndBoxesAreHit) {
  auto m = model();
  const ControllerConfig cfg = config();
  CollisionChecker cc(m, cfg.collision);
  EXPECT_TRUE(cc.check(cfg.pick.home_joints).ok);
  // Upper arm folded down into the table.
  JointVector q = cfg.pick.home_joints;
  q[1] = 0.3;
  Status s = cc.check(q);
  EXPECT_EQ(s.cause, Cause::kCollision);
  EXPECT_NE(s.detail.find("table"), std::string::npos) << s.detail;
  // TCP next to the camera post (tool capsule radius 0.03 + margin 0.01 > 0.035 gap).
  IkSolver ik(m, cfg.ik);
  const IkResult r = ik.solve(down(0.50, 0.39, 0.30), cfg.pick.home_joints);
  ASSERT_TRUE(r.ok);
  s = cc.check(r.q);
  EXPECT_EQ(s.cause, Cause::kCollision);
  EXPECT_NE(s.detail.find("camera_post"), std::string::npos) << s.detail;
  // A path that is free at both ends but crosses the post in between is refused: pan
  // the arm about joint 1 from 20 deg to 65 deg at the post's radius (post at 42 deg).
  const double rad = std::hypot(0.50, 0.45);
  const IkResult a = ik.solve(down(rad * std::cos(0.35), rad * std::sin(0.35), 0.30), cfg.pick.home_joints);
  ASSERT_TRUE(a.ok);
  JointVector qb = a.q;
  qb[0] += 45.0 * M_PI / 180.0;
  EXPECT_TRUE(cc.check(a.q).ok) << cc.check(a.q).detail;
  EXPECT_TRUE(cc.check(qb).ok) << cc.check(qb).detail;
  s = cc.checkPath({a.q, qb});
  EXPECT_EQ(s.cause, Cause::kCollision);
  EXPECT_NE(s.detail.find("camera_post"), std::string::npos) << s.detail;
}

TEST(Safety, EnvelopeRefusesTargetsAndFastTrajectories) {
  auto m = model();
  const ControllerConfig cfg = config();
  SafetyEnvelope env(m, cfg.safety, cfg.limits.max_velocity);
  EXPECT_TRUE(env.checkTarget(down(0.5, 0.0, 0.05)).ok);
  EXPECT_EQ(env.checkTarget(down(0.5, 0.0, -0.01)).cause, Cause::kBelowTable);
  EXPECT_EQ(env.checkTarget(down(0.5, 0.95, 0.3)).cause, Cause::kOutsideWorkspace);
  EXPECT_EQ(env.checkTarget(down(0.5, 0.0, 1.2)).cause, Cause::kOutsideWorkspace);
  Trajectory t;
  t.name = "hand_made";
  t.t = {0.0, 0.1};
  t.q = {cfg.pick.home_joints, cfg.pick.home_joints};
  t.q[1][0] += 0.5;  // 5 rad/s on joint 1
  t.qd = t.qdd = {JointVector::Zero(), JointVector::Zero()};
  const Status s = env.checkTrajectory(t);
  EXPECT_EQ(s.cause, Cause::kSpeedLimit);
  EXPECT_NE(s.detail.find("joint 1"), std::string::npos) << s.detail;
}

TEST(Trajectory, JointMovesRespectVelocityAndAccelerationLimits) {
  auto m = model();
  const ControllerConfig cfg = config();
  std::mt19937 r(17);
  for (int k = 0; k < 50; ++k) {
    const JointVector a = randomJoints(*m, r), b = randomJoints(*m, r);
    const Trajectory t = timeParameterize({a, b}, cfg.limits);
    double vr, ar;
    trajectoryLimitRatios(t, cfg.limits, vr, ar);
    EXPECT_LE(vr, 1.0 + 1e-6);
    EXPECT_LE(ar, 1.0 + 1e-6);
    EXPECT_GT(vr, 0.5);  // and it is not needlessly slow
    EXPECT_LT((t.q.front() - a).norm(), 1e-12);
    EXPECT_LT((t.q.back() - b).norm(), 1e-12);
    EXPECT_LT(t.qd.back().norm(), 1e-12);
    for (size_t i = 0; i < t.qd.size(); ++i)
      for (int j = 0; j < 6; ++j) EXPECT_LE(std::fabs(t.qd[i][j]), cfg.limits.max_velocity[j] * (1 + 1e-9));
    for (size_t i = 1; i < t.t.size(); ++i) EXPECT_LE(t.t[i] - t.t[i - 1], cfg.limits.sample_time + 1e-12);
  }
}

TEST(CartesianLine, StraightContinuousAndWithinLimits) {
  auto m = model();
  const ControllerConfig cfg = config();
  IkSolver ik(m, cfg.ik);
  const IkResult start = ik.solve(down(0.5, 0.1, 0.20), cfg.pick.home_joints);
  ASSERT_TRUE(start.ok);
  const Pose goal = down(0.5, 0.1, 0.04);
  std::vector<JointVector> path;
  double len;
  ASSERT_TRUE(planLine(ik, start.q, goal, 0.004, cfg.pick.max_line_joint_step, &cfg.singularity, path, len).ok);
  EXPECT_NEAR(len, 0.16, 1e-12);
  EXPECT_EQ(path.size(), 41u);
  const Trajectory t = timeParameterize(path, cfg.limits, len, 0.05);
  double vr, ar;
  trajectoryLimitRatios(t, cfg.limits, vr, ar);
  EXPECT_LE(vr, 1.0 + 1e-6);
  EXPECT_LE(ar, 1.0 + 1e-6);
  EXPECT_LT(t.duration(), 0.16 / 0.05 + 0.5);
  // Every sample of the timed trajectory lies on the segment, upright, and joints move
  // continuously (no flip).
  double max_step = 0;
  for (size_t i = 0; i < t.q.size(); ++i) {
    const Pose P = m->fk(t.q[i]);
    const Eigen::Vector3d p = P.translation();
    EXPECT_LT(std::hypot(p.x() - 0.5, p.y() - 0.1), 1e-4);  // linear interpolation in joints between 4 mm knots
    EXPECT_LT((P.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-3);
    if (i) max_step = std::max(max_step, (t.q[i] - t.q[i - 1]).cwiseAbs().maxCoeff());
  }
  for (const auto& q : path) EXPECT_LT((m->fk(q).translation().head<2>() - Eigen::Vector2d(0.5, 0.1)).norm(), 1e-7);
  EXPECT_LT(max_step, 0.01);
  // TCP speed limit honoured: 0.16 m in no less than 0.16 / 0.05 s.
  EXPECT_GE(t.duration(), 0.16 / 0.05 - 1e-9);
}

TEST(CartesianLine, JointJumpIsReportedAsDiscontinuity) {
  auto m = model();
  const ControllerConfig cfg = config();
  IkSolver ik(m, cfg.ik);
  const IkResult start = ik.solve(down(0.5, 0.0, 0.20), cfg.pick.home_joints);
  ASSERT_TRUE(start.ok);
  std::vector<JointVector> path;
  double len;
  const Status s = planLine(ik, start.q, down(0.5, 0.0, 0.10), 0.004, 1e-4, nullptr, path, len);
  EXPECT_EQ(s.cause, Cause::kDiscontinuity);
}

TEST(CartesianLine, LineThroughWristSingularityIsRefused) {
  auto m = model();
  const ControllerConfig cfg = config();
  IkSolver ik(m, cfg.ik);
  JointVector qa = cfg.pick.home_joints;
  qa[4] = 0.3;
  JointVector qb = qa;
  qb[4] = -0.3;
  std::vector<JointVector> path;
  double len;
  const Status s = planLine(ik, qa, m->fk(qb), 0.004, cfg.pick.max_line_joint_step, &cfg.singularity, path, len);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(s.cause == Cause::kSingular || s.cause == Cause::kDiscontinuity) << s.cause << ": " << s.detail;
}
