// URScript backend for a real UR5 (CB3): motion and I/O as URScript programs sent to the
// controller's secondary interface (port 30002), robot state read from the real-time
// interface (port 30003). POSIX sockets, no ROS. Reconnects after a drop, with
// exponential back-off while the link keeps failing. Implausible packets are rejected
// and never become the state the planner sees.
#pragma once
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <thread>
#include "ur5_suction_control/backend.h"

namespace ur5sc {

// Real-time interface packet (CB3 / 3.x client interface): big-endian; int32 message size
// at byte 0, double time at 4, q_target at 12, q_actual at 252, qd_actual at 300 (6
// doubles each), digital input bits (double) at 684, digital output bits (double) at 1044.
struct RtState {
  double time = 0.0;
  JointVector q_actual = JointVector::Zero();
  JointVector qd_actual = JointVector::Zero();
  uint64_t digital_inputs = 0;
  uint64_t digital_outputs = 0;
};
constexpr size_t kRtOffsetTime = 4, kRtOffsetQActual = 252, kRtOffsetQdActual = 300,
                 kRtOffsetDigitalInputs = 684, kRtOffsetDigitalOutputs = 1044,
                 kRtPacketSizeCb3 = 1060;
// Parses one whole packet (buf starts at the size field); false if too short/inconsistent.
bool parseRtPacket(const uint8_t* buf, size_t len, RtState& out);
// Writes a packet of `size` bytes (>= 1052) with the fields above (for fakes and tests).
std::vector<uint8_t> encodeRtPacket(const RtState& s, size_t size = kRtPacketSizeCb3);

struct UrScriptConfig {
  std::string host = "192.168.1.10";
  int script_port = 30002;
  int rt_port = 30003;
  int vacuum_output = 0;       // standard digital output driving the venturi valve
  int vacuum_sensor_input = 0; // standard digital input of the vacuum switch
  double vacuum_switch_pressure = 40000.0;  // Pa reported while the switch is closed
  double joint_tolerance = 0.002;           // rad, arrival check
  double reconnect_interval = 0.1;          // s, first retry; doubles on each failure
  double reconnect_max_interval = 5.0;      // s, back-off ceiling
  double state_timeout = 1.0;               // s without a packet = link down (reconnect)
  double max_state_age = 0.25;              // s, default bound for execute()
  double max_abs_joint = 2.0 * M_PI + 0.05; // rad, UR5 hardware range (+-360 deg)
  double state_period = 0.008;              // s, real-time packet period (CB3: 125 Hz)
};

class UrScriptBackend : public Backend {
 public:
  explicit UrScriptBackend(const UrScriptConfig& cfg);
  ~UrScriptBackend() override;
  // Waits until a state packet arrived (true) or timeout.
  bool waitForState(double timeout_s);
  JointVector jointPositions() override;
  StateSample jointState() override;
  Status execute(const Trajectory& traj, const ExecOptions& opts) override;
  Status setVacuum(bool on, const VacuumContext& ctx) override;
  double vacuumPressure() override;
  void wait(double seconds) override;
  double now() override;
  double pollPeriod() const override { return cfg_.state_period; }
  int reconnects() const { return reconnects_.load(); }        // state + script links
  int rejectedPackets() const { return rejected_.load(); }
  Status sendScript(const std::string& body);  // wraps body in def ... end
  static std::string movejScript(const JointVector& q, double a, double v);
  static std::string movelScript(const JointVector& q, double a, double v);

 private:
  void rtLoop();
  bool readPackets(int fd);  // until the link fails; true if it was good for a while
  void accept(const RtState& s);
  std::string implausible(const RtState& s) const;  // "" if s can be the arm's state
  void reject(const std::string& why);
  void sleepUnlessStopped(double seconds) const;
  StateSample sample(RtState* raw) const;
  Status stopArm(bool holding);
  UrScriptConfig cfg_;
  std::atomic<bool> stop_{false};
  std::atomic<int> reconnects_{0}, rejected_{0};
  std::thread rt_thread_;
  mutable std::mutex mu_;
  RtState state_;
  bool have_state_ = false;
  std::chrono::steady_clock::time_point state_time_;
  std::string reject_why_;   // newest rejection; newer than state_time_ = state implausible
  std::chrono::steady_clock::time_point reject_time_;
  int script_fd_ = -1;
  std::mutex script_mu_;
  std::atomic<int> rt_fd_{-1};
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace ur5sc
