// bag_perception/PclReference: the pcl_ros-style chain (core pclReferenceChain) on each
// camera cloud, for the streaming benchmark's anchor: publishes the largest cluster and a
// perception_trace record. Converts the message with pcl::fromROSMsg, as pcl_ros does.
#include <memory>

#include <nodelet/nodelet.h>
#include <pcl_conversions/pcl_conversions.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "bag_perception/pcl_reference.h"
#include "bag_perception/ros/trace.h"

namespace bag_perception {

class PclReferenceNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    cluster_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("cluster", 1);
    trace_pub_ = nh.advertise<bag_msgs::StageTrace>("perception_trace", 100);
    cloud_sub_ = nh.subscribe("camera/depth/color/points", 1, &PclReferenceNodelet::onCloud, this);
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    FrameTrace trace(trace_pub_, getName());
    Cloud cloud;
    pcl::fromROSMsg(*msg, cloud);
    trace.step("from_ros_msg");
    const PclReferenceResult result = pclReferenceChain(cloud, PclReferenceConfig());
    trace.step("pcl_chain");
    sensor_msgs::PointCloud2Ptr out(new sensor_msgs::PointCloud2);
    pcl::toROSMsg(*result.largest_cluster, *out);
    out->header = msg->header;
    cluster_pub_.publish(out);
    trace.step("publish");
    trace.finish(msg->header, result.clusters > 0 ? "published" : "no_cluster");
  }

  ros::Subscriber cloud_sub_;
  ros::Publisher cluster_pub_, trace_pub_;
};

}  // namespace bag_perception

PLUGINLIB_EXPORT_CLASS(bag_perception::PclReferenceNodelet, nodelet::Nodelet)
