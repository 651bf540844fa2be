// Validation of untrusted input (messages, files) before any of it is read or allocated.
// Plain structs, no ROS: the ROS wrapper copies a message's header fields in, gtests call
// these directly. Every check returns an empty string when the input is usable, otherwise
// what is wrong with it; all size arithmetic is 64-bit so no header value can wrap it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bag_perception/box_grasp.h"
#include "bag_perception/types.h"

namespace bag_perception {

// sensor_msgs/PointField datatypes (INT8 = 1 ... FLOAT64 = 8).
enum PointFieldType : uint8_t {
  kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kFloat32 = 7, kFloat64 = 8
};

// Bytes of one element of a PointField datatype; 0 for an unknown datatype.
uint64_t pointFieldTypeSize(uint8_t datatype);

struct CloudField {
  std::string name;
  uint64_t offset = 0;
  uint8_t datatype = 0;
  uint64_t count = 0;
};

// The header of a sensor_msgs/PointCloud2 and the length of its data.
struct CloudLayout {
  uint64_t width = 0, height = 0, point_step = 0, row_step = 0, data_size = 0;
  bool is_bigendian = false;
  std::vector<CloudField> fields;
};

// Usable when: little-endian; every field's offset + size x count lies within
// point_step (known datatypes only); x, y, z each present exactly once as one FLOAT32;
// row_step >= width x point_step; data holds exactly row_step x height bytes; and the
// point count fits PCL's int indices.
std::string checkCloudLayout(const CloudLayout& layout);

// Table plane a x + b y + c z + d = 0 as it arrives: all four finite and (a, b, c) not
// (near) zero.
std::string checkPlaneCoefficients(const std::array<double, 4>& k);

// The plane with a unit normal (a scaled plane is the same plane). Throws
// kMalformedTable when checkPlaneCoefficients refuses it.
PlaneModel planeFromCoefficients(const std::array<double, 4>& k, int inliers);

// A detector box as it arrives (darknet_ros fields): probability finite in [0, 1],
// xmin <= xmax, ymin <= ymax, every bound within int range (so no cast wraps it).
struct DetectionBox {
  double probability = 0.0;
  int64_t xmin = 0, ymin = 0, xmax = 0, ymax = 0;
};
std::string checkDetectionBox(const DetectionBox& box);

// Call checkDetectionBox first.
PixelBox toPixelBox(const DetectionBox& box);

}  // namespace bag_perception
