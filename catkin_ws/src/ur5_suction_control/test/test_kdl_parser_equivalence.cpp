// The core's own urdfdom -> KDL conversion (ROS-free) gives the same chain as Debian's
// kdl_parser::treeFromString (which links roscpp, so the core does not use it).
#include <gtest/gtest.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <fstream>
#include <random>
#include <sstream>
#include "ur5_suction_control/robot_model.h"

TEST(KdlParser, SameChainAndFk) {
  std::ifstream f(UR5SC_DEFAULT_URDF);
  std::stringstream ss;
  ss << f.rdbuf();
  KDL::Tree ours = ur5sc::kdlTreeFromUrdf(ss.str()), ref;
  ASSERT_TRUE(kdl_parser::treeFromString(ss.str(), ref));
  EXPECT_EQ(ours.getNrOfSegments(), ref.getNrOfSegments());
  EXPECT_EQ(ours.getNrOfJoints(), ref.getNrOfJoints());
  KDL::Chain a, b;
  ASSERT_TRUE(ours.getChain("base_link", "suction_cup", a));
  ASSERT_TRUE(ref.getChain("base_link", "suction_cup", b));
  KDL::ChainFkSolverPos_recursive fa(a), fb(b);
  std::mt19937 r(1);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int k = 0; k < 100; ++k) {
    KDL::JntArray q(6);
    for (int i = 0; i < 6; ++i) q(i) = u(r);
    KDL::Frame A, B;
    fa.JntToCart(q, A);
    fb.JntToCart(q, B);
    EXPECT_LT((A.p - B.p).Norm(), 1e-12);
    EXPECT_TRUE(KDL::Equal(A.M, B.M, 1e-12));
  }
}
