// controller_node's parameters, read once at start: a bad value is an error naming the
// parameter and the node exits (no silent default for what matters).
#pragma once
#include <ros/ros.h>
#include <string>
#include <vector>
#include "ur5_suction_control/config.h"

namespace ur5sc {

struct NodeParams {
  ControllerConfig cfg;
  std::string urdf_path, config_path, backend_name, oracle_service, scene_id, ur_host;
  double time_scale = 1.0, publish_rate = 50.0, tf_timeout = 0.5, oracle_timeout = 5.0;
  int ur_script_port = 30002, ur_rt_port = 30003, ur_vacuum_output = 0, ur_vacuum_input = 0;
  JointVector initial_joints;
};

// Where the parameters come from: the node's private NodeHandle, or a table in a test
// (which records the names asked: the README's parameter table is checked against them).
class ParamSource {
 public:
  virtual ~ParamSource() = default;
  // False when the parameter is not set (or not of this type): the default applies.
  virtual bool get(const std::string& name, double& v) = 0;
  virtual bool get(const std::string& name, int& v) = 0;
  virtual bool get(const std::string& name, std::string& v) = 0;
  virtual bool get(const std::string& name, std::vector<double>& v) = 0;
};

class RosParamSource : public ParamSource {
 public:
  explicit RosParamSource(ros::NodeHandle& pnh) : pnh_(pnh) {}
  bool get(const std::string& name, double& v) override { return pnh_.getParam(name, v); }
  bool get(const std::string& name, int& v) override { return pnh_.getParam(name, v); }
  bool get(const std::string& name, std::string& v) override { return pnh_.getParam(name, v); }
  bool get(const std::string& name, std::vector<double>& v) override { return pnh_.getParam(name, v); }

 private:
  ros::NodeHandle& pnh_;
};

NodeParams readParameters(ParamSource& src);

[[noreturn]] void fatal(const std::string& what);
[[noreturn]] void badParam(const std::string& name, const std::string& why);

}  // namespace ur5sc
