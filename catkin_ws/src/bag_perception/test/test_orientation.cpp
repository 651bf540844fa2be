#include <cmath>

#include <gtest/gtest.h>

#include "bag_perception/orientation.h"

namespace bp = bag_perception;

namespace {

void expectQuaternion(const Eigen::Quaterniond& q, double w, double x, double y, double z) {
  EXPECT_NEAR(q.w(), w, 1e-9);
  EXPECT_NEAR(q.x(), x, 1e-9);
  EXPECT_NEAR(q.y(), y, 1e-9);
  EXPECT_NEAR(q.z(), z, 1e-9);
}

const double kHalf = std::sqrt(0.5);

}  // namespace

// Hand-computed eq. 4-6: theta = acos(n.y), axis = n x y / |n x y|.
TEST(PaperQuaternion, NormalAlongCameraZ) {
  // theta = 90 deg, axis = z x y = -x.
  expectQuaternion(bp::paperQuaternion({0, 0, 1}), kHalf, -kHalf, 0, 0);
}

TEST(PaperQuaternion, NormalAlongCameraX) {
  // theta = 90 deg, axis = x x y = +z.
  expectQuaternion(bp::paperQuaternion({1, 0, 0}), kHalf, 0, 0, kHalf);
}

TEST(PaperQuaternion, NormalAt45DegreesInYZ) {
  // n = (0,1,1)/sqrt2: theta = 45 deg, axis = -x.
  expectQuaternion(bp::paperQuaternion({0, 1, 1}), std::cos(M_PI / 8), -std::sin(M_PI / 8), 0, 0);
}

TEST(PaperQuaternion, ParallelIsIdentity) { expectQuaternion(bp::paperQuaternion({0, 2, 0}), 1, 0, 0, 0); }

TEST(PaperQuaternion, AntiparallelIsHalfTurnAboutX) {
  expectQuaternion(bp::paperQuaternion({0, -1, 0}), 0, 1, 0, 0);
}

TEST(PaperQuaternion, MapsNormalOntoCameraY) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, -0.81).normalized();
  const Eigen::Vector3d mapped = bp::paperQuaternion(n) * n;
  EXPECT_NEAR((mapped - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-9);
}

TEST(BagFrame, YAxisIsTheNormal) {
  for (const Eigen::Vector3d& raw : {Eigen::Vector3d(0.3, -0.5, -0.81), Eigen::Vector3d(0, -1, 0),
                                     Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 1, 0)}) {
    const Eigen::Vector3d n = raw.normalized();
    const Eigen::Matrix3d r = bp::bagFrameOrientation(n).toRotationMatrix();
    EXPECT_NEAR((r.col(1) - n).norm(), 0.0, 1e-9) << raw.transpose();
  }
}

TEST(ApproachPose, ToolZPointsIntoTheSurface) {
  for (const Eigen::Vector3d& raw : {Eigen::Vector3d(0.3, -0.5, -0.81), Eigen::Vector3d(0, -1, 0),
                                     Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 1, 0)}) {
    const Eigen::Vector3d n = raw.normalized();
    const Eigen::Matrix3d r = bp::approachOrientation(n).toRotationMatrix();
    EXPECT_NEAR((r.col(2) + n).norm(), 0.0, 1e-9) << raw.transpose();
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
  }
}
