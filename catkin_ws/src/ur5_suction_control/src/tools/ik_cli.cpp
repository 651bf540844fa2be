// ik_cli: JSON lines in, JSON lines out, so the kinematics can be checked from outside.
//   in : {"xyz": [x, y, z], "quat_xyzw": [qx, qy, qz, qw]}   (TCP pose in base_link)
//        optional "current": [6 joints] (default: the config's home joints)
//   out: {"ok": true, "joints": [...], "position_error": m, "orientation_error": rad}
//        {"ok": false, "cause": "unreachable" | "invalid_input", "detail": "..."}
// Options: --urdf PATH  --config PATH  --tip FRAME (default from config: suction_cup)
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include "ur5_suction_control/pick_sequence.h"

using namespace ur5sc;

static bool parseArray(const std::string& line, const std::string& key, std::vector<double>& out) {
  const size_t k = line.find("\"" + key + "\"");
  if (k == std::string::npos) return false;
  const size_t b = line.find('[', k), e = line.find(']', k);
  if (b == std::string::npos || e == std::string::npos || e < b) return false;
  out.clear();
  std::string body = line.substr(b + 1, e - b - 1);
  size_t pos = 0;
  while (pos < body.size()) {
    while (pos < body.size() && (body[pos] == ' ' || body[pos] == ',' || body[pos] == '\t')) ++pos;
    if (pos >= body.size()) break;
    char* end = nullptr;
    const double v = std::strtod(body.c_str() + pos, &end);
    if (end == body.c_str() + pos) return false;
    out.push_back(v);
    pos = end - body.c_str();
  }
  return true;
}

static std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return o;
}

int main(int argc, char** argv) {
  std::string urdf = UR5SC_DEFAULT_URDF, config = UR5SC_DEFAULT_CONFIG, tip;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--urdf") urdf = argv[i + 1];
    else if (a == "--config") config = argv[i + 1];
    else if (a == "--tip") tip = argv[i + 1];
    else {
      std::cerr << "ik_cli: unknown option " << a << "\n";
      return 2;
    }
  }
  try {
    const ControllerConfig cfg = loadControllerConfig(config);
    auto model = RobotModel::fromFile(urdf, cfg.base_frame, tip.empty() ? cfg.tcp_frame : tip);
    IkSolver ik(model, cfg.ik);
    std::string line;
    while (std::getline(std::cin, line)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::vector<double> xyz, quat, cur;
      JointVector current = cfg.pick.home_joints;
      bool ok = parseArray(line, "xyz", xyz) && parseArray(line, "quat_xyzw", quat) &&
                xyz.size() == 3 && quat.size() == 4;
      if (ok && parseArray(line, "current", cur)) {
        ok = cur.size() == 6;
        for (size_t i = 0; ok && i < 6; ++i) current[i] = cur[i];
      }
      double qn = 0;
      for (double v : quat) qn += v * v;
      for (double v : xyz) ok = ok && std::isfinite(v);
      if (!ok || !(std::fabs(std::sqrt(qn) - 1.0) < 1e-3)) {
        std::cout << "{\"ok\": false, \"cause\": \"" << causeName(Cause::kInvalidInput)
                  << "\", \"detail\": \"need xyz[3] and a unit quat_xyzw[4]\"}" << std::endl;
        continue;
      }
      const Pose T = makePose(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]),
                              Eigen::Quaterniond(quat[3], quat[0], quat[1], quat[2]));
      const IkResult r = ik.solve(T, current);
      if (!r.ok) {
        std::cout << "{\"ok\": false, \"cause\": \"" << causeName(r.cause) << "\", \"detail\": \"" << esc(r.detail) << "\"}" << std::endl;
        continue;
      }
      char buf[512];
      std::snprintf(buf, sizeof(buf),
                    "{\"ok\": true, \"joints\": [%.12f, %.12f, %.12f, %.12f, %.12f, %.12f], "
                    "\"position_error\": %.3e, \"orientation_error\": %.3e}",
                    r.q[0], r.q[1], r.q[2], r.q[3], r.q[4], r.q[5], r.position_error,
                    r.orientation_error);
      std::cout << buf << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "ik_cli: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
