// Streaming support without ROS: the frames of a replay folder, the replay clock and
// per-frame latency statistics. The CloudReplay and StreamTracer nodelets wrap these.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bag_perception {

// One frame of a folder written by bag_sim (`bag_sim.io.write_frame`): NAME.pcd (organized
// cloud), NAME_color.png and, when present, NAME.json (its `camera` block: intrinsics).
struct FrameFiles {
  std::string name;
  std::string cloud;  // NAME.pcd
  std::string color;  // NAME_color.png
  std::string info;   // NAME.json, or "" when there is none
};

// Every frame of `dir` with both the PCD and the colour PNG, sorted by name. Throws
// std::runtime_error naming the folder when it cannot be read or holds no frame.
std::vector<FrameFiles> listFrameFolder(const std::string& dir);

struct Intrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};
// The `camera` block of a bag_sim frame JSON; nullopt when absent or incomplete.
std::optional<Intrinsics> readIntrinsics(const std::string& json_path);

// An 8-bit RGB image (PNG converted on read: grey, palette, alpha all become rgb8).
struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> data;  // row-major, 3 bytes a pixel
};
// Throws std::runtime_error naming the file when it is not a readable PNG.
RgbImage readRgbPng(const std::string& path);

// Fixed-rate ticks at t0 + k / rate (no drift). A tick found late by a whole period or
// more is skipped (not published in a burst) and counted, as a camera drops a frame.
class RateSchedule {
 public:
  explicit RateSchedule(double rate_hz);  // throws std::invalid_argument unless > 0
  void start(double t0);
  // The deadline of the next tick to publish, given the current time; counts skipped ticks.
  double next(double now);
  double period() const { return period_; }
  int64_t skipped() const { return skipped_; }
  int64_t ticks() const { return tick_; }

 private:
  double period_, t0_ = 0;
  int64_t tick_ = 0, skipped_ = 0;
};

// Nearest-rank percentile (q in [0, 100]) of unsorted samples; NaN for none.
double percentile(std::vector<double> samples, double q);

// One stage's report on one frame: the frame's stamp, when the stage received and finished
// it, its thread CPU time, and its outcome ("pose", "published" or a named error cause).
struct StageRecord {
  std::string stage;
  int64_t stamp_ns = 0, received_ns = 0, done_ns = 0, cpu_ns = 0;
  std::string outcome;
  std::vector<std::pair<std::string, int64_t>> steps;  // optional breakdown: name, wall ns
};

// Counts of durations in log-spaced bins (1 % wide, 1 us to 1000 s): percentiles within
// 1 % in constant memory, so a soak of any length does not grow the tracer.
class DurationHistogram {
 public:
  void add(double ms);
  double percentile(double q) const;  // NaN when empty
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : NAN; }
  int64_t count() const { return count_; }

 private:
  std::vector<uint32_t> bins_;
  int64_t count_ = 0;
  double sum_ = 0;
};

// Collects StageRecords against the frames the source (stage `source`) published. A frame
// is settled `settle_s` after it was published: then each stage either reported it
// (answered) or dropped it, and its record is folded into histograms and counts; nothing
// per frame is kept after that. Frames stamped within `warmup_s` of the first published
// one are left out. Reports arriving after their frame settled are counted as late.
class StreamTracer {
 public:
  StreamTracer(std::string source = "replay", double warmup_s = 0.0, double settle_s = 2.0);
  void add(const StageRecord& record);
  // Settles the frames published up to now_ns - settle (a stream's end has no later frame).
  void advance(int64_t now_ns);
  // Per stage: answered, outputs, errors by cause, dropped, late, latency (stamp -> done)
  // p50/p99, queue wait (stamp -> received) and processing (received -> done) p50, CPU ms
  // mean and p50, each step's p50; published and settled frame counts and rates.
  nlohmann::json summary() const;

 private:
  struct Stage {
    std::map<int64_t, StageRecord> pending;  // unsettled frames only, by stamp
    int64_t answered = 0, outputs = 0, late = 0;
    std::map<std::string, int64_t> errors;
    DurationHistogram latency, wait, work, cpu;
    std::map<std::string, DurationHistogram> steps;
  };
  bool inWindow(int64_t stamp_ns) const;
  void settle(int64_t stamp_ns);
  std::string source_;
  int64_t warmup_ns_, settle_ns_;
  std::optional<int64_t> first_published_;
  std::vector<int64_t> unsettled_;  // published, not yet settled (ascending)
  int64_t published_ = 0, settled_ = 0;
  int64_t first_in_window_ = 0, last_published_ = 0;
  std::map<std::string, Stage> stages_;
};

}  // namespace bag_perception
