// conversion_bench: median time of turning one PointCloud2 (read from a PCD, as CloudReplay
// publishes it) into the core's cloud, side by side in one run: pcl::fromROSMsg (the old
// path), toCloud (reads x/y/z from the buffer) and toCloudRegion of a 110x110 box window
// (what yolo_box converts), and toCloud into a reused buffer (Preprocess). Prints JSON.
//   conversion_bench [--repeat N] CLOUD.pcd
#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl_conversions/pcl_conversions.h>

#include "bag_perception/ros/conversions.h"

namespace bp = bag_perception;

namespace {
template <class F>
double medianMs(int repeat, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  int repeat = 31;
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repeat" && i + 1 < argc) repeat = std::max(1, std::stoi(argv[++i]));
    else path = arg;
  }
  pcl::PCLPointCloud2 pc;
  if (path.empty() || pcl::io::loadPCDFile(path, pc) != 0) {
    std::cerr << "usage: conversion_bench [--repeat N] CLOUD.pcd" << std::endl;
    return 2;
  }
  sensor_msgs::PointCloud2 msg;
  pcl_conversions::moveFromPCL(pc, msg);
  const int cx = static_cast<int>(msg.width) / 2, cy = static_cast<int>(msg.height) / 2;
  const bp::PixelBox region{cx - 55, cy - 55, cx + 54, cy + 54};
  size_t sink = 0;
  // The three alternate within each repeat, so each sees the same machine state.
  std::vector<double> from_ros, direct, reused, window;
  bp::Cloud::Ptr buffer;
  for (int i = 0; i < repeat; ++i) {
    from_ros.push_back(medianMs(1, [&] {
      bp::Cloud c;
      pcl::fromROSMsg(msg, c);
      sink += c.size();
    }));
    direct.push_back(medianMs(1, [&] { sink += bp::toCloud(msg)->size(); }));
    reused.push_back(medianMs(1, [&] { sink += bp::toCloud(msg, &buffer)->size(); }));
    window.push_back(medianMs(1, [&] { sink += bp::toCloudRegion(msg, region)->size(); }));
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const nlohmann::json out = {{"cloud", path},
                              {"points", msg.width * msg.height},
                              {"point_step", msg.point_step},
                              {"fromROSMsg_ms", median(from_ros)},
                              {"toCloud_ms", median(direct)},
                              {"toCloud_reused_buffer_ms", median(reused)},
                              {"toCloudRegion_110x110_ms", median(window)},
                              {"repeat", repeat},
                              {"sink", sink}};
  std::cout << out.dump(1) << std::endl;
  return 0;
}
