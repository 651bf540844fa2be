// controller_node's parameters, read once at start: a bad value is an error naming the
// parameter and the node exits (no silent default for what matters).
#pragma once
#include <ros/ros.h>
#include <string>
#include "ur5_suction_control/config.h"

namespace ur5sc {

struct NodeParams {
  ControllerConfig cfg;
  std::string urdf_path, config_path, backend_name, oracle_service, scene_id, ur_host;
  double time_scale = 1.0, publish_rate = 50.0, tf_timeout = 0.5, oracle_timeout = 5.0;
  int ur_script_port = 30002, ur_rt_port = 30003, ur_vacuum_output = 0, ur_vacuum_input = 0;
  JointVector initial_joints;
};

NodeParams readParameters(ros::NodeHandle& pnh);

[[noreturn]] void fatal(const std::string& what);
[[noreturn]] void badParam(const std::string& name, const std::string& why);

}  // namespace ur5sc
