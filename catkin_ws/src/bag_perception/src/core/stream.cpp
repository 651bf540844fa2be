#include "bag_perception/stream.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <png.h>

namespace bag_perception {

namespace fs = std::filesystem;

std::vector<FrameFiles> listFrameFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error("frame folder " + dir + " is not a readable directory");
  std::vector<FrameFiles> frames;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path p = entry.path();
    if (p.extension() != ".pcd" || !entry.is_regular_file()) continue;
    const std::string stem = (p.parent_path() / p.stem()).string();
    FrameFiles f{p.stem().string(), p.string(), stem + "_color.png", stem + ".json"};
    std::error_code missing;  // absence is an answer here, not an error of the listing
    if (!fs::is_regular_file(f.color, missing)) continue;  // a cloud without its image is not a frame
    if (!fs::is_regular_file(f.info, missing)) f.info.clear();
    frames.push_back(f);
  }
  if (ec) throw std::runtime_error("frame folder " + dir + ": " + ec.message());
  if (frames.empty()) throw std::runtime_error("frame folder " + dir + " holds no NAME.pcd with NAME_color.png");
  std::sort(frames.begin(), frames.end(), [](const FrameFiles& a, const FrameFiles& b) { return a.name < b.name; });
  return frames;
}

std::optional<Intrinsics> readIntrinsics(const std::string& json_path) {
  std::ifstream in(json_path);
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("camera")) return std::nullopt;
  const auto& c = j["camera"];
  for (const char* k : {"width", "height", "fx", "fy", "cx", "cy"}) {
    if (!c.contains(k) || !c[k].is_number()) return std::nullopt;
  }
  return Intrinsics{c["width"].get<int>(), c["height"].get<int>(), c["fx"].get<double>(),
                    c["fy"].get<double>(), c["cx"].get<double>(), c["cy"].get<double>()};
}

RgbImage readRgbPng(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) {
    throw std::runtime_error("cannot read PNG " + path + ": " + img.message);
  }
  img.format = PNG_FORMAT_RGB;
  RgbImage out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.data.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.data.data(), 0, nullptr)) {
    png_image_free(&img);
    throw std::runtime_error("cannot decode PNG " + path + ": " + img.message);
  }
  return out;
}

RateSchedule::RateSchedule(double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("rate must be a positive number of Hz");
  period_ = 1.0 / rate_hz;
}

void RateSchedule::start(double t0) {
  t0_ = t0;
  tick_ = 0;
  skipped_ = 0;
}

double RateSchedule::next(double now) {
  double deadline = t0_ + period_ * static_cast<double>(tick_);
  if (now - deadline >= period_) {
    // Late by whole periods: those ticks are gone; publish at the latest one that is due.
    const auto behind = static_cast<int64_t>(std::floor((now - deadline) / period_));
    skipped_ += behind;
    tick_ += behind;
    deadline = t0_ + period_ * static_cast<double>(tick_);
  }
  ++tick_;
  return deadline;
}

double percentile(std::vector<double> samples, double q) {
  if (samples.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(samples.begin(), samples.end());
  const double rank = std::ceil(q / 100.0 * static_cast<double>(samples.size()));
  const auto i = static_cast<size_t>(std::clamp(rank, 1.0, static_cast<double>(samples.size())));
  return samples[i - 1];
}

StreamTracer::StreamTracer(std::string source, double warmup_s)
    : source_(std::move(source)), warmup_ns_(static_cast<int64_t>(warmup_s * 1e9)) {}

bool StreamTracer::inWindow(int64_t stamp_ns) const {
  return first_published_ && stamp_ns >= *first_published_ + warmup_ns_;
}

void StreamTracer::add(const StageRecord& r) {
  if (r.stage == source_) {
    if (!first_published_) first_published_ = r.stamp_ns;
    if (inWindow(r.stamp_ns)) published_.push_back(r.stamp_ns);
    return;
  }
  if (!inWindow(r.stamp_ns)) return;
  stages_[r.stage].frames.emplace(r.stamp_ns, r);
}

namespace {
double ms(int64_t ns) { return static_cast<double>(ns) * 1e-6; }
double mean(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json StreamTracer::summary(int64_t settle_ns) const {
  nlohmann::json out;
  const int64_t last = published_.empty() ? 0 : published_.back();
  std::vector<int64_t> settled;  // published frames old enough to have been answered
  for (int64_t s : published_) {
    if (s <= last - settle_ns) settled.push_back(s);
  }
  out["published"] = published_.size();
  const double span_s = published_.size() > 1 ? ms(published_.back() - published_.front()) * 1e-3 : 0.0;
  out["published_rate_hz"] = number(span_s > 0 ? (published_.size() - 1) / span_s : NAN);
  out["settled"] = settled.size();
  for (const auto& [name, stage] : stages_) {
    std::vector<double> latency, wait, work, cpu;
    std::map<std::string, std::vector<double>> steps;
    nlohmann::json errors = nlohmann::json::object();
    int64_t poses = 0, answered = 0;
    for (int64_t s : settled) {
      const auto it = stage.frames.find(s);
      if (it == stage.frames.end()) continue;
      const StageRecord& r = it->second;
      ++answered;
      latency.push_back(ms(r.done_ns - r.stamp_ns));
      wait.push_back(ms(r.received_ns - r.stamp_ns));
      work.push_back(ms(r.done_ns - r.received_ns));
      cpu.push_back(ms(r.cpu_ns));
      for (const auto& [step, step_ns] : r.steps) steps[step].push_back(ms(step_ns));
      if (r.outcome == "pose" || r.outcome == "published") {
        ++poses;
      } else {
        errors[r.outcome] = errors.value(r.outcome, 0) + 1;
      }
    }
    nlohmann::json& j = out["stages"][name];
    j["answered"] = answered;
    j["outputs"] = poses;
    j["errors"] = errors;
    j["dropped"] = static_cast<int64_t>(settled.size()) - answered;
    // Sustained rate: the published rate times the share of frames this stage answered.
    const double share = settled.empty() ? NAN : static_cast<double>(answered) / settled.size();
    j["answered_rate_hz"] = number(span_s > 0 ? share * (published_.size() - 1) / span_s : NAN);
    j["latency_ms_p50"] = number(percentile(latency, 50));
    j["latency_ms_p99"] = number(percentile(latency, 99));
    j["wait_ms_p50"] = number(percentile(wait, 50));
    j["work_ms_p50"] = number(percentile(work, 50));
    j["cpu_ms_mean"] = number(mean(cpu));
    j["cpu_ms_p50"] = number(percentile(cpu, 50));
    j["steps_ms_p50"] = nlohmann::json::object();
    for (const auto& [step, values] : steps) j["steps_ms_p50"][step] = number(percentile(values, 50));
  }
  return out;
}

}  // namespace bag_perception
