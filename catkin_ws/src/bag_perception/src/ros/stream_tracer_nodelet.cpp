// bag_perception/StreamTracer: collects every stage's bag_msgs/StageTrace (and the arrival
// of any tapped PointCloud2 topic) per frame and writes the latency / drop summary of the
// core StreamTracer as JSON, every write_period and when unloaded.
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include <bag_msgs/StageTrace.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "bag_perception/ros/ros_parameters.h"
#include "bag_perception/stream.h"

namespace bag_perception {

class StreamTracerNodelet : public nodelet::Nodelet {
 public:
  ~StreamTracerNodelet() override {
    if (tracer_) write();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string problem = readConfig(pnh);
    if (!problem.empty()) {
      NODELET_FATAL_STREAM("refusing to start: " << problem);
      throw std::invalid_argument(problem);
    }
    tracer_ = std::make_unique<StreamTracer>("replay", warmup_, settle_);
    trace_sub_ = nh.subscribe("perception_trace", 1000, &StreamTracerNodelet::onTrace, this);
    for (const std::string& topic : taps_) {
      tap_subs_.push_back(nh.subscribe<sensor_msgs::PointCloud2>(
          topic, 10, [this, topic](const sensor_msgs::PointCloud2::ConstPtr& m) { onTap(topic, *m); }));
    }
    timer_ = nh.createWallTimer(ros::WallDuration(write_period_), [this](const ros::WallTimerEvent&) { write(); });
    NODELET_INFO_STREAM("tracing " << trace_sub_.getTopic() << " and " << taps_.size() << " taps into " << report_);
  }

  std::string readConfig(const ros::NodeHandle& pnh) {
    report_ = readString(pnh, "report", "");
    if (report_.empty()) return "parameter " + pnh.resolveName("report") + " (JSON path) must be set";
    pnh.param("warmup", warmup_, warmup_);
    if (!(warmup_ >= 0)) return "parameter " + pnh.resolveName("warmup") + " must be >= 0";
    pnh.param("taps", taps_, taps_);
    std::string problem = readPositive(pnh, "settle", &settle_);
    if (!problem.empty()) return problem;
    return readPositive(pnh, "write_period", &write_period_);
  }

  static int64_t ns(const ros::Time& t) { return static_cast<int64_t>(t.toNSec()); }

  void onTrace(const bag_msgs::StageTrace::ConstPtr& m) {
    StageRecord r{m->stage, ns(m->header.stamp), ns(m->received), ns(m->done),
                  static_cast<int64_t>(m->cpu_seconds * 1e9), m->outcome, {}};
    for (size_t i = 0; i < m->steps.size() && i < m->step_seconds.size(); ++i) {
      r.steps.emplace_back(m->steps[i], static_cast<int64_t>(m->step_seconds[i] * 1e9));
    }
    tracer_->add(r);
  }

  // A tapped topic's stage ends when its message arrives (e.g. the last nodelet of a chain).
  void onTap(const std::string& topic, const sensor_msgs::PointCloud2& m) {
    const int64_t now = ns(ros::Time::now());
    tracer_->add({topic, ns(m.header.stamp), now, now, 0, "published", {}});
  }

  void write() {
    const std::string tmp = report_ + ".tmp";
    {
      std::ofstream out(tmp);
      tracer_->advance(static_cast<int64_t>(ros::Time::now().toNSec()));
      out << tracer_->summary().dump(1) << "\n";
      if (!out) {
        NODELET_ERROR_STREAM_THROTTLE(10.0, "cannot write " << tmp);
        return;
      }
    }
    std::rename(tmp.c_str(), report_.c_str());  // readers never see half a file
  }

  std::string report_;
  double warmup_ = 2.0, write_period_ = 1.0, settle_ = 2.0;
  std::vector<std::string> taps_;
  std::unique_ptr<StreamTracer> tracer_;
  ros::Subscriber trace_sub_;
  std::vector<ros::Subscriber> tap_subs_;
  ros::WallTimer timer_;
};

}  // namespace bag_perception

PLUGINLIB_EXPORT_CLASS(bag_perception::StreamTracerNodelet, nodelet::Nodelet)
