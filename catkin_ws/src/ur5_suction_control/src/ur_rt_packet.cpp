#include "ur5_suction_control/ur_rt_packet.h"
#include <cmath>
#include <cstring>

namespace ur5sc {

namespace {
double beDouble(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}
void putDouble(uint8_t* p, double d) {
  uint64_t v;
  std::memcpy(&v, &d, 8);
  for (int i = 7; i >= 0; --i) {
    p[i] = static_cast<uint8_t>(v & 0xff);
    v >>= 8;
  }
}
JointVector beJoints(const uint8_t* p) {
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = beDouble(p + 8 * i);
  return q;
}
void putJoints(uint8_t* p, const JointVector& q) {
  for (int i = 0; i < kDof; ++i) putDouble(p + 8 * i, q[i]);
}
// A mode field: a double that must hold a small integer.
bool modeField(const uint8_t* p, int& out) {
  const double d = beDouble(p);
  if (!std::isfinite(d) || d != std::round(d) || std::fabs(d) > 1000.0) return false;
  out = static_cast<int>(d);
  return true;
}
}  // namespace

bool knownRtPacketSize(size_t size) {
  return size == kRtPacketSizeCb3 || size == kRtPacketSizeCb3Elbow || size == kRtPacketSizeSafetyStatus ||
         size == kRtPacketSizeESeriesPayload;
}

std::string parseRtPacket(const uint8_t* buf, size_t len, RtState& out) {
  if (len < 4) return "packet shorter than its size field";
  const uint32_t size = (uint32_t(buf[0]) << 24) | (uint32_t(buf[1]) << 16) | (uint32_t(buf[2]) << 8) |
                        uint32_t(buf[3]);
  if (size != len) return "size field " + std::to_string(size) + " != " + std::to_string(len) + " bytes read";
  if (!knownRtPacketSize(len))
    return "unsupported real-time packet length " + std::to_string(len) +
           " (known: 1060 CB3 3.2-3.4, 1108 CB3 3.5-3.9, 1116 CB3 3.10+/e-Series, 1220 e-Series 5.9+)";
  out.time = beDouble(buf + kRtOffsetTime);
  out.q_target = beJoints(buf + kRtOffsetQTarget);
  out.q_actual = beJoints(buf + kRtOffsetQActual);
  out.qd_actual = beJoints(buf + kRtOffsetQdActual);
  out.digital_inputs = static_cast<uint64_t>(beDouble(buf + kRtOffsetDigitalInputs));
  out.digital_outputs = static_cast<uint64_t>(beDouble(buf + kRtOffsetDigitalOutputs));
  out.speed_scaling = beDouble(buf + kRtOffsetSpeedScaling);
  if (!modeField(buf + kRtOffsetRobotMode, out.robot_mode)) return "robot mode field is not a mode";
  if (!modeField(buf + kRtOffsetSafetyMode, out.safety_mode)) return "safety mode field is not a mode";
  if (!modeField(buf + kRtOffsetProgramState, out.program_state)) return "program state field is not a state";
  if (!std::isfinite(out.speed_scaling) || out.speed_scaling < 0.0 || out.speed_scaling > 1.0 + 1e-9)
    return "speed scaling " + std::to_string(out.speed_scaling) + " outside [0, 1]";
  return "";
}

std::vector<uint8_t> encodeRtPacket(const RtState& s, size_t size) {
  std::vector<uint8_t> b(knownRtPacketSize(size) ? size : kRtPacketSizeCb3, 0);
  const uint32_t n = static_cast<uint32_t>(b.size());
  b[0] = n >> 24; b[1] = (n >> 16) & 0xff; b[2] = (n >> 8) & 0xff; b[3] = n & 0xff;
  putDouble(&b[kRtOffsetTime], s.time);
  putJoints(&b[kRtOffsetQTarget], s.q_target);
  putJoints(&b[kRtOffsetQActual], s.q_actual);
  putJoints(&b[kRtOffsetQdActual], s.qd_actual);
  putDouble(&b[kRtOffsetDigitalInputs], static_cast<double>(s.digital_inputs));
  putDouble(&b[kRtOffsetRobotMode], s.robot_mode);
  putJoints(&b[kRtOffsetJointModes], JointVector::Constant(253.0));  // JOINT_RUNNING_MODE
  putDouble(&b[kRtOffsetSafetyMode], s.safety_mode);
  putDouble(&b[kRtOffsetSpeedScaling], s.speed_scaling);
  putDouble(&b[kRtOffsetDigitalOutputs], static_cast<double>(s.digital_outputs));
  putDouble(&b[kRtOffsetProgramState], s.program_state);
  return b;
}

std::string robotModeName(int mode) {
  static const char* const kNames[] = {"DISCONNECTED", "CONFIRM_SAFETY", "BOOTING", "POWER_OFF", "POWER_ON",
                                       "IDLE", "BACKDRIVE", "RUNNING", "UPDATING_FIRMWARE"};
  if (mode == -1) return "NO_CONTROLLER";
  if (mode >= 0 && mode <= 8) return kNames[mode];
  return "robot mode " + std::to_string(mode);
}

std::string safetyModeName(int mode) {
  static const char* const kNames[] = {"NORMAL", "REDUCED", "PROTECTIVE_STOP", "RECOVERY", "SAFEGUARD_STOP",
                                       "SYSTEM_EMERGENCY_STOP", "ROBOT_EMERGENCY_STOP", "VIOLATION", "FAULT",
                                       "VALIDATE_JOINT_ID", "UNDEFINED_SAFETY_MODE",
                                       "AUTOMATIC_MODE_SAFEGUARD_STOP", "SYSTEM_THREE_POSITION_ENABLING_STOP"};
  if (mode >= 1 && mode <= 13) return kNames[mode - 1];
  return "safety mode " + std::to_string(mode);
}

Status motionPermitted(const RtState& s) {
  using M = UrSafetyMode;
  const M safety = static_cast<M>(s.safety_mode);
  const std::string mode = "safety mode " + safetyModeName(s.safety_mode);
  if (safety == M::kProtectiveStop) return Status::Fail(Cause::kProtectiveStop, mode);
  if (safety == M::kSystemEmergencyStop || safety == M::kRobotEmergencyStop)
    return Status::Fail(Cause::kEmergencyStop, mode);
  if (safety == M::kSafeguardStop || safety == M::kAutomaticModeSafeguardStop ||
      safety == M::kSystemThreePositionEnablingStop)
    return Status::Fail(Cause::kSafeguardStop, mode);
  if (safety != M::kNormal) return Status::Fail(Cause::kSafetyNotNormal, mode + " (moves only in NORMAL)");
  if (s.robot_mode != static_cast<int>(UrRobotMode::kRunning))
    return Status::Fail(Cause::kRobotNotRunning, "robot mode " + robotModeName(s.robot_mode) + " (moves only in RUNNING)");
  return Status::Ok();
}

}  // namespace ur5sc
