#include "node_params.h"
#include <ros/package.h>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace ur5sc {
namespace {

template <typename T>
T param(ParamSource& src, const std::string& name, const T& def) {
  T v;
  return src.get(name, v) ? v : def;
}

// The config file, with the safety bounds the node's parameters override, validated with
// it in one place.
ControllerConfig readConfig(ParamSource& src, const std::string& config_path) {
  ControllerConfig cfg;
  try {
    cfg = loadControllerConfig(config_path);
  } catch (const std::exception& e) {
    badParam("config_path", std::string("(") + config_path + "): " + e.what());
  }
  cfg.pick.max_approach_tilt =
      param<double>(src, "max_approach_tilt_deg", cfg.pick.max_approach_tilt * 180.0 / M_PI) * M_PI / 180.0;
  cfg.pick.max_state_age = param<double>(src, "max_state_age", cfg.pick.max_state_age);
  cfg.pick.max_seal_attempts = param<int>(src, "max_seal_attempts", cfg.pick.max_seal_attempts);
  try {
    validateConfig(cfg);
  } catch (const std::exception& e) {
    fatal(std::string(e.what()) +
          " (~max_approach_tilt_deg, ~max_state_age and ~max_seal_attempts override these pick.* keys)");
  }
  return cfg;
}

void readRobotLink(ParamSource& src, NodeParams& p) {
  p.ur_host = param<std::string>(src, "robot_host", "192.168.1.10");
  p.ur_script_port = param<int>(src, "script_port", 30002);
  p.ur_rt_port = param<int>(src, "rt_port", 30003);
  p.ur_vacuum_output = param<int>(src, "vacuum_output", 0);
  p.ur_vacuum_input = param<int>(src, "vacuum_sensor_input", 0);
  if (p.ur_vacuum_output < 0 || p.ur_vacuum_output > 7) badParam("vacuum_output", "must be 0..7");
  if (p.ur_vacuum_input < 0 || p.ur_vacuum_input > 7) badParam("vacuum_sensor_input", "must be 0..7");
}

}  // namespace

[[noreturn]] void fatal(const std::string& what) {
  ROS_FATAL("controller_node: %s", what.c_str());
  ros::shutdown();
  std::exit(1);
}

[[noreturn]] void badParam(const std::string& name, const std::string& why) {
  fatal("parameter ~" + name + " " + why);
}

NodeParams readParameters(ParamSource& src) {
  NodeParams p;
  const std::string share = ros::package::getPath("ur5_suction_control");
  p.urdf_path = param<std::string>(src, "urdf_path", share + "/urdf/ur5_suction.urdf");
  p.config_path = param<std::string>(src, "config_path", share + "/config/controller.yaml");
  p.cfg = readConfig(src, p.config_path);
  p.backend_name = param<std::string>(src, "backend", "sim");
  if (p.backend_name != "sim" && p.backend_name != "urscript")
    badParam("backend", "must be 'sim' or 'urscript' (got '" + p.backend_name + "')");
  p.time_scale = param<double>(src, "time_scale", 1.0);
  if (!(p.time_scale > 0.0) || !std::isfinite(p.time_scale)) badParam("time_scale", "must be > 0");
  p.publish_rate = param<double>(src, "publish_rate", 50.0);
  if (!(p.publish_rate > 0.0 && p.publish_rate <= 1000.0)) badParam("publish_rate", "must be in (0, 1000] Hz");
  p.tf_timeout = param<double>(src, "tf_timeout", 0.5);
  if (!(p.tf_timeout >= 0.0)) badParam("tf_timeout", "must be >= 0 s");
  p.oracle_service = param<std::string>(src, "oracle_service", "check_grasp");
  p.oracle_timeout = param<double>(src, "oracle_timeout", 5.0);
  if (!(p.oracle_timeout > 0.0)) badParam("oracle_timeout", "must be > 0 s");
  p.scene_id = param<std::string>(src, "scene_id", "");
  std::vector<double> q0;
  if (src.get("initial_joints", q0)) {
    if (q0.size() != 6) badParam("initial_joints", "must have 6 values (rad)");
    for (int i = 0; i < 6; ++i) p.initial_joints[i] = q0[i];
  } else {
    p.initial_joints = p.cfg.pick.home_joints;
  }
  readRobotLink(src, p);
  return p;
}

}  // namespace ur5sc
