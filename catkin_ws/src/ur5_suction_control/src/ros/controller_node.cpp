// controller_node: thin ROS wrapper around the ur5_suction_control core. Reads its
// parameters once (node_params: bad value -> error naming it, exit), builds the sim or
// URScript backend, and hands the pick interface to PickService (pick_service), what it
// publishes of the arm to StatePublisher (state_publisher: joint states, TF, TCP pose,
// trajectories, suction command, vacuum pressure), the sim's pacing to SimPacer
// (sim_pacing) and the seal oracle to OracleClient (oracle_client). See README.md.
#include <ros/ros.h>
#include <atomic>
#include <memory>
#include "node_params.h"
#include "oracle_client.h"
#include "pick_service.h"
#include "sim_pacing.h"
#include "state_publisher.h"
#include "ur5_suction_control/pick_sequence.h"
#include "ur5_suction_control/sim_backend.h"
#include "ur5_suction_control/urscript_backend.h"

using namespace ur5sc;

namespace {

class ControllerNode {
 public:
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : p_([&pnh] {
          RosParamSource src(pnh);
          return readParameters(src);
        }()),
        pacer_(p_.time_scale) {
    model_ = RobotModel::fromFile(p_.urdf_path, p_.cfg.base_frame, p_.cfg.tcp_frame);
    if (model_->jointNames() != p_.cfg.joint_names)
      badParam("config_path", "joint_names do not match the URDF chain");
    seq_ = std::make_unique<PickSequencer>(model_, p_.cfg);
    state_ = std::make_unique<StatePublisher>(
        nh, p_.cfg, RobotModel::fromFile(p_.urdf_path, p_.cfg.base_frame, p_.cfg.tcp_frame), p_.publish_rate);
    seq_->on_trajectory = [this](const Trajectory& t) { state_->publishTrajectory(t); };
    seq_->on_vacuum = [this](bool on) { state_->publishSuction(on); };
    backend_ = p_.backend_name == "sim" ? simBackend(nh) : urscriptBackend();
    picks_ = std::make_unique<PickService>(
        nh, p_, *seq_, *backend_, *state_, [this]() { pacer_.restart(backend_->now()); }, busy_);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0 / p_.publish_rate),
                                [this](const ros::WallTimerEvent&) { onTimer(); });
    ROS_INFO("controller_node: backend=%s, %s -> %s, %zu collision boxes, time_scale=%.2f",
             p_.backend_name.c_str(), p_.cfg.base_frame.c_str(), p_.cfg.tcp_frame.c_str(),
             p_.cfg.collision.boxes.size(), p_.time_scale);
  }

 private:
  std::unique_ptr<Backend> simBackend(ros::NodeHandle& nh) {
    oracle_ = std::make_unique<OracleClient>(nh, p_.oracle_service, p_.oracle_timeout, p_.scene_id);
    SimConfig sc;
    sc.dt = p_.cfg.sim.dt;
    sc.rise_tau = p_.cfg.sim.rise_tau;
    sc.decay_tau = p_.cfg.sim.decay_tau;
    auto sim = std::make_unique<SimBackend>(
        sc, p_.initial_joints, [this](const VacuumContext& c) { return oracle_->ask(c); },
        [this](const SimState& s) { onSimState(s); });
    state_->setDisplayed(p_.initial_joints, 0.0, false);
    return sim;
  }

  std::unique_ptr<Backend> urscriptBackend() {
    UrScriptConfig uc;
    uc.host = p_.ur_host;
    uc.script_port = p_.ur_script_port;
    uc.rt_port = p_.ur_rt_port;
    uc.vacuum_output = p_.ur_vacuum_output;
    uc.vacuum_sensor_input = p_.ur_vacuum_input;
    uc.max_state_age = p_.cfg.pick.max_state_age;
    auto ur = std::make_unique<UrScriptBackend>(uc);
    if (!ur->waitForState(5.0))
      badParam("robot_host", "unreachable: no real-time state from " + p_.ur_host + ":" +
                                 std::to_string(p_.ur_rt_port) + " within 5 s");
    return ur;
  }

  // Each simulated step: shown, paced to wall time, published on a vacuum change or when due.
  void onSimState(const SimState& s) {
    state_->setDisplayed(s.q, s.pressure, s.vacuum_on);
    pacer_.pace(s);
    const bool event = s.vacuum_on != last_vac_;
    last_vac_ = s.vacuum_on;
    state_->publishIfDue(event);
  }

  void onTimer() {
    if (busy_) return;  // the sim callback publishes while a pick runs
    if (p_.backend_name == "urscript") {
      // Stale or rejected state is not published as the arm's joints.
      const StateSample st = backend_->jointState();
      const Status ok = checkJointState(st, *model_, p_.cfg.pick.max_state_age);
      if (!ok.ok) {
        ROS_WARN_THROTTLE(2.0, "controller_node: not publishing joint_states: %s: %s", causeName(ok.cause).c_str(),
                          ok.detail.c_str());
        return;
      }
      state_->setDisplayed(st.q, backend_->vacuumPressure(), false);
    }
    state_->publish();
  }

  NodeParams p_;
  SimPacer pacer_;
  std::shared_ptr<RobotModel> model_;
  std::unique_ptr<PickSequencer> seq_;
  std::unique_ptr<StatePublisher> state_;
  std::unique_ptr<OracleClient> oracle_;
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<PickService> picks_;
  ros::WallTimer timer_;
  std::atomic<bool> busy_{false};
  bool last_vac_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "controller_node");
  ros::NodeHandle nh, pnh("~");
  try {
    ControllerNode node(nh, pnh);
    ros::AsyncSpinner spinner(3);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("controller_node: %s", e.what());
    return 1;
  }
  return 0;
}
