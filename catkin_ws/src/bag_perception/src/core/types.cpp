#include "bag_perception/types.h"

namespace bag_perception {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kBadConfig: return "bad_config";
    case ErrorCode::kEmptyInput: return "empty_input";
    case ErrorCode::kNoValidPoints: return "no_valid_points";
    case ErrorCode::kNoPlane: return "no_plane";
    case ErrorCode::kNoCluster: return "no_cluster";
    case ErrorCode::kNoCandidate: return "no_candidate";
    case ErrorCode::kNotOrganized: return "not_organized";
    case ErrorCode::kBoxOutsideImage: return "box_outside_image";
    case ErrorCode::kNoValidPixel: return "no_valid_pixel";
    case ErrorCode::kMalformedCloud: return "malformed_cloud";
    case ErrorCode::kMalformedTable: return "malformed_table";
    case ErrorCode::kMalformedBoxes: return "malformed_boxes";
  }
  return "unknown";
}

}  // namespace bag_perception
