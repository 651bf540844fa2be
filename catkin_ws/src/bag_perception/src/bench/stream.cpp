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

namespace {
constexpr double kMinMs = 1e-3, kGrowth = 1.01;
constexpr int kBins = 2100;  // 1e-3 * 1.01^2100 ms > 1000 s
double ms(int64_t ns) { return static_cast<double>(ns) * 1e-6; }
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

void DurationHistogram::add(double value_ms) {
  if (bins_.empty()) bins_.assign(kBins, 0);
  const double v = std::max(value_ms, kMinMs);
  const int bin = std::min(kBins - 1, static_cast<int>(std::log(v / kMinMs) / std::log(kGrowth)));
  ++bins_[bin];
  ++count_;
  sum_ += value_ms;
}

double DurationHistogram::percentile(double q) const {
  if (count_ == 0) return NAN;
  // Nearest rank, reported as the geometric centre of its bin (within 0.5 % of the value).
  const auto rank = static_cast<int64_t>(std::clamp(std::ceil(q / 100.0 * count_), 1.0, static_cast<double>(count_)));
  int64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= rank) return kMinMs * std::pow(kGrowth, b + 0.5);
  }
  return NAN;
}

StreamTracer::StreamTracer(std::string source, double warmup_s, double settle_s)
    : source_(std::move(source)),
      warmup_ns_(static_cast<int64_t>(warmup_s * 1e9)),
      settle_ns_(static_cast<int64_t>(settle_s * 1e9)) {}

bool StreamTracer::inWindow(int64_t stamp_ns) const {
  return first_published_ && stamp_ns >= *first_published_ + warmup_ns_;
}

void StreamTracer::add(const StageRecord& r) {
  if (r.stage == source_) {
    if (!first_published_) first_published_ = r.stamp_ns;
    if (!inWindow(r.stamp_ns)) return;
    if (published_++ == 0) first_in_window_ = r.stamp_ns;
    last_published_ = r.stamp_ns;
    unsettled_.push_back(r.stamp_ns);
    advance(r.stamp_ns);
    return;
  }
  if (!inWindow(r.stamp_ns)) return;
  Stage& stage = stages_[r.stage];
  const bool unsettled = std::binary_search(unsettled_.begin(), unsettled_.end(), r.stamp_ns);
  if (unsettled) {
    stage.pending.emplace(r.stamp_ns, r);  // the first report of a frame counts
  } else if (r.stamp_ns <= last_published_) {
    ++stage.late;
  }
}

void StreamTracer::advance(int64_t now_ns) {
  size_t n = 0;
  while (n < unsettled_.size() && unsettled_[n] <= now_ns - settle_ns_) settle(unsettled_[n++]);
  unsettled_.erase(unsettled_.begin(), unsettled_.begin() + static_cast<std::ptrdiff_t>(n));
}

void StreamTracer::settle(int64_t stamp) {
  ++settled_;
  for (auto& entry : stages_) {
    Stage& s = entry.second;
    const auto it = s.pending.find(stamp);
    if (it == s.pending.end()) continue;  // dropped: counted as settled_ - answered
    const StageRecord& r = it->second;
    ++s.answered;
    s.latency.add(ms(r.done_ns - r.stamp_ns));
    s.wait.add(ms(r.received_ns - r.stamp_ns));
    s.work.add(ms(r.done_ns - r.received_ns));
    s.cpu.add(ms(r.cpu_ns));
    for (const auto& [step, step_ns] : r.steps) s.steps[step].add(ms(step_ns));
    if (r.outcome == "pose" || r.outcome == "published") {
      ++s.outputs;
    } else {
      ++s.errors[r.outcome];
    }
    s.pending.erase(it);
  }
}

nlohmann::json StreamTracer::summary() const {
  nlohmann::json out;
  out["published"] = published_;
  const double span_s = published_ > 1 ? ms(last_published_ - first_in_window_) * 1e-3 : 0.0;
  const double rate = span_s > 0 ? (published_ - 1) / span_s : NAN;
  out["published_rate_hz"] = number(rate);
  out["settled"] = settled_;
  out["stages"] = nlohmann::json::object();
  for (const auto& [name, s] : stages_) {
    nlohmann::json& j = out["stages"][name];
    j["answered"] = s.answered;
    j["outputs"] = s.outputs;
    j["errors"] = s.errors;
    j["dropped"] = settled_ - s.answered;
    j["late"] = s.late;
    // Sustained rate: the published rate times the share of settled frames answered.
    j["answered_rate_hz"] = number(settled_ ? rate * s.answered / settled_ : NAN);
    j["latency_ms_p50"] = number(s.latency.percentile(50));
    j["latency_ms_p99"] = number(s.latency.percentile(99));
    j["wait_ms_p50"] = number(s.wait.percentile(50));
    j["work_ms_p50"] = number(s.work.percentile(50));
    j["cpu_ms_mean"] = number(s.cpu.mean());
    j["cpu_ms_p50"] = number(s.cpu.percentile(50));
    j["steps_ms_p50"] = nlohmann::json::object();
    for (const auto& [step, h] : s.steps) j["steps_ms_p50"][step] = number(h.percentile(50));
  }
  return out;
}

}  // namespace bag_perception
