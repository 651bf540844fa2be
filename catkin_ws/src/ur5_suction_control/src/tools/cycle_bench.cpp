// cycle_bench: plans and runs the pick cycle (sim backend, an oracle that always seals at
// the paper's 52 kPa) on a list of grasps, and writes per grasp the cycle time, its phases
// and every planned segment (joint path, duration, limits) as JSON for scripts/bench_cycle.py,
// which computes each segment's TOPP-RA lower bound and writes the report.
//   in : --grasps FILE, one grasp a line: x y z qx qy qz qw (base_link, tool +z into the bag)
//   out: --json FILE
// Options: --urdf PATH  --config PATH
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include "ur5_suction_control/pick_sequence.h"
#include "ur5_suction_control/sim_backend.h"

using namespace ur5sc;

namespace {
constexpr double kGeneratorVacuum = 52000.0;  // Pa, the paper's venturi generator

std::string vec(const JointVector& q) {
  std::ostringstream s;
  s.precision(12);
  s << "[";
  for (int i = 0; i < kDof; ++i) s << (i ? ", " : "") << q[i];
  return s.str() + "]";
}

std::string segmentJson(const RobotModel& m, const Trajectory& tr, const PickConfig& pc, bool slow_at_end,
                        bool slow_at_start) {
  const double length = (m.fk(tr.path.back()).translation() - m.fk(tr.path.front()).translation()).norm();
  std::ostringstream s;
  s.precision(12);
  s << "{\"name\": \"" << tr.name << "\", \"cartesian\": " << (tr.cartesian ? "true" : "false")
    << ", \"duration\": " << tr.duration() << ", \"samples\": " << tr.t.size() << ", \"length\": " << length;
  s << ", \"slow_length\": " << (slow_at_end || slow_at_start ? pc.contact_slow_distance + pc.push_depth : 0.0)
    << ", \"slow_speed\": " << pc.approach_speed << ", \"slow_at_end\": " << (slow_at_end ? "true" : "false");
  s << ", \"section_end_times\": [";
  for (size_t k = 0; k < tr.sections.size(); ++k) s << (k ? ", " : "") << tr.sections[k].end_time;
  s << "], \"path\": [";
  for (size_t k = 0; k < tr.path.size(); ++k) s << (k ? ", " : "") << vec(tr.path[k]);
  return s.str() + "]}";
}

std::string limitsJson(const TrajectoryLimits& l) {
  std::ostringstream s;
  s << "{\"max_velocity\": " << vec(l.max_velocity) << ", \"max_acceleration\": " << vec(l.max_acceleration)
    << ", \"max_jerk\": " << vec(l.max_jerk) << ", \"max_tcp_speed\": " << l.max_tcp_speed
    << ", \"max_tcp_acceleration\": " << l.max_tcp_acceleration << "}";
  return s.str();
}

// The two waits of the executed pick, from the sim's states: seal = vacuum on until the
// arm moves again (the lift), release = vacuum off until the cup reads released (below
// pick.release_pressure, where the controller's release ends; the arm may already be home).
struct Waits {
  double release_pressure = 0.0;
  double seal = -1.0, release = -1.0;
  bool vacuum = false;
  double t_switch = -1.0;
  double* pending = nullptr;
  void observe(const SimState& st) {
    if (st.vacuum_on != vacuum) {
      vacuum = st.vacuum_on;
      t_switch = st.t;
      pending = vacuum ? &seal : &release;
    } else if (pending == &seal && st.qd.norm() > 0.0) {
      seal = st.t - t_switch;
      pending = nullptr;
    } else if (pending == &release && st.pressure < release_pressure) {
      release = st.t - t_switch;
      pending = nullptr;
    }
  }
};

// One grasp: the plan's segments (the carry as the hold check chose it for a bag of unknown
// mass, i.e. hold.max_bag_mass) and the executed pick's time per phase.
std::string benchGrasp(const std::shared_ptr<RobotModel>& model, const ControllerConfig& cfg, const Pose& grasp) {
  PickSequencer seq(model, cfg);
  PickPlan plan;
  std::string step;
  Status s = seq.plan(grasp, cfg.pick.home_joints, plan, step);
  if (s.ok && !(s = seq.chooseCarry(plan, 0.0)).ok) step = "carry";
  std::ostringstream o;
  o.precision(12);
  if (!s.ok) {
    o << "{\"ok\": false, \"step\": \"" << step << "\", \"cause\": \"" << causeName(s.cause) << "\"}";
    return o.str();
  }
  SimConfig sc;
  sc.dt = cfg.sim.dt;
  sc.rise_tau = cfg.sim.rise_tau;
  sc.decay_tau = cfg.sim.decay_tau;
  Waits waits;
  waits.release_pressure = cfg.pick.release_pressure;
  SimBackend sim(
      sc, cfg.pick.home_joints,
      [](const VacuumContext&) {
        OracleAnswer a;
        a.ok = a.sealed = a.success = true;
        a.vacuum_pressure = kGeneratorVacuum;
        return a;
      },
      [&waits](const SimState& st) { waits.observe(st); });
  const PickOutcome out = seq.run({grasp}, sim);
  const Trajectory& ap = plan.approach_line;
  const double approach = plan.to_pregrasp.duration() + ap.sections.front().end_time;
  const double push = ap.duration() - ap.sections.front().end_time;
  o << "{\"ok\": " << (out.success ? "true" : "false") << ", \"cycle\": " << out.cycle_time
    << ", \"carry_speed_scale\": " << out.carry_speed_scale
    << ", \"phases\": {\"approach\": " << approach << ", \"push\": " << push << ", \"seal\": " << waits.seal
    << ", \"lift\": " << plan.lift_line.duration() << ", \"carry\": " << plan.to_place.duration()
    << ", \"release\": " << waits.release << ", \"return\": " << plan.to_home.duration() << "}, \"segments\": [";
  const PickConfig& pc = cfg.pick;
  const RobotModel& m = *model;
  o << segmentJson(m, plan.to_pregrasp, pc, false, false) << ", " << segmentJson(m, ap, pc, true, false) << ", "
    << segmentJson(m, plan.retreat_line, pc, false, true) << ", " << segmentJson(m, plan.lift_line, pc, false, false)
    << ", " << segmentJson(m, plan.to_place, pc, false, false) << ", " << segmentJson(m, plan.to_home, pc, false, false)
    << "]}";
  return o.str();
}
}  // namespace

int main(int argc, char** argv) {
  std::string urdf = UR5SC_DEFAULT_URDF, config = UR5SC_DEFAULT_CONFIG, grasps, json;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--urdf") urdf = argv[i + 1];
    else if (a == "--config") config = argv[i + 1];
    else if (a == "--grasps") grasps = argv[i + 1];
    else if (a == "--json") json = argv[i + 1];
    else {
      std::cerr << "cycle_bench: unknown option " << a << "\n";
      return 2;
    }
  }
  if (grasps.empty() || json.empty()) {
    std::cerr << "usage: cycle_bench --grasps FILE --json OUT [--urdf P] [--config P]\n";
    return 2;
  }
  try {
    const ControllerConfig cfg = loadControllerConfig(config);
    auto model = RobotModel::fromFile(urdf, cfg.base_frame, cfg.tcp_frame);
    std::ifstream in(grasps);
    if (!in) throw std::runtime_error("cannot read " + grasps);
    std::ofstream out(json);
    out << "{\"limits\": " << limitsJson(cfg.limits) << ", \"seal_timeout\": " << cfg.pick.seal_timeout
        << ", \"release_time\": " << cfg.pick.release_time << ", \"grasps\": [\n";
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      double x, y, z, qx, qy, qz, qw;
      if (!(ls >> x >> y >> z >> qx >> qy >> qz >> qw)) continue;
      const Pose g = makePose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond(qw, qx, qy, qz).normalized());
      out << (n++ ? ",\n" : "") << benchGrasp(model, cfg, g);
    }
    out << "\n]}\n";
    std::cerr << "cycle_bench: " << n << " grasps -> " << json << "\n";
  } catch (const std::exception& e) {
    std::cerr << "cycle_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
