// FK vs the DH closed form, IK solve rate / accuracy / time on 10,000 random reachable
// poses, closed-form seeds, singularity detection.
#include <gtest/gtest.h>
#include <chrono>
#include "test_common.h"

using namespace ur5sc;
using namespace ur5sc_test;

TEST(Model, ChainFromUrdf) {
  auto m = model();
  EXPECT_EQ(m->jointNames().size(), 6u);
  EXPECT_EQ(m->jointNames()[0], "shoulder_pan_joint");
  EXPECT_NEAR(m->upper()[2], M_PI, 1e-12);       // elbow +-pi
  EXPECT_NEAR(m->upper()[0], 2 * M_PI, 1e-12);   // others +-2pi
  EXPECT_NEAR(m->velocityLimits()[0], M_PI, 1e-12);  // 180 deg/s
  EXPECT_GE(m->capsules().size(), 8u);
  EXPECT_THROW(RobotModel::fromFile(UR5SC_DEFAULT_URDF, "base_link", "no_such_link"), std::runtime_error);
  EXPECT_THROW(RobotModel("<robot", "base_link", "tool0"), std::runtime_error);
}

TEST(Model, FkEqualsDhClosedFormOnRandomJoints) {
  auto m = model("tool0");
  DhParams dh;
  std::mt19937 r(3);
  double worst = 0, worst_rot = 0;
  for (int k = 0; k < 2000; ++k) {
    const JointVector q = randomJoints(*m, r);
    const Pose a = m->fk(q), b = dhForward(dh, q);
    worst = std::max(worst, (a.translation() - b.translation()).norm());
    worst_rot = std::max(worst_rot, (a.linear() - b.linear()).norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_rot, 1e-9);
  // Known pose: q = 0 puts tool0 at (a2 + a3, -(d4 + d6), d1 - d5) in the DH base.
  const Pose z = m->fk(JointVector::Zero());
  EXPECT_NEAR(z.translation().x(), -0.81725, 1e-12);
  EXPECT_NEAR(z.translation().y(), -(0.10915 + 0.0823), 1e-12);
  EXPECT_NEAR(z.translation().z(), 0.089159 - 0.09465, 1e-12);
  // The TCP is 0.150 m along tool0 +z.
  auto mt = model();
  const JointVector q = randomJoints(*mt, r);
  const Pose f = m->fk(q), t = mt->fk(q);
  EXPECT_NEAR((t.translation() - (f.translation() + 0.150 * f.linear().col(2))).norm(), 0.0, 1e-12);
}

TEST(Model, JacobianMatchesFiniteDifferences) {
  auto m = model();
  std::mt19937 r(5);
  for (int k = 0; k < 20; ++k) {
    const JointVector q = randomJoints(*m, r);
    const auto J = m->jacobian(q);
    for (int j = 0; j < 6; ++j) {
      JointVector qp = q, qm = q;
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      const Eigen::Vector3d dp = (m->fk(qp).translation() - m->fk(qm).translation()) / 2e-6;
      EXPECT_LT((dp - J.block<3, 1>(0, j)).norm(), 1e-6);
    }
  }
}

TEST(Ik, ClosedFormGivesEightVerifiedSolutions) {
  auto m = model("tool0");
  DhParams dh;
  std::mt19937 r(11);
  for (int k = 0; k < 200; ++k) {
    const JointVector q = randomJoints(*m, r);
    std::array<JointVector, 8> sols;
    const int n = dhInverse(dh, dhForward(dh, q), 0.0, sols);
    ASSERT_GE(n, 1);
    bool found = false;
    for (int i = 0; i < n; ++i) {
      const Pose a = dhForward(dh, sols[i]), b = dhForward(dh, q);
      EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9);
      JointVector d = sols[i] - q;
      for (int j = 0; j < 6; ++j) d[j] = std::remainder(d[j], 2 * M_PI);
      if (d.cwiseAbs().maxCoeff() < 1e-6) found = true;
    }
    EXPECT_TRUE(found) << "original configuration not among the closed-form solutions";
  }
}

TEST(Ik, SolveRateAccuracyAndTimeOn10000RandomReachablePoses) {
  auto m = model();
  const ControllerConfig cfg = config();
  IkSolver ik(m, cfg.ik);
  ASSERT_TRUE(ik.dhConsistent());
  std::mt19937 r(2024);
  const int N = 10000;
  int solved = 0;
  double max_pos = 0, max_rot = 0;
  std::vector<double> times;
  for (int k = 0; k < N; ++k) {
    const JointVector q = randomJoints(*m, r);
    const JointVector current = randomJoints(*m, r);
    const Pose T = m->fk(q);
    const auto t0 = std::chrono::steady_clock::now();
    const IkResult res = ik.solve(T, current);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!res.ok) continue;
    double pe, re;
    ik.error(res.q, T, pe, re);
    if (pe < 1e-6 && re < 1e-6 && m->withinLimits(res.q)) ++solved;
    max_pos = std::max(max_pos, pe);
    max_rot = std::max(max_rot, re);
  }
  std::sort(times.begin(), times.end());
  const double rate = double(solved) / N;
  std::printf("IK: solve rate %.4f, median %.4f ms, p99 %.4f ms, max err %.2e m / %.2e rad\n", rate,
              times[N / 2], times[N * 99 / 100], max_pos, max_rot);
  EXPECT_GE(rate, 0.999);
  EXPECT_LT(max_pos, 1e-6);
  EXPECT_LT(max_rot, 1e-6);
  EXPECT_LT(times[N / 2], 0.1);  // median < 0.1 ms (Release build)
}

TEST(Ik, ReturnsSolutionNearestCurrentJoints) {
  auto m = model();
  IkSolver ik(m, config().ik);
  std::mt19937 r(9);
  for (int k = 0; k < 200; ++k) {
    const JointVector q = randomJoints(*m, r);
    JointVector cur = q;
    for (int i = 0; i < 6; ++i) cur[i] += 0.01 * ((k + i) % 3 - 1);
    const IkResult res = ik.solve(m->fk(q), cur);
    ASSERT_TRUE(res.ok);
    EXPECT_LT((res.q - q).cwiseAbs().maxCoeff(), 1e-6);  // the branch we came from
  }
}

TEST(Ik, UnreachableIsRefusedWithCause) {
  auto m = model();
  IkSolver ik(m, config().ik);
  const IkResult res = ik.solve(down(1.2, 0.0, 0.2), JointVector::Zero());
  EXPECT_FALSE(res.ok);
  EXPECT_EQ(res.cause, Cause::kUnreachable);
  Pose bad = down(0.4, 0, 0.2);
  bad.translation().x() = std::nan("");
  EXPECT_EQ(ik.solve(bad, JointVector::Zero()).cause, Cause::kInvalidInput);
}

TEST(Singularity, EachKindIsDetectedWithItsName) {
  auto m = model();
  const SingularityConfig sc = config().singularity;
  JointVector q;
  q << 2.8652, -1.7633, 1.4363, -1.2438, -1.5708, 0.0;  // TCP ~(0.40, 0, 0.45), tool down: regular
  EXPECT_TRUE(checkSingularity(*m, q, sc).ok);
  JointVector w = q;
  w[4] = 0.01;  // wrist: q5 ~ 0
  Status s = checkSingularity(*m, w, sc);
  EXPECT_EQ(s.cause, Cause::kSingular);
  EXPECT_NE(s.detail.find("wrist"), std::string::npos) << s.detail;
  JointVector e = q;
  e[2] = 0.02;  // elbow stretched
  s = checkSingularity(*m, e, sc);
  EXPECT_EQ(s.cause, Cause::kSingular);
  EXPECT_NE(s.detail.find("elbow"), std::string::npos) << s.detail;
  // Shoulder: put the wrist point on the joint-1 axis (find q2 by bisection on radius).
  JointVector sh = q;
  double best = 1e9, bq = 0;
  for (double q2 = -3.1; q2 < 0.0; q2 += 0.0005) {
    sh[1] = q2;
    const double r = singularityMeasures(*m, sh).wrist_center_radius;
    if (r < best) { best = r; bq = q2; }
  }
  sh[1] = bq;
  ASSERT_LT(best, 0.01);
  s = checkSingularity(*m, sh, sc);
  EXPECT_EQ(s.cause, Cause::kSingular);
  EXPECT_NE(s.detail.find("shoulder"), std::string::npos) << s.detail;
  // Manipulability threshold alone.
  SingularityConfig only_m;
  only_m.min_abs_sin_q5 = only_m.min_abs_sin_q3 = only_m.min_wrist_center_radius = 0.0;
  only_m.min_manipulability = 1.0;
  s = checkSingularity(*m, q, only_m);
  EXPECT_NE(s.detail.find("manipulability"), std::string::npos);
  EXPECT_LT(singularityMeasures(*m, w).manipulability, singularityMeasures(*m, q).manipulability);
}
