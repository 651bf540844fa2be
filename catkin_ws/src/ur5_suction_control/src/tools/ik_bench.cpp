// ik_bench: IK solve rate, time and accuracy on N random reachable poses (FK of uniform
// random joints within the limits, fixed seed), our solver side by side with plain KDL
// ChainIkSolverPos_NR_JL on the same poses (both seeded with the zero configuration, the
// middle of the joint ranges, as in the TRAC-IK benchmark).
// Usage: ik_bench [--n 10000] [--seed 1] [--json PATH] [--urdf PATH]
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include "ur5_suction_control/ik_solver.h"

using namespace ur5sc;
using Clock = std::chrono::steady_clock;

struct Stats {
  int solved = 0;
  std::vector<double> t_ms;
  double max_pos = 0, max_rot = 0;
  double median() { auto v = t_ms; std::sort(v.begin(), v.end()); return v[v.size() / 2]; }
  double p99() { auto v = t_ms; std::sort(v.begin(), v.end()); return v[std::min(v.size() - 1, size_t(0.99 * v.size()))]; }
  double mean() { double s = 0; for (double x : t_ms) s += x; return s / t_ms.size(); }
};

int main(int argc, char** argv) {
  int n = 10000;
  unsigned seed = 1;
  std::string json, urdf = UR5SC_DEFAULT_URDF;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--n") n = std::stoi(argv[i + 1]);
    else if (a == "--seed") seed = std::stoul(argv[i + 1]);
    else if (a == "--json") json = argv[i + 1];
    else if (a == "--urdf") urdf = argv[i + 1];
    else { std::cerr << "ik_bench: unknown option " << a << "\n"; return 2; }
  }
  auto model = RobotModel::fromFile(urdf, "base_link", "suction_cup");
  IkConfig cfg;
  IkSolver ik(model, cfg);
  const KDL::Chain& chain = model->chain();
  KDL::JntArray qmin(6), qmax(6);
  for (int i = 0; i < 6; ++i) { qmin(i) = model->lower()[i]; qmax(i) = model->upper()[i]; }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv vik(chain);
  KDL::ChainIkSolverPos_NR_JL kdl_ik(chain, qmin, qmax, fk, vik, 100, 1e-6);

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Stats ours, kdl;
  const JointVector current = JointVector::Zero();
  for (int k = 0; k < n; ++k) {
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = model->lower()[i] + u(rng) * (model->upper()[i] - model->lower()[i]);
    const Pose T = model->fk(q);
    auto t0 = Clock::now();
    const IkResult r = ik.solve(T, current);
    ours.t_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (r.ok) {
      double pe, re;
      ik.error(r.q, T, pe, re);
      if (pe < 1e-6 && re < 1e-6) ++ours.solved;
      ours.max_pos = std::max(ours.max_pos, pe);
      ours.max_rot = std::max(ours.max_rot, re);
    }
    KDL::Frame F;
    for (int i = 0; i < 3; ++i) {
      F.p[i] = T.translation()[i];
      for (int j = 0; j < 3; ++j) F.M(i, j) = T.linear()(i, j);
    }
    KDL::JntArray qin(6), qout(6);
    t0 = Clock::now();
    const int rc = kdl_ik.CartToJnt(qin, F, qout);
    kdl.t_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (rc >= 0) {
      JointVector qk;
      for (int i = 0; i < 6; ++i) qk[i] = qout(i);
      double pe, re;
      ik.error(qk, T, pe, re);
      if (pe < 1e-6 && re < 1e-6) {
        ++kdl.solved;
        kdl.max_pos = std::max(kdl.max_pos, pe);
        kdl.max_rot = std::max(kdl.max_rot, re);
      }
    }
  }
  std::printf("IK benchmark: %d random reachable UR5 poses (seed %u), TCP suction_cup, success = FK error < 1e-6 m and 1e-6 rad\n", n, seed);
  std::printf("%-34s %10s %12s %12s %12s %14s %14s\n", "solver", "solve_rate", "median_ms", "p99_ms", "mean_ms", "max_pos_err_m", "max_rot_err_rad");
  std::printf("%-34s %9.2f%% %12.4f %12.4f %12.4f %14.2e %14.2e\n", "ur5_suction_control (DH+KDL)", 100.0 * ours.solved / n, ours.median(), ours.p99(), ours.mean(), ours.max_pos, ours.max_rot);
  std::printf("%-34s %9.2f%% %12.4f %12.4f %12.4f %14.2e %14.2e\n", "KDL ChainIkSolverPos_NR_JL", 100.0 * kdl.solved / n, kdl.median(), kdl.p99(), kdl.mean(), kdl.max_pos, kdl.max_rot);
  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\"n\": " << n << ", \"seed\": " << seed << ", \"ours\": {\"solve_rate\": " << double(ours.solved) / n
      << ", \"median_ms\": " << ours.median() << ", \"p99_ms\": " << ours.p99() << ", \"max_pos_err\": " << ours.max_pos
      << ", \"max_rot_err\": " << ours.max_rot << "}, \"kdl_nr_jl\": {\"solve_rate\": " << double(kdl.solved) / n
      << ", \"median_ms\": " << kdl.median() << ", \"p99_ms\": " << kdl.p99() << "}}\n";
  }
  return 0;
}
