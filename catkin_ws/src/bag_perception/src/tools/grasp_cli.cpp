// grasp_cli: the bag_perception core on a PCD file, no ROS master. Prints one JSON object.
//   grasp_cli --strategy normal_error|z_error|ascc|yolo_box|seal_aware [--box x1,y1,x2,y2]
//             [--set name=value ...] [--candidates] [--save-bag BAG.pcd]
//             [--fusion-method median|mean] CLOUD.pcd [MORE.pcd ...]
// Several clouds (frames of one static view) are fused per pixel before preprocessing.
#include <cstdio>
#include <iostream>
#include <new>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/io/pcd_io.h>

#include "bag_perception/box_grasp.h"
#include "bag_perception/fusion.h"
#include "bag_perception/grasp.h"
#include "bag_perception/parameters.h"
#include "bag_perception/pcd_guard.h"
#include "bag_perception/preprocess.h"
#include "bag_perception/report.h"
#include "bag_perception/stage_timer.h"

namespace bp = bag_perception;

namespace {

struct Options {
  std::string pcd_path;
  std::vector<std::string> more_paths;  // further frames for depth fusion
  std::string fusion_method = "median";
  std::string strategy = "normal_error";
  bool has_box = false;
  bp::PixelBox box;
  bool all_candidates = false;
  std::string save_bag_path;
  std::vector<std::pair<std::string, double>> overrides;
};

int usage(const std::string& problem) {
  std::cerr << "grasp_cli: " << problem << "\n"
            << "usage: grasp_cli --strategy normal_error|z_error|ascc|yolo_box|seal_aware "
               "[--box x1,y1,x2,y2] [--set name=value ...] [--candidates] [--save-bag BAG.pcd] "
               "[--fusion-method median|mean] CLOUD.pcd [MORE.pcd ...]\n"
            << "parameters for --set:";
  for (const auto* list : {&bp::preprocessParameters(), &bp::graspParameters()}) {
    for (const auto& p : *list) std::cerr << "\n  " << p.name << ": " << p.description;
  }
  std::cerr << std::endl;
  return 2;
}

bool parseBox(const std::string& text, bp::PixelBox* box) {
  char c1, c2, c3;
  std::istringstream in(text);
  return static_cast<bool>(in >> box->xmin >> c1 >> box->ymin >> c2 >> box->xmax >> c3 >> box->ymax) &&
         c1 == ',' && c2 == ',' && c3 == ',' && in.peek() == EOF;
}

bool parseArgs(int argc, char** argv, Options* opt, std::string* problem) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--strategy" && has_value) {
      opt->strategy = argv[++i];
    } else if (arg == "--box" && has_value) {
      opt->has_box = parseBox(argv[++i], &opt->box);
      if (!opt->has_box) return *problem = "--box wants x1,y1,x2,y2 (integers)", false;
    } else if (arg == "--set" && has_value) {
      const std::string kv = argv[++i];
      const auto eq = kv.find('=');
      if (eq == std::string::npos) return *problem = "--set wants name=value", false;
      try {
        opt->overrides.emplace_back(kv.substr(0, eq), std::stod(kv.substr(eq + 1)));
      } catch (const std::exception&) {
        return *problem = "--set " + kv + ": value is not a number", false;
      }
    } else if (arg == "--save-bag" && has_value) {
      opt->save_bag_path = argv[++i];
    } else if (arg == "--fusion-method" && has_value) {
      opt->fusion_method = argv[++i];
    } else if (arg == "--candidates") {
      opt->all_candidates = true;
    } else if (!arg.empty() && arg[0] != '-' && opt->pcd_path.empty()) {
      opt->pcd_path = arg;
    } else if (!arg.empty() && arg[0] != '-') {
      opt->more_paths.push_back(arg);
    } else {
      return *problem = "unexpected argument '" + arg + "'", false;
    }
  }
  if (opt->pcd_path.empty()) return *problem = "no CLOUD.pcd given", false;
  return true;
}

// A file refused before or by PCL's reader; cause names why (pcd_guard.h).
struct InputFileError : std::runtime_error {
  InputFileError(std::string cause_name, const std::string& message)
      : std::runtime_error(message), cause(std::move(cause_name)) {}
  std::string cause;
};

// The header is checked first, so PCL never allocates more than the file can hold.
bp::Cloud::Ptr loadCloud(const std::string& path) {
  const bp::PcdCheck check = bp::checkPcdFile(path);
  if (!check.ok()) throw InputFileError(check.cause, check.message);
  bp::Cloud::Ptr cloud(new bp::Cloud);
  if (pcl::io::loadPCDFile(path, *cloud) != 0) throw InputFileError("unreadable_pcd", "PCL cannot read " + path);
  return cloud;
}

nlohmann::json run(const Options& opt, const bp::PipelineConfig& config) {
  const bp::Strategy strategy = config.grasp.strategy;
  bp::Cloud::Ptr cloud = loadCloud(opt.pcd_path);
  nlohmann::json out;
  out["cloud"] = {{"path", opt.pcd_path}, {"width", cloud->width}, {"height", cloud->height}};
  if (!opt.more_paths.empty()) {
    std::vector<bp::Cloud::ConstPtr> frames{cloud};
    for (const auto& path : opt.more_paths) frames.push_back(loadCloud(path));
    bp::FusionConfig fusion = config.fusion;
    fusion.frames = static_cast<int>(frames.size());
    if (fusion.min_valid > fusion.frames) fusion.min_valid = fusion.frames;
    cloud = bp::fuseFrames(frames, fusion);
    out["fused_frames"] = frames.size();
  }
  out["strategy"] = bp::toString(strategy);
  std::vector<bp::GraspCandidate> candidates;
  bp::StageTimings timings;
  if (strategy == bp::Strategy::kYoloBox) {
    bp::StageTimer timer(&timings);
    const bp::BoxGraspResult r = bp::boxCentreGrasp(*cloud, opt.box, config.grasp.box);
    timer.mark("box_centre");
    candidates.push_back(r.candidate);
    out["pixel"] = {r.pixel_u, r.pixel_v};
    out["table"] = nullptr;
  } else {
    const bp::PreprocessResult pre = bp::preprocess(*cloud, config.preprocess);
    // seal_aware takes the detector box when one is given (--box).
    bp::BoxPrior prior;
    const bool use_box = strategy == bp::Strategy::kSealAware && opt.has_box;
    if (use_box) prior = bp::makeBoxPrior(*cloud, opt.box);
    const bp::GraspResult grasp =
        bp::computeCloudGrasps(pre.bag_cloud, pre.table, config.grasp, use_box ? &prior : nullptr);
    candidates = grasp.candidates;
    if (strategy == bp::Strategy::kSealAware) {
      out["seal_aware"] = nlohmann::json::array();
      for (const auto& t : grasp.seal_terms) out["seal_aware"].push_back(bp::toJson(t));
      out["grasp_terms"] = bp::toJson(grasp.seal_terms.front());
      const Eigen::Vector3f& com = grasp.seal_centre_of_mass;
      if (!opt.save_bag_path.empty()) {
        pcl::io::savePCDFileBinary(opt.save_bag_path + ".seal_body.pcd", *grasp.seal_body_cloud);
      }
      out["seal_info"] = {{"support_removed", grasp.seal_support_removed},
                          {"body_points", grasp.seal_body_cloud->size()},
                          {"evaluated", grasp.seal_evaluated},
                          {"centre_of_mass", {com.x(), com.y(), com.z()}}};
    }
    timings = pre.timings;
    timings.insert(timings.end(), grasp.timings.begin(), grasp.timings.end());
    out["table"] = bp::toJson(pre.table);
    if (!opt.save_bag_path.empty()) pcl::io::savePCDFileBinary(opt.save_bag_path, *pre.bag_cloud);
    out["counts"] = {{"valid", pre.valid_points}, {"above_table", pre.above_table_points},
                     {"voxels", pre.voxel_points}, {"kept", pre.kept_points},
                     {"clusters", pre.clusters}, {"bag", pre.bag_cloud->size()}};
  }
  out["grasp"] = bp::toJson(candidates.front());
  if (opt.all_candidates) {
    out["candidates"] = nlohmann::json::array();
    for (const auto& c : candidates) out["candidates"].push_back(bp::toJson(c));
  }
  out["timings_ms"] = bp::toJson(timings);
  return out;
}

// Every failure is one JSON object on stdout and exit code 1.
int printError(const std::string& cause, const std::string& message) {
  // A message may quote bytes of a corrupt file: invalid UTF-8 is replaced, not thrown on.
  std::cout << nlohmann::json{{"error", cause}, {"message", message}}.dump(2, ' ', false,
                                                                          nlohmann::json::error_handler_t::replace)
            << std::endl;
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  std::string problem;
  if (!parseArgs(argc, argv, &opt, &problem)) return usage(problem);
  bp::Strategy strategy;
  if (!bp::parseStrategy(opt.strategy, &strategy)) return usage("unknown strategy '" + opt.strategy + "'");
  bp::FusionMethod fusion_method;
  if (!bp::parseFusionMethod(opt.fusion_method, &fusion_method)) return usage("--fusion-method wants median | mean");
  if (strategy == bp::Strategy::kYoloBox && !opt.has_box) return usage("yolo_box needs --box");
  bp::PipelineConfig config;
  config.grasp.strategy = strategy;
  config.fusion.method = fusion_method;
  for (const auto& kv : opt.overrides) {
    const std::string err = bp::setParameter(&config, kv.first, kv.second);
    if (!err.empty()) return usage(err);
  }
  std::string invalid = bp::validate(config.preprocess);
  if (invalid.empty()) invalid = bp::validate(config.grasp);
  if (!invalid.empty()) return usage(invalid);
  try {
    std::cout << run(opt, config).dump(2) << std::endl;
  } catch (const bp::PerceptionError& e) {
    return printError(bp::toString(e.code()), e.what());
  } catch (const InputFileError& e) {
    return printError(e.cause, e.what());
  } catch (const std::bad_alloc&) {
    return printError("out_of_memory", "not enough memory for this cloud");
  } catch (const std::exception& e) {
    return printError("internal_error", e.what());
  } catch (...) {
    return printError("internal_error", "unknown exception");
  }
  return 0;
}
