// Test fixtures: organized clouds ray-cast from a pinhole camera at the origin (optical
// frame: z forward, y down) onto a table plane and boxes, with exact known geometry.
#pragma once

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "bag_perception/types.h"

namespace bag_perception {
namespace testing {

struct Box {
  Eigen::Vector3f centre;
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  // columns: box axes in camera frame
  Eigen::Vector3f half_extents;
};

struct Scene {
  // Table plane through table_point with normal table_normal (toward the camera).
  Eigen::Vector3f table_point{0.0f, 0.0f, 0.8f};
  Eigen::Vector3f table_normal{0.0f, 0.0f, -1.0f};
  float table_half_size = 0.6f;  // square table around table_point; beyond it: nothing
  std::vector<Box> boxes;
  int width = 640, height = 480;
  float fx = 525.0f, fy = 525.0f;
  float noise_sigma = 0.0f;  // metres, along the ray
};

inline float rayPlane(const Eigen::Vector3f& d, const Eigen::Vector3f& p0, const Eigen::Vector3f& n) {
  const float denom = n.dot(d);
  if (std::abs(denom) < 1e-9f) return std::numeric_limits<float>::infinity();
  const float t = n.dot(p0) / denom;
  return t > 0 ? t : std::numeric_limits<float>::infinity();
}

// Slab test in the box frame; returns the entry distance or infinity.
inline float rayBox(const Eigen::Vector3f& d, const Box& box) {
  const Eigen::Vector3f o = box.rotation.transpose() * (-box.centre);
  const Eigen::Vector3f dir = box.rotation.transpose() * d;
  float t_near = -std::numeric_limits<float>::infinity(), t_far = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dir[i]) < 1e-12f) {
      if (std::abs(o[i]) > box.half_extents[i]) return std::numeric_limits<float>::infinity();
      continue;
    }
    float t1 = (-box.half_extents[i] - o[i]) / dir[i], t2 = (box.half_extents[i] - o[i]) / dir[i];
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
  }
  return (t_near <= t_far && t_near > 0) ? t_near : std::numeric_limits<float>::infinity();
}

inline Cloud::Ptr render(const Scene& scene, unsigned seed = 1) {
  Cloud::Ptr cloud(new Cloud(scene.width, scene.height));
  cloud->is_dense = false;
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  const Eigen::Vector3f n = scene.table_normal.normalized();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < scene.height; ++v) {
    for (int u = 0; u < scene.width; ++u) {
      const Eigen::Vector3f d((u - 0.5f * scene.width) / scene.fx, (v - 0.5f * scene.height) / scene.fy, 1.0f);
      float t = rayPlane(d, scene.table_point, n);
      if (std::isfinite(t)) {
        const Eigen::Vector3f hit = t * d - scene.table_point;
        if ((hit - n * n.dot(hit)).cwiseAbs().maxCoeff() > scene.table_half_size) t = std::numeric_limits<float>::infinity();
      }
      for (const auto& box : scene.boxes) t = std::min(t, rayBox(d, box));
      Point& p = cloud->at(u, v);
      if (!std::isfinite(t)) {
        p.x = p.y = p.z = nan;
        continue;
      }
      if (scene.noise_sigma > 0) t += scene.noise_sigma * noise(rng) / d.norm();
      p.getVector3fMap() = t * d;
    }
  }
  return cloud;
}

// A box resting on the table: bottom face on the plane, rotated by yaw about its normal.
inline Box boxOnTable(const Scene& scene, const Eigen::Vector2f& offset, const Eigen::Vector3f& size, float yaw) {
  const Eigen::Vector3f n = scene.table_normal.normalized();
  Eigen::Vector3f a = n.unitOrthogonal();
  Eigen::Vector3f b = n.cross(a);
  Box box;
  const Eigen::Vector3f ax = std::cos(yaw) * a + std::sin(yaw) * b;
  const Eigen::Vector3f ay = n.cross(ax);
  box.rotation.col(0) = ax;
  box.rotation.col(1) = ay;
  box.rotation.col(2) = n;
  box.half_extents = 0.5f * size;
  box.centre = scene.table_point + offset.x() * a + offset.y() * b + 0.5f * size.z() * n;
  return box;
}

// The plane tilted by `tilt` radians about the camera x-axis, facing the camera.
inline Eigen::Vector3f tiltedNormal(float tilt) {
  return Eigen::Vector3f(0.0f, std::sin(tilt), -std::cos(tilt));
}

}  // namespace testing
}  // namespace bag_perception
