#include "bag_perception/pcd_guard.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

namespace bag_perception {

namespace {

constexpr uint64_t kMax32 = std::numeric_limits<uint32_t>::max();
constexpr uint64_t kMaxPoints = std::numeric_limits<int>::max();
// LZF's longest back-reference: 3 bytes for 264 output bytes. No valid stream expands more.
constexpr uint64_t kLzfMaxExpansion = 88;

struct PcdHeader {
  std::vector<std::string> fields, types;
  std::vector<uint64_t> sizes, counts;
  uint64_t width = 0, height = 0, points = 0;
  std::string data;
  uint64_t data_offset = 0;
  std::set<std::string> keys;
};

PcdCheck fail(const std::string& cause, const std::string& message) { return PcdCheck{cause, message}; }

// A plain decimal integer in [0, max]: no sign, no spaces, no exponent.
bool parseCount(const std::string& text, uint64_t max, uint64_t* out) {
  if (text.empty()) return false;
  uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    const uint64_t digit = static_cast<uint64_t>(c - '0');
    if (v > (max - digit) / 10) return false;
    v = v * 10 + digit;
  }
  *out = v;
  return true;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string parseCounts(const std::string& key, const std::vector<std::string>& values, uint64_t max,
                        std::vector<uint64_t>* out) {
  for (const auto& v : values) {
    uint64_t n = 0;
    if (!parseCount(v, max, &n)) return key + " values must be integers in [0, " + std::to_string(max) + "], got '" + v + "'";
    out->push_back(n);
  }
  return "";
}

std::string parseScalar(const std::string& key, const std::vector<std::string>& values, uint64_t* out) {
  if (values.size() != 1 || !parseCount(values[0], kMax32, out)) {
    return key + " must be one non-negative integer below 2^32, got '" + (values.empty() ? "" : values[0]) + "'";
  }
  return "";
}

// One header line (key and its values) into the header; a problem text or "".
std::string parseLine(const std::vector<std::string>& w, PcdHeader* h) {
  const std::string& key = w[0];
  const std::vector<std::string> values(w.begin() + 1, w.end());
  static const std::set<std::string> known{"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT",
                                           "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  if (known.count(key) == 0) return "unknown header key '" + key.substr(0, 32) + "'";
  const std::string canonical = key == "COLUMNS" ? "FIELDS" : key;
  if (!h->keys.insert(canonical).second) return "header key " + canonical + " given twice";
  if (canonical == "FIELDS") {
    if (values.empty()) return "FIELDS names no field";
    h->fields = values;
  } else if (key == "SIZE") {
    return parseCounts(key, values, 8, &h->sizes);
  } else if (key == "TYPE") {
    h->types = values;
  } else if (key == "COUNT") {
    return parseCounts(key, values, kMaxPoints, &h->counts);
  } else if (key == "WIDTH") {
    return parseScalar(key, values, &h->width);
  } else if (key == "HEIGHT") {
    return parseScalar(key, values, &h->height);
  } else if (key == "POINTS") {
    return parseScalar(key, values, &h->points);
  } else if (key == "DATA") {
    if (values.size() != 1 || (values[0] != "ascii" && values[0] != "binary" && values[0] != "binary_compressed")) {
      return "DATA must be ascii | binary | binary_compressed";
    }
    h->data = values[0];
  }
  return "";
}

// Parses lines up to and including DATA; `whole_file` says the buffer ends the file.
std::string parseHeader(const std::string& buffer, bool whole_file, PcdHeader* h) {
  size_t pos = 0;
  while (pos < buffer.size()) {
    size_t end = buffer.find('\n', pos);
    if (end == std::string::npos) {
      if (!whole_file) break;
      end = buffer.size();
    }
    const std::vector<std::string> w = words(buffer.substr(pos, end - pos));
    pos = end + 1;
    if (w.empty() || w[0][0] == '#') continue;
    const std::string bad = parseLine(w, h);
    if (!bad.empty()) return bad;
    if (w[0] == "DATA") {
      h->data_offset = std::min<uint64_t>(pos, buffer.size());
      return "";
    }
  }
  return "no DATA line within the first " + std::to_string(kPcdMaxHeaderBytes) + " bytes";
}

std::string checkFieldTable(PcdHeader* h) {
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS"}) {
    if (h->keys.count(key) == 0) return std::string("header has no ") + key + " line";
  }
  if (h->counts.empty()) h->counts.assign(h->fields.size(), 1);
  const size_t n = h->fields.size();
  if (h->sizes.size() != n || h->types.size() != n || h->counts.size() != n) {
    return "FIELDS names " + std::to_string(n) + " fields but SIZE, TYPE or COUNT has another length";
  }
  for (size_t i = 0; i < n; ++i) {
    const std::string& t = h->types[i];
    const uint64_t s = h->sizes[i];
    const bool size_ok = s == 1 || s == 2 || s == 4 || s == 8;
    if (!size_ok || (t != "I" && t != "U" && t != "F") || (t == "F" && s != 4 && s != 8) || h->counts[i] == 0) {
      return "field '" + h->fields[i] + "' has an invalid SIZE/TYPE/COUNT " + std::to_string(s) + " " + t + " " +
             std::to_string(h->counts[i]);
    }
  }
  if (h->points != h->width * h->height) {
    return "POINTS " + std::to_string(h->points) + " != WIDTH x HEIGHT = " + std::to_string(h->width * h->height);
  }
  if (h->points > kMaxPoints) return "POINTS exceeds " + std::to_string(kMaxPoints);
  return "";
}

std::string checkXyz(const PcdHeader& h) {
  for (const char* axis : {"x", "y", "z"}) {
    int seen = 0;
    for (size_t i = 0; i < h.fields.size(); ++i) {
      if (h.fields[i] != axis) continue;
      ++seen;
      if (h.types[i] != "F" || h.sizes[i] != 4 || h.counts[i] != 1) {
        return std::string("field '") + axis + "' must be one FLOAT32 (TYPE F, SIZE 4, COUNT 1)";
      }
    }
    if (seen != 1) return std::string("field '") + axis + "' appears " + std::to_string(seen) + " times, wanted once";
  }
  return "";
}

uint32_t littleEndian32(const std::string& buffer, uint64_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(buffer[at + i]);
  return v;
}

// What the data after the header must hold, against what the file has.
std::string checkDataSize(const PcdHeader& h, const std::string& buffer, uint64_t file_size) {
  uint64_t point_bytes = 0, values = 0;
  for (size_t i = 0; i < h.fields.size(); ++i) {
    point_bytes += h.sizes[i] * h.counts[i];
    values += h.counts[i];
  }
  // points < 2^31 and point_bytes, values < 2^50: the products below fit 128 bits easily.
  using u128 = unsigned __int128;
  const uint64_t available = file_size - h.data_offset;
  const u128 data_bytes = static_cast<u128>(h.points) * point_bytes;
  std::ostringstream err;
  if (static_cast<u128>(h.width) * point_bytes > kMax32) {
    err << "a row of WIDTH " << h.width << " x " << point_bytes << " bytes exceeds 2^32";
  } else if (h.data == "binary" && data_bytes > available) {
    err << "binary data needs " << static_cast<uint64_t>(data_bytes) << " bytes, the file has " << available;
  } else if (h.data == "ascii" && h.points > 0 && static_cast<u128>(h.points) * values * 2 > available + 1) {
    // Each value takes at least one character and one separator.
    err << "ascii data of " << h.points << " points x " << values << " values cannot fit in " << available << " bytes";
  } else if (h.data == "binary_compressed") {
    if (available < 8 || h.data_offset + 8 > buffer.size()) return "binary_compressed data has no size words";
    const uint64_t compressed = littleEndian32(buffer, h.data_offset);
    const uint64_t uncompressed = littleEndian32(buffer, h.data_offset + 4);
    if (compressed > available - 8) {
      err << "compressed size " << compressed << " exceeds the " << available - 8 << " bytes in the file";
    } else if (uncompressed != data_bytes) {
      err << "uncompressed size " << uncompressed << " != POINTS x point bytes = " << static_cast<uint64_t>(data_bytes);
    } else if (uncompressed > compressed * kLzfMaxExpansion) {
      err << "uncompressed size " << uncompressed << " is more than LZF can expand " << compressed << " bytes to";
    }
  }
  return err.str();
}

}  // namespace

PcdCheck checkPcdFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return fail("unreadable_file", path + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) return fail("not_a_regular_file", path + " is not a regular file");
  if (st.st_size == 0) return fail("empty_file", path + " is empty");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("unreadable_file", path + ": cannot open");
  const uint64_t file_size = static_cast<uint64_t>(st.st_size);
  std::string buffer(std::min<uint64_t>(file_size, kPcdMaxHeaderBytes + 8), '\0');
  in.read(&buffer[0], static_cast<std::streamsize>(buffer.size()));
  buffer.resize(static_cast<size_t>(in.gcount()));
  PcdHeader header;
  std::string bad = parseHeader(buffer, buffer.size() == file_size, &header);
  if (bad.empty()) bad = checkFieldTable(&header);
  if (!bad.empty()) return fail("bad_pcd_header", path + ": " + bad);
  bad = checkXyz(header);
  if (!bad.empty()) return fail("bad_pcd_fields", path + ": " + bad);
  bad = checkDataSize(header, buffer, file_size);
  if (!bad.empty()) return fail("pcd_size_mismatch", path + ": " + bad);
  return PcdCheck{};
}

}  // namespace bag_perception
