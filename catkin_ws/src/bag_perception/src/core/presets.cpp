#include "bag_perception/presets.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <yaml-cpp/yaml.h>

namespace bag_perception {

namespace {

namespace fs = std::filesystem;

// One key of a preset onto config; "" or why not.
std::string applyKey(const std::string& key, const YAML::Node& value, PipelineConfig* config) {
  if (!value.IsScalar()) return key + " must be a single value";
  const std::string text = value.Scalar();
  if (key == "strategy") {
    return parseStrategy(text, &config->grasp.strategy)
               ? ""
               : "strategy must be normal_error | z_error | ascc | yolo_box | seal_aware, got '" + text + "'";
  }
  if (key == "fusion_method") {
    return parseFusionMethod(text, &config->fusion.method) ? "" : "fusion_method must be median | mean, got '" + text + "'";
  }
  double number = 0.0;
  if (!getParameter(*config, key, &number)) return "unknown key '" + key + "'";
  if (!YAML::convert<double>::decode(value, number)) return key + " must be a number, got '" + text + "'";
  return setParameter(config, key, number);
}

}  // namespace

std::string defaultPresetDirectory() { return BAG_PERCEPTION_PRESET_DIR; }

std::string resolvePreset(const std::string& name_or_path, const std::string& directory) {
  const bool is_name = name_or_path.find('/') == std::string::npos &&
                       fs::path(name_or_path).extension() != ".yaml";
  return is_name ? (fs::path(directory) / (name_or_path + ".yaml")).string() : name_or_path;
}

std::vector<std::string> listPresets(const std::string& directory) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(directory, error)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string applyPresetText(const std::string& yaml, const std::string& source, PipelineConfig* config) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    return "preset " + source + ": not YAML (" + e.what() + ")";
  }
  if (root.IsNull()) return "";
  if (!root.IsMap()) return "preset " + source + ": must be a mapping of parameter names to values";
  for (const auto& item : root) {
    const std::string key = item.first.as<std::string>();
    const std::string problem = applyKey(key, item.second, config);
    if (!problem.empty()) return "preset " + source + ": " + problem;
  }
  return "";
}

std::string applyPresetFile(const std::string& path, PipelineConfig* config) {
  std::ifstream in(path);
  if (!in) return "preset " + path + ": cannot be read";
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return applyPresetText(text, path, config);
}

}  // namespace bag_perception
