#include "bag_perception/ros/ros_parameters.h"

#include <cmath>

#include <ros/package.h>

#include "bag_perception/presets.h"

namespace bag_perception {

namespace {

// XmlRpc ints and doubles both count as numbers; anything else is an error.
bool readNumber(const ros::NodeHandle& nh, const std::string& name, double* value, std::string* error) {
  XmlRpc::XmlRpcValue raw;
  if (!nh.getParam(name, raw)) return false;
  if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *value = static_cast<int>(raw);
  } else if (raw.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *value = static_cast<double>(raw);
  } else {
    *error = "parameter " + nh.resolveName(name) + " must be a number";
  }
  return true;
}

}  // namespace

std::string presetDirectory() { return methodsDirectory(ros::package::getPath("bag_perception") + "/config"); }

std::string readParameters(const ros::NodeHandle& nh, const std::vector<ParameterInfo>& list,
                           PipelineConfig* config) {
  std::string preset;
  std::string problem = readOptionalString(nh, "preset", &preset);
  if (!problem.empty()) return problem;
  if (!preset.empty()) {
    problem = applyPresetFile(resolvePreset(preset, presetDirectory()), config);
    if (!problem.empty()) return "parameter " + nh.resolveName("preset") + ": " + problem;
  }
  for (const auto& info : list) {
    double value = 0.0;
    std::string error;
    if (!readNumber(nh, info.name, &value, &error)) continue;
    if (!error.empty()) return error;
    error = setParameter(config, info.name, value);
    if (!error.empty()) return "parameter " + nh.resolveName(info.name) + ": " + error;
  }
  const std::string invalid = validate(*config);
  return invalid.empty() ? "" : "parameter " + invalid;
}

std::string readOptionalString(const ros::NodeHandle& nh, const std::string& name, std::string* value) {
  std::string text;
  const std::string problem = readOptional(nh, name, &text, "a non-empty string");
  if (!problem.empty() || !nh.hasParam(name)) return problem;
  if (text.empty()) return "parameter " + nh.resolveName(name) + " must be a non-empty string";
  *value = text;
  return "";
}

std::string readString(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback) {
  std::string value;
  nh.param<std::string>(name, value, fallback);
  return value;
}

std::string readPositive(const ros::NodeHandle& nh, const std::string& name, double* value) {
  std::string error;
  double v = *value;
  readNumber(nh, name, &v, &error);
  if (!error.empty()) return error;
  if (!(v > 0.0) || !std::isfinite(v)) {
    return "parameter " + nh.resolveName(name) + " must be > 0, got " + std::to_string(v);
  }
  *value = v;
  return "";
}

}  // namespace bag_perception
