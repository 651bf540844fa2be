// bag_perception/CloudReplay: plays realsense-ros topics (organized cloud, colour image,
// camera_info) from a bag_sim frame folder or a rosbag at a fixed rate, restamped now,
// looping. Messages are published as shared pointers, so nodelets in the same manager
// get them without a copy or serialization.
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nodelet/nodelet.h>
#include <pcl/io/pcd_io.h>
#include <pcl_conversions/pcl_conversions.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "bag_perception/ros/ros_parameters.h"
#include "bag_perception/ros/trace.h"
#include "bag_perception/stream.h"

namespace bag_perception {

namespace {

struct ReplayFrame {
  sensor_msgs::PointCloud2Ptr cloud;
  sensor_msgs::ImagePtr image;      // may be null (a bag without images)
  sensor_msgs::CameraInfoPtr info;  // may be null
};

sensor_msgs::ImagePtr imageMsg(const RgbImage& rgb) {
  sensor_msgs::ImagePtr m(new sensor_msgs::Image);
  m->width = rgb.width;
  m->height = rgb.height;
  m->encoding = "rgb8";
  m->step = 3 * rgb.width;
  m->data = rgb.data;
  return m;
}

sensor_msgs::CameraInfoPtr infoMsg(const Intrinsics& k) {
  sensor_msgs::CameraInfoPtr m(new sensor_msgs::CameraInfo);
  m->width = k.width;
  m->height = k.height;
  m->distortion_model = "plumb_bob";
  m->D.assign(5, 0.0);
  m->K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  m->R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m->P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  return m;
}

std::vector<ReplayFrame> loadFolder(const std::string& dir, const std::string& frame_id) {
  std::vector<ReplayFrame> frames;
  for (const FrameFiles& f : listFrameFolder(dir)) {
    pcl::PCLPointCloud2 pc;
    if (pcl::io::loadPCDFile(f.cloud, pc) != 0) throw std::runtime_error("cannot read " + f.cloud);
    ReplayFrame fr;
    fr.cloud.reset(new sensor_msgs::PointCloud2);
    pcl_conversions::moveFromPCL(pc, *fr.cloud);
    fr.image = imageMsg(readRgbPng(f.color));
    if (!f.info.empty()) {
      if (const auto k = readIntrinsics(f.info)) fr.info = infoMsg(*k);
    }
    fr.cloud->header.frame_id = frame_id;
    fr.image->header.frame_id = frame_id;
    if (fr.info) fr.info->header.frame_id = frame_id;
    frames.push_back(fr);
  }
  return frames;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Frames of a rosbag: each cloud with the image and camera_info of the same stamp.
std::vector<ReplayFrame> loadBag(const std::string& path, const std::string& frame_id) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::map<ros::Time, ReplayFrame> by_stamp;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    const std::string& topic = m.getTopic();
    if (endsWith(topic, "depth/color/points")) {
      if (auto c = m.instantiate<sensor_msgs::PointCloud2>()) by_stamp[c->header.stamp].cloud = c;
    } else if (endsWith(topic, "color/image_raw")) {
      if (auto i = m.instantiate<sensor_msgs::Image>()) by_stamp[i->header.stamp].image = i;
    } else if (endsWith(topic, "color/camera_info")) {
      if (auto k = m.instantiate<sensor_msgs::CameraInfo>()) by_stamp[k->header.stamp].info = k;
    }
  }
  std::vector<ReplayFrame> frames;
  for (auto& entry : by_stamp) {
    ReplayFrame& fr = entry.second;
    if (!fr.cloud) continue;
    if (!frame_id.empty()) {
      fr.cloud->header.frame_id = frame_id;
      if (fr.image) fr.image->header.frame_id = frame_id;
      if (fr.info) fr.info->header.frame_id = frame_id;
    }
    frames.push_back(fr);
  }
  if (frames.empty()) throw std::runtime_error("rosbag " + path + " holds no */depth/color/points cloud");
  return frames;
}

// The message to publish now: the stored one when no subscriber still holds it (its
// header is rewritten), else a copy, so a message already delivered is never changed.
template <class M>
boost::shared_ptr<M> outgoing(boost::shared_ptr<M>* slot) {
  if (!slot->unique()) *slot = boost::make_shared<M>(**slot);
  return *slot;
}

}  // namespace

class CloudReplayNodelet : public nodelet::Nodelet {
 public:
  ~CloudReplayNodelet() override {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string problem = readConfig(pnh);
    if (!problem.empty()) {
      NODELET_FATAL_STREAM("refusing to start: " << problem);
      throw std::invalid_argument(problem);
    }
    ros::NodeHandle& nh = getNodeHandle();
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("camera/depth/color/points", 1);
    image_pub_ = nh.advertise<sensor_msgs::Image>("camera/color/image_raw", 1);
    info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("camera/color/camera_info", 1);
    trace_pub_ = nh.advertise<bag_msgs::StageTrace>("perception_trace", 100);
    // Loading takes seconds; onInit must not block the manager.
    thread_ = std::thread(&CloudReplayNodelet::run, this);
  }

  std::string readConfig(const ros::NodeHandle& pnh) {
    frames_dir_ = readString(pnh, "frames_dir", "");
    bag_path_ = readString(pnh, "bag", "");
    if (frames_dir_.empty() == bag_path_.empty()) {
      return "exactly one of " + pnh.resolveName("frames_dir") + " and " + pnh.resolveName("bag") + " must be set";
    }
    frame_id_ = readString(pnh, "frame_id", "camera_color_optical_frame");
    std::string problem = readPositive(pnh, "rate", &rate_);
    if (problem.empty()) {
      pnh.param("start_delay", start_delay_, start_delay_);
      if (!(start_delay_ >= 0)) problem = "parameter " + pnh.resolveName("start_delay") + " must be >= 0";
    }
    pnh.param("loop", loop_, loop_);
    pnh.param("max_frames", max_frames_, max_frames_);
    pnh.param("whole_microsecond_stamps", whole_microsecond_stamps_, whole_microsecond_stamps_);
    if (problem.empty() && max_frames_ < 0) problem = "parameter " + pnh.resolveName("max_frames") + " must be >= 0";
    return problem;
  }

  void run() {
    std::vector<ReplayFrame> frames;
    try {
      frames = frames_dir_.empty() ? loadBag(bag_path_, frame_id_) : loadFolder(frames_dir_, frame_id_);
    } catch (const std::exception& e) {
      NODELET_FATAL_STREAM("cannot load frames: " << e.what() << "; publishing nothing");
      return;
    }
    NODELET_INFO_STREAM("loaded " << frames.size() << " frames; publishing at " << rate_ << " Hz after "
                                  << start_delay_ << " s" << (loop_ ? ", looping" : ""));
    sleepUntil(now() + start_delay_);
    RateSchedule schedule(rate_);
    schedule.start(now());
    int64_t published = 0;
    for (size_t i = 0; !stop_ && ros::ok(); i = (i + 1) % frames.size()) {
      if (i == 0 && published > 0 && !loop_) break;
      if (max_frames_ > 0 && published >= max_frames_) break;
      sleepUntil(schedule.next(now()));
      if (stop_) break;
      publishFrame(&frames[i], static_cast<uint32_t>(published));
      ++published;
    }
    NODELET_INFO_STREAM("published " << published << " frames; " << schedule.skipped()
                                     << " ticks skipped because publishing ran late");
  }

  void publishFrame(ReplayFrame* fr, uint32_t seq) {
    FrameTrace trace(trace_pub_, "replay");
    std_msgs::Header header;
    header.seq = seq;
    header.stamp = ros::Time::now();
    // PCL headers hold microseconds: a pcl_ros nodelet's output keeps the stamp only if it
    // has no nanoseconds left over.
    if (whole_microsecond_stamps_) header.stamp.fromNSec(header.stamp.toNSec() / 1000 * 1000);
    header.frame_id = fr->cloud->header.frame_id;
    auto cloud = outgoing(&fr->cloud);
    cloud->header = header;
    cloud_pub_.publish(cloud);
    if (fr->image) {
      auto image = outgoing(&fr->image);
      image->header = header;
      image_pub_.publish(image);
    }
    if (fr->info) {
      auto info = outgoing(&fr->info);
      info->header = header;
      info_pub_.publish(info);
    }
    trace.finish(header, "published");
  }

  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  // Short sleeps so a shutdown is never waited on for long.
  void sleepUntil(double t) {
    for (double left = t - now(); left > 0 && !stop_; left = t - now()) {
      std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, 0.1)));
    }
  }

  std::string frames_dir_, bag_path_, frame_id_;
  double rate_ = 30.0, start_delay_ = 1.0;
  bool loop_ = true;
  bool whole_microsecond_stamps_ = false;
  int max_frames_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  ros::Publisher cloud_pub_, image_pub_, info_pub_, trace_pub_;
};

}  // namespace bag_perception

PLUGINLIB_EXPORT_CLASS(bag_perception::CloudReplayNodelet, nodelet::Nodelet)
