// The sim backend's seal oracle (bag_sim's check_grasp) as a ROS service client whose wait
// for the service and its answer together have ~oracle_timeout.
#pragma once
#include <bag_msgs/CheckGrasp.h>
#include <ros/ros.h>
#include <string>
#include "ur5_suction_control/deadline_call.h"
#include "ur5_suction_control/sim_backend.h"

namespace ur5sc {

// What a worker thread brings back from the oracle.
struct OracleReply {
  bool available = false, called = false;
  bag_msgs::CheckGrasp::Response response;
};

class OracleClient {
 public:
  OracleClient(ros::NodeHandle& nh, const std::string& service, double timeout, const std::string& scene_id);
  OracleAnswer ask(const VacuumContext& c);

 private:
  ros::ServiceClient oracle_;
  double oracle_timeout_;
  std::string scene_id_;
  DeadlineCaller<OracleReply> oracle_calls_;
};

}  // namespace ur5sc
