// Checks a PCD file before PCL reads it. PCL 1.13's PCDReader trusts the header: it
// allocates whatever WIDTH x HEIGHT or a binary_compressed size claims, fills missing
// fields with defaults, and crashes on some headers (WIDTH 65536 HEIGHT 65536). This
// reads only the header (at most kPcdMaxHeaderBytes) and refuses any file whose header
// promises more than the file holds.
#pragma once

#include <cstdint>
#include <string>

namespace bag_perception {

constexpr uint64_t kPcdMaxHeaderBytes = 64 * 1024;

// cause is empty when PCL may read the file; otherwise one of
//   unreadable_file     stat or open failed
//   not_a_regular_file  a directory, device, fifo or socket
//   empty_file
//   bad_pcd_header      no DATA line, an unknown or repeated key, a malformed or negative
//                       number, SIZE/TYPE/COUNT not matching FIELDS, POINTS != WIDTH x HEIGHT
//   bad_pcd_fields      x, y, z not each present exactly once as FLOAT32 (F 4, COUNT 1)
//   pcd_size_mismatch   the data the header describes does not fit in the file
struct PcdCheck {
  std::string cause;
  std::string message;
  bool ok() const { return cause.empty(); }
};

PcdCheck checkPcdFile(const std::string& path);

}  // namespace bag_perception
