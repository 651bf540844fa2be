#include "bag_perception/parameters.h"

#include <cmath>
#include <functional>
#include <map>

namespace bag_perception {

namespace {

struct Accessor {
  std::function<double&(PipelineConfig&)> dbl;
  std::function<int&(PipelineConfig&)> integer;
};

const std::map<std::string, Accessor>& accessors() {
  static const std::map<std::string, Accessor> table = {
      {"plane_distance_threshold", {[](PipelineConfig& c) -> double& { return c.preprocess.plane_distance_threshold; }, nullptr}},
      {"plane_max_iterations", {nullptr, [](PipelineConfig& c) -> int& { return c.preprocess.plane_max_iterations; }}},
      {"plane_fit_stride", {nullptr, [](PipelineConfig& c) -> int& { return c.preprocess.plane_fit_stride; }}},
      {"min_plane_inlier_fraction", {[](PipelineConfig& c) -> double& { return c.preprocess.min_plane_inlier_fraction; }, nullptr}},
      {"voxel_leaf_size", {[](PipelineConfig& c) -> double& { return c.preprocess.voxel_leaf_size; }, nullptr}},
      {"keep_nearest_fraction", {[](PipelineConfig& c) -> double& { return c.preprocess.keep_nearest_fraction; }, nullptr}},
      {"cluster_tolerance", {[](PipelineConfig& c) -> double& { return c.preprocess.cluster_tolerance; }, nullptr}},
      {"min_cluster_size", {nullptr, [](PipelineConfig& c) -> int& { return c.preprocess.min_cluster_size; }}},
      {"max_cluster_size", {nullptr, [](PipelineConfig& c) -> int& { return c.preprocess.max_cluster_size; }}},
      {"normal_radius", {[](PipelineConfig& c) -> double& { return c.grasp.normals.normal_radius; }, nullptr}},
      {"curvature_neighbours", {nullptr, [](PipelineConfig& c) -> int& { return c.grasp.normals.curvature_neighbours; }}},
      {"query_radius", {[](PipelineConfig& c) -> double& { return c.grasp.scoring.query_radius; }, nullptr}},
      {"min_neighbours", {nullptr, [](PipelineConfig& c) -> int& { return c.grasp.scoring.min_neighbours; }}},
      {"max_candidates", {nullptr, [](PipelineConfig& c) -> int& { return c.grasp.scoring.max_candidates; }}},
      {"box_normal_window_px", {nullptr, [](PipelineConfig& c) -> int& { return c.grasp.box.normal_window_px; }}},
      {"box_min_normal_points", {nullptr, [](PipelineConfig& c) -> int& { return c.grasp.box.min_normal_points; }}},
  };
  return table;
}

}  // namespace

const std::vector<ParameterInfo>& preprocessParameters() {
  static const std::vector<ParameterInfo> params = {
      {"plane_distance_threshold", false, "RANSAC inlier band of the table plane (m)"},
      {"plane_max_iterations", true, "RANSAC iterations"},
      {"plane_fit_stride", true, "RANSAC fits on every n-th valid point; inliers counted on all"},
      {"min_plane_inlier_fraction", false, "fraction of valid points the table plane must hold"},
      {"voxel_leaf_size", false, "voxel grid cube edge (m), paper 0.005"},
      {"keep_nearest_fraction", false, "fraction of above-table voxels kept, nearest the camera first (paper 0.25)"},
      {"cluster_tolerance", false, "Euclidean cluster distance d_th (m), eq. 1"},
      {"min_cluster_size", true, "smallest cluster accepted as the bag (points)"},
      {"max_cluster_size", true, "largest cluster considered (points)"},
  };
  return params;
}

const std::vector<ParameterInfo>& graspParameters() {
  static const std::vector<ParameterInfo> params = {
      {"normal_radius", false, "PCA neighbourhood radius of each normal (m), eq. 2-3"},
      {"curvature_neighbours", true, "k of ASCC's small planes, eq. 10 (paper 10)"},
      {"query_radius", false, "r_q, radius of the scored sphere (m), eq. 7/9/11"},
      {"min_neighbours", true, "k_min of eq. 8: a candidate needs more sphere neighbours than this"},
      {"max_candidates", true, "length of the ranked candidate list"},
      {"box_normal_window_px", true, "yolo_box: half size of the pixel window for the centre normal (px)"},
      {"box_min_normal_points", true, "yolo_box: fewest valid neighbours for a trusted normal"},
  };
  return params;
}

bool getParameter(const PipelineConfig& config, const std::string& name, double* value) {
  const auto it = accessors().find(name);
  if (it == accessors().end()) return false;
  PipelineConfig& mutable_config = const_cast<PipelineConfig&>(config);
  *value = it->second.dbl ? it->second.dbl(mutable_config)
                          : static_cast<double>(it->second.integer(mutable_config));
  return true;
}

std::string setParameter(PipelineConfig* config, const std::string& name, double value) {
  const auto it = accessors().find(name);
  if (it == accessors().end()) return "unknown parameter '" + name + "'";
  if (!std::isfinite(value)) return name + " must be finite";
  if (it->second.dbl) {
    it->second.dbl(*config) = value;
  } else {
    if (value != std::floor(value) || std::abs(value) > 1e9) {
      return name + " must be an integer, got " + std::to_string(value);
    }
    it->second.integer(*config) = static_cast<int>(value);
  }
  // The box normal shares the cloud strategies' normal radius.
  config->grasp.box.normal_radius = config->grasp.normals.normal_radius;
  return "";
}

void setViewpoint(PipelineConfig* config, const Eigen::Vector3f& viewpoint) {
  config->preprocess.viewpoint = viewpoint;
  config->grasp.normals.viewpoint = viewpoint;
  config->grasp.box.viewpoint = viewpoint;
}

}  // namespace bag_perception
