// bag_perception/Preprocess: organized camera cloud in, largest above-table cluster and
// the table plane out. Logic lives in the core; this converts and publishes.
#include <memory>
#include <stdexcept>

#include <nodelet/nodelet.h>
#include <pcl_conversions/pcl_conversions.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "bag_perception/fusion.h"
#include "bag_perception/preprocess.h"
#include "bag_perception/ros/conversions.h"
#include "bag_perception/ros/ros_parameters.h"

namespace bag_perception {

class PreprocessNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string problem = readParameters(pnh, preprocessParameters(), &config_);
    const std::string method = readString(pnh, "fusion_method", "median");
    if (problem.empty() && !parseFusionMethod(method, &config_.fusion.method)) {
      problem = "parameter " + pnh.resolveName("fusion_method") + " must be median | mean, got '" + method + "'";
    }
    if (!problem.empty()) {
      NODELET_FATAL_STREAM("refusing to start: " << problem);
      throw std::invalid_argument(problem);
    }
    log_ = std::make_unique<CauseThrottledLog>(getName(), 2.0);
    fusion_ = std::make_unique<TemporalFusion>(config_.fusion);
    bag_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("bag_cloud", 1);
    table_pub_ = pnh.advertise<bag_msgs::PlaneCoefficients>("table", 1);
    cloud_sub_ = nh.subscribe("camera/depth/color/points", 1, &PreprocessNodelet::onCloud, this);
    NODELET_INFO_STREAM("listening on " << cloud_sub_.getTopic());
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    const std::string bad = checkCloudMessage(*msg);
    if (!bad.empty()) {
      log_->error("malformed_cloud", bad + "; dropped");
      return;
    }
    try {
      Cloud::Ptr cloud = toCloud(*msg);
      // Depth fusion over the last fusion_frames organized clouds (1 = off).
      if (config_.fusion.frames > 1 && cloud->isOrganized()) cloud = fusion_->push(cloud);
      const PreprocessResult result = preprocess(*cloud, config_.preprocess);
      sensor_msgs::PointCloud2Ptr out(new sensor_msgs::PointCloud2);
      pcl::toROSMsg(*result.bag_cloud, *out);
      out->header = msg->header;
      // Both carry the input's stamp, so the Grasp nodelet can pair them exactly.
      table_pub_.publish(boost::make_shared<bag_msgs::PlaneCoefficients>(toMsg(result.table, msg->header)));
      bag_pub_.publish(out);
    } catch (const PerceptionError& e) {
      log_->error(toString(e.code()), std::string(e.what()) + "; nothing published");
    }
  }

  PipelineConfig config_;
  std::unique_ptr<CauseThrottledLog> log_;
  std::unique_ptr<TemporalFusion> fusion_;
  ros::Subscriber cloud_sub_;
  ros::Publisher bag_pub_, table_pub_;
};

}  // namespace bag_perception

PLUGINLIB_EXPORT_CLASS(bag_perception::PreprocessNodelet, nodelet::Nodelet)
