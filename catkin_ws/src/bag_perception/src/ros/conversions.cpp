#include "bag_perception/ros/conversions.h"

#include <sstream>

#include <pcl_conversions/pcl_conversions.h>
#include <ros/console.h>
#include <tf2_eigen/tf2_eigen.h>

#include "bag_perception/orientation.h"

namespace bag_perception {

namespace {

const sensor_msgs::PointField* findField(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const auto& f : msg.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

geometry_msgs::Quaternion quaternionMsg(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w();
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  return m;
}

}  // namespace

std::string checkCloudMessage(const sensor_msgs::PointCloud2& msg) {
  std::ostringstream err;
  for (const char* axis : {"x", "y", "z"}) {
    const sensor_msgs::PointField* f = findField(msg, axis);
    if (f == nullptr) {
      err << "PointCloud2 has no '" << axis << "' field";
      return err.str();
    }
    if (f->datatype != sensor_msgs::PointField::FLOAT32 || f->count != 1) {
      err << "field '" << axis << "' must be one FLOAT32, got datatype " << int(f->datatype)
          << " count " << f->count;
      return err.str();
    }
    if (f->offset + 4 > msg.point_step) {
      err << "field '" << axis << "' at offset " << f->offset << " exceeds point_step " << msg.point_step;
      return err.str();
    }
  }
  const uint64_t row_bytes = static_cast<uint64_t>(msg.width) * msg.point_step;
  if (msg.row_step < row_bytes) {
    err << "row_step " << msg.row_step << " < width*point_step " << row_bytes;
  } else if (msg.data.size() < static_cast<uint64_t>(msg.row_step) * msg.height) {
    err << "data holds " << msg.data.size() << " bytes, header promises "
        << static_cast<uint64_t>(msg.row_step) * msg.height;
  }
  return err.str();
}

Cloud::Ptr toCloud(const sensor_msgs::PointCloud2& msg) {
  Cloud::Ptr cloud(new Cloud);
  pcl::fromROSMsg(msg, *cloud);
  return cloud;
}

bag_msgs::PlaneCoefficients toMsg(const PlaneModel& plane, const std_msgs::Header& header) {
  bag_msgs::PlaneCoefficients msg;
  msg.header = header;
  const Eigen::Vector4f k = plane.coefficients();
  for (int i = 0; i < 4; ++i) msg.coefficients[i] = k[i];
  msg.inliers = plane.inliers;
  return msg;
}

PlaneModel fromMsg(const bag_msgs::PlaneCoefficients& msg) {
  PlaneModel plane;
  plane.normal = Eigen::Vector3f(msg.coefficients[0], msg.coefficients[1], msg.coefficients[2]);
  plane.d = static_cast<float>(msg.coefficients[3]);
  plane.inliers = msg.inliers;
  return plane;
}

bag_msgs::GraspCandidates toMsg(const std::vector<GraspCandidate>& candidates, Strategy strategy,
                                const Eigen::Isometry3d& target_from_cloud,
                                const std_msgs::Header& target_header) {
  bag_msgs::GraspCandidates msg;
  msg.header = target_header;
  msg.strategy = toString(strategy);
  const Eigen::Quaterniond rotation(target_from_cloud.rotation());
  for (const auto& c : candidates) {
    const Eigen::Vector3d n_cloud = c.normal.cast<double>();
    const Eigen::Vector3d p = target_from_cloud * c.position.cast<double>();
    const Eigen::Vector3d n = rotation * n_cloud;
    bag_msgs::GraspCandidate m;
    m.position.x = p.x();
    m.position.y = p.y();
    m.position.z = p.z();
    m.normal.x = n.x();
    m.normal.y = n.y();
    m.normal.z = n.z();
    // The bag frame is computed in the camera frame (eq. 4-6 use the camera y-axis).
    m.orientation = quaternionMsg((rotation * bagFrameOrientation(n_cloud)).normalized());
    m.score = c.score;
    m.neighbours = c.neighbours;
    msg.candidates.push_back(m);
  }
  return msg;
}

geometry_msgs::PoseStamped approachPose(const GraspCandidate& candidate,
                                        const Eigen::Isometry3d& target_from_cloud,
                                        const std_msgs::Header& target_header) {
  const Eigen::Quaterniond rotation(target_from_cloud.rotation());
  const Eigen::Vector3d p = target_from_cloud * candidate.position.cast<double>();
  geometry_msgs::PoseStamped pose;
  pose.header = target_header;
  pose.pose.position.x = p.x();
  pose.pose.position.y = p.y();
  pose.pose.position.z = p.z();
  pose.pose.orientation =
      quaternionMsg((rotation * approachOrientation(candidate.normal.cast<double>())).normalized());
  return pose;
}

void CauseThrottledLog::error(const std::string& cause, const std::string& message) {
  const ros::WallTime now = ros::WallTime::now();
  auto it = last_.find(cause);
  if (it != last_.end() && (now - it->second).toSec() < period_) return;
  last_[cause] = now;
  ROS_ERROR_STREAM("[" << prefix_ << "] " << cause << ": " << message);
}

}  // namespace bag_perception
