#include "state_publisher.h"
#include <geometry_msgs/PoseStamped.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <tf2_eigen/tf2_eigen.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <vector>

namespace ur5sc {

StatePublisher::StatePublisher(ros::NodeHandle& nh, const ControllerConfig& cfg,
                               std::shared_ptr<RobotModel> tf_model, double publish_rate)
    : cfg_(cfg), tf_model_(std::move(tf_model)), publish_rate_(publish_rate) {
  pub_js_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  pub_traj_ = nh.advertise<trajectory_msgs::JointTrajectory>("joint_trajectory", 10);
  pub_suction_ = nh.advertise<std_msgs::Bool>("suction_command", 10, true);
  pub_pressure_ = nh.advertise<std_msgs::Float64>("vacuum_pressure", 10);
  pub_tcp_ = nh.advertise<geometry_msgs::PoseStamped>("tcp_pose", 10);
}

void StatePublisher::setDisplayed(const JointVector& q, double pressure, bool vacuum_on) {
  std::lock_guard<std::mutex> lk(disp_mu_);
  disp_q_ = q;
  disp_p_ = pressure;
  disp_vac_ = vacuum_on;
}

void StatePublisher::publishIfDue(bool event) {
  if (event || (ros::WallTime::now() - last_pub_).toSec() >= 1.0 / publish_rate_) publish();
}

void StatePublisher::publish() {
  JointVector q;
  double p;
  {
    std::lock_guard<std::mutex> lk(disp_mu_);
    q = disp_q_;
    p = disp_p_;
  }
  std::lock_guard<std::mutex> lk(pub_mu_);
  last_pub_ = ros::WallTime::now();
  const ros::Time stamp = ros::Time::now();
  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  js.name = cfg_.joint_names;
  js.position.assign(q.data(), q.data() + 6);
  pub_js_.publish(js);
  std_msgs::Float64 pm;
  pm.data = p;
  pub_pressure_.publish(pm);
  broadcastArm(q, stamp);
}

// TF of the arm from KDL FK, and the TCP pose in the base frame.
void StatePublisher::broadcastArm(const JointVector& q, const ros::Time& stamp) {
  const std::vector<Pose> frames = tf_model_->linkFrames(q);
  const auto& names = tf_model_->linkNames();
  std::vector<geometry_msgs::TransformStamped> tfs;
  for (size_t i = 1; i < frames.size(); ++i) {
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(frames[i - 1].inverse() * frames[i]);
    t.header.stamp = stamp;
    t.header.frame_id = names[i - 1];
    t.child_frame_id = names[i];
    tfs.push_back(t);
  }
  tf_broadcaster_.sendTransform(tfs);
  geometry_msgs::PoseStamped tcp;
  tcp.header.stamp = stamp;
  tcp.header.frame_id = cfg_.base_frame;
  tcp.pose = tf2::toMsg(frames.back());
  pub_tcp_.publish(tcp);
}

void StatePublisher::publishTrajectory(const Trajectory& t) {
  trajectory_msgs::JointTrajectory m;
  m.header.stamp = ros::Time::now();
  m.header.frame_id = cfg_.base_frame;
  m.joint_names = cfg_.joint_names;
  for (size_t i = 0; i < t.t.size(); ++i) {
    trajectory_msgs::JointTrajectoryPoint p;
    p.positions.assign(t.q[i].data(), t.q[i].data() + 6);
    p.velocities.assign(t.qd[i].data(), t.qd[i].data() + 6);
    p.accelerations.assign(t.qdd[i].data(), t.qdd[i].data() + 6);
    p.time_from_start = ros::Duration(t.t[i]);
    m.points.push_back(p);
  }
  pub_traj_.publish(m);
}

void StatePublisher::publishSuction(bool on) {
  std_msgs::Bool b;
  b.data = on;
  pub_suction_.publish(b);
}

}  // namespace ur5sc
