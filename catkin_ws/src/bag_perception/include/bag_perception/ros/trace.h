// A stage's trace of one frame (bag_msgs/StageTrace on `perception_trace`), for the
// StreamTracer. Constructed when a callback starts; finish() publishes it.
#pragma once

#include <ctime>
#include <string>

#include <bag_msgs/StageTrace.h>
#include <ros/publisher.h>
#include <ros/time.h>

#include "bag_perception/types.h"

namespace bag_perception {

class FrameTrace {
 public:
  FrameTrace(const ros::Publisher& pub, const std::string& stage) : pub_(pub), last_(ros::WallTime::now()) {
    msg_.reset(new bag_msgs::StageTrace);
    msg_->stage = stage;
    msg_->received = ros::Time::now();
    cpu0_ = threadCpuSeconds();
  }
  // Closes the step that ran since the previous mark (or the start).
  void step(const char* name) {
    const ros::WallTime now = ros::WallTime::now();
    msg_->steps.emplace_back(name);
    msg_->step_seconds.push_back((now - last_).toSec());
    last_ = now;
  }
  // The core's own stage times inside the step just closed, as `core.<stage>` entries (the
  // names pipeline_bench reports), so a stream's stages compare with the core's.
  void coreStages(const StageTimings& timings) {
    for (const auto& [stage, ms] : timings) {
      msg_->steps.push_back("core." + stage);
      msg_->step_seconds.push_back(ms / 1000.0);
    }
  }
  void finish(const std_msgs::Header& frame_header, const std::string& outcome) {
    if (done_) return;
    done_ = true;
    msg_->header = frame_header;
    msg_->done = ros::Time::now();
    msg_->cpu_seconds = threadCpuSeconds() - cpu0_;
    msg_->outcome = outcome;
    if (pub_) pub_.publish(msg_);
  }

  static double threadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }

 private:
  ros::Publisher pub_;
  bag_msgs::StageTracePtr msg_;
  ros::WallTime last_;
  double cpu0_ = 0;
  bool done_ = false;
};

}  // namespace bag_perception
