#include "bag_perception/input_checks.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace bag_perception {

namespace {

// PCL indexes points with int: a larger cloud cannot be converted safely.
constexpr uint64_t kMaxPoints = static_cast<uint64_t>(std::numeric_limits<int>::max());
// A normal shorter than this is no direction at all.
constexpr double kMinNormalLength = 1e-9;

std::string checkField(const CloudField& f, uint64_t point_step) {
  const uint64_t size = pointFieldTypeSize(f.datatype);
  std::ostringstream err;
  if (size == 0) {
    err << "field '" << f.name << "' has unknown datatype " << int(f.datatype);
  } else if (f.count > point_step || f.offset > point_step || f.offset + size * f.count > point_step) {
    // offset, count <= point_step < 2^32 keep offset + size * count far from 2^64.
    err << "field '" << f.name << "' at offset " << f.offset << " with " << f.count << " x " << size
        << " bytes exceeds point_step " << point_step;
  }
  return err.str();
}

std::string checkAxis(const CloudLayout& layout, const char* axis) {
  const CloudField* found = nullptr;
  for (const auto& f : layout.fields) {
    if (f.name != axis) continue;
    if (found != nullptr) return std::string("field '") + axis + "' appears more than once";
    found = &f;
  }
  std::ostringstream err;
  if (found == nullptr) {
    err << "PointCloud2 has no '" << axis << "' field";
  } else if (found->datatype != kFloat32 || found->count != 1) {
    err << "field '" << axis << "' must be one FLOAT32, got datatype " << int(found->datatype) << " count "
        << found->count;
  }
  return err.str();
}

std::string checkSizes(const CloudLayout& c) {
  std::ostringstream err;
  // width, point_step < 2^32, so their product cannot wrap 64 bits; nor can row_step x height.
  const uint64_t row_bytes = c.width * c.point_step;
  const uint64_t data_bytes = c.row_step * c.height;
  if (c.row_step < row_bytes) {
    err << "row_step " << c.row_step << " < width*point_step " << row_bytes;
  } else if (c.data_size != data_bytes) {
    err << "data holds " << c.data_size << " bytes, header says row_step*height = " << data_bytes;
  } else if (c.width * c.height > kMaxPoints) {
    err << "width*height " << c.width * c.height << " exceeds " << kMaxPoints << " points";
  }
  return err.str();
}

}  // namespace

uint64_t pointFieldTypeSize(uint8_t datatype) {
  switch (datatype) {
    case kInt8: case kUint8: return 1;
    case kInt16: case kUint16: return 2;
    case kInt32: case kUint32: case kFloat32: return 4;
    case kFloat64: return 8;
  }
  return 0;
}

std::string checkCloudLayout(const CloudLayout& layout) {
  const uint64_t k32 = std::numeric_limits<uint32_t>::max();
  if (layout.width > k32 || layout.height > k32 || layout.point_step > k32 || layout.row_step > k32) {
    return "width, height, point_step and row_step must fit 32 bits";
  }
  if (layout.is_bigendian) return "unsupported: big-endian cloud";
  for (const auto& f : layout.fields) {
    std::string bad = checkField(f, layout.point_step);
    if (!bad.empty()) return bad;
  }
  for (const char* axis : {"x", "y", "z"}) {
    std::string bad = checkAxis(layout, axis);
    if (!bad.empty()) return bad;
  }
  return checkSizes(layout);
}

std::string checkPlaneCoefficients(const std::array<double, 4>& k) {
  for (double v : k) {
    if (!std::isfinite(v)) return "table plane coefficients must be finite (NaN or inf given)";
  }
  if (k[0] == 0.0 && k[1] == 0.0 && k[2] == 0.0 && k[3] == 0.0) return "table plane coefficients are all zero";
  const double norm = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  if (!(norm > kMinNormalLength)) return "table plane normal (a, b, c) is zero";
  if (!std::isfinite(norm) || !std::isfinite(static_cast<float>(k[3] / norm))) {
    return "table plane is out of float range";
  }
  return "";
}

PlaneModel planeFromCoefficients(const std::array<double, 4>& k, int inliers) {
  const std::string bad = checkPlaneCoefficients(k);
  if (!bad.empty()) throw PerceptionError(ErrorCode::kMalformedTable, bad);
  const double norm = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  PlaneModel plane;
  plane.normal = Eigen::Vector3f(k[0] / norm, k[1] / norm, k[2] / norm);
  plane.d = static_cast<float>(k[3] / norm);
  plane.inliers = inliers;
  return plane;
}

std::string checkDetectionBox(const DetectionBox& box) {
  std::ostringstream err;
  const int64_t lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  if (!(box.probability >= 0.0 && box.probability <= 1.0)) {
    err << "box probability must be in [0, 1], got " << box.probability;
  } else if (box.xmin > box.xmax || box.ymin > box.ymax) {
    err << "box [" << box.xmin << "," << box.ymin << "," << box.xmax << "," << box.ymax << "] has min > max";
  } else {
    for (int64_t v : {box.xmin, box.ymin, box.xmax, box.ymax}) {
      if (v < lo || v > hi) {
        err << "box bound " << v << " is outside the int range";
        break;
      }
    }
  }
  return err.str();
}

PixelBox toPixelBox(const DetectionBox& box) {
  return PixelBox{static_cast<int>(box.xmin), static_cast<int>(box.ymin), static_cast<int>(box.xmax),
                  static_cast<int>(box.ymax)};
}

}  // namespace bag_perception
