// bag_perception/Preprocess: organized camera cloud in, largest above-table cluster and
// the table plane out: the fusion and preprocessing half of the PerceptionPipeline
// (~preset and parameters). Logic lives in the core; this converts and publishes.
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <nodelet/nodelet.h>
#include <pcl_conversions/pcl_conversions.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <geometry_msgs/PointStamped.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Empty.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "bag_perception/pipeline.h"
#include "bag_perception/ros/conversions.h"
#include "bag_perception/ros/ros_parameters.h"
#include "bag_perception/ros/trace.h"

namespace bag_perception {

class PreprocessNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    PipelineConfig config;
    std::string problem = readParameters(pnh, preprocessParameters(), &config);
    std::string method;
    if (problem.empty() && pnh.getParam("fusion_method", method) && !parseFusionMethod(method, &config.fusion.method)) {
      problem = "parameter " + pnh.resolveName("fusion_method") + " must be median | mean, got '" + method + "'";
    }
    if (!problem.empty()) {
      NODELET_FATAL_STREAM("refusing to start: " << problem);
      throw std::invalid_argument(problem);
    }
    pipeline_ = std::make_unique<PerceptionPipeline>(config);
    const FusionConfig& fusion = pipeline_->config().fusion;
    log_ = std::make_unique<CauseThrottledLog>(getName(), 2.0);
    fusion_ = std::make_unique<TemporalFusion>(fusion);
    bag_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("bag_cloud", 1);
    table_pub_ = pnh.advertise<bag_msgs::PlaneCoefficients>("table", 1);
    trace_pub_ = nh.advertise<bag_msgs::StageTrace>("perception_trace", 100);
    cloud_sub_ = nh.subscribe("camera/depth/color/points", 1, &PreprocessNodelet::onCloud, this);
    // Multi-bag picking: a task node passes over a bag that would not seal.
    exclude_sub_ = pnh.subscribe("exclude", 10, &PreprocessNodelet::onExclude, this);
    clear_sub_ = pnh.subscribe("clear_exclusions", 1, &PreprocessNodelet::onClearExclusions, this);
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    NODELET_INFO_STREAM("listening on " << cloud_sub_.getTopic());
  }

  void onExclude(const geometry_msgs::PointStampedConstPtr& msg) {
    const Eigen::Vector3d p(msg->point.x, msg->point.y, msg->point.z);
    if (!p.allFinite() || msg->header.frame_id.empty()) {
      log_->error("bad_exclude", "exclude point must be finite with a frame_id; ignored");
      return;
    }
    std::lock_guard<std::mutex> lock(exclude_mutex_);
    excluded_.push_back(*msg);
    NODELET_INFO_STREAM("passing over the cluster at " << p.transpose() << " (" << msg->header.frame_id << "), "
                                                        << excluded_.size() << " excluded");
  }

  void onClearExclusions(const std_msgs::EmptyConstPtr&) {
    std::lock_guard<std::mutex> lock(exclude_mutex_);
    excluded_.clear();
  }

  // The excluded points in the cloud's frame (latest TF); a point without a transform is
  // left out this time, and said so.
  std::vector<Eigen::Vector3f> excludedIn(const std::string& frame) {
    std::lock_guard<std::mutex> lock(exclude_mutex_);
    std::vector<Eigen::Vector3f> out;
    for (const auto& e : excluded_) {
      try {
        const Eigen::Isometry3d T =
            tf2::transformToEigen(tf_buffer_->lookupTransform(frame, e.header.frame_id, ros::Time(0)));
        out.push_back((T * Eigen::Vector3d(e.point.x, e.point.y, e.point.z)).cast<float>());
      } catch (const tf2::TransformException& ex) {
        log_->error("exclude_tf", std::string("exclude point not used: ") + ex.what());
      }
    }
    return out;
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    FrameTrace trace(trace_pub_, getName());
    const std::string bad = checkCloudMessage(*msg);
    if (!bad.empty()) {
      log_->error("malformed_cloud", bad + "; dropped");
      return trace.finish(msg->header, "malformed_cloud");
    }
    try {
      // Fusion keeps past clouds in its window, so only without it is the buffer reused.
      const bool fusing = pipeline_->config().fusion.frames > 1;
      Cloud::Ptr cloud = fusing ? toCloud(*msg) : toCloud(*msg, &input_buffer_);
      trace.step("to_cloud");
      // Depth fusion over the last fusion_frames organized clouds (1 = off).
      if (fusing && cloud->isOrganized()) cloud = fusion_->push(cloud);
      const PreprocessResult result = pipeline_->preprocess(*cloud, excludedIn(msg->header.frame_id));
      trace.step("preprocess");
      sensor_msgs::PointCloud2Ptr out(new sensor_msgs::PointCloud2);
      pcl::toROSMsg(*result.bag_cloud, *out);
      out->header = msg->header;
      // Both carry the input's stamp, so the Grasp nodelet can pair them exactly.
      table_pub_.publish(boost::make_shared<bag_msgs::PlaneCoefficients>(toMsg(result.table, msg->header)));
      bag_pub_.publish(out);
      trace.step("publish");
      trace.finish(msg->header, "published");
    } catch (const PerceptionError& e) {
      log_->error(toString(e.code()), std::string(e.what()) + "; nothing published");
      trace.finish(msg->header, toString(e.code()));
    }
  }

  std::unique_ptr<PerceptionPipeline> pipeline_;
  std::unique_ptr<CauseThrottledLog> log_;
  std::unique_ptr<TemporalFusion> fusion_;
  Cloud::Ptr input_buffer_;  // the last frame's cloud, refilled by the next
  ros::Subscriber cloud_sub_, exclude_sub_, clear_sub_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::mutex exclude_mutex_;
  std::vector<geometry_msgs::PointStamped> excluded_;
  ros::Publisher bag_pub_, table_pub_, trace_pub_;
};

}  // namespace bag_perception

PLUGINLIB_EXPORT_CLASS(bag_perception::PreprocessNodelet, nodelet::Nodelet)
