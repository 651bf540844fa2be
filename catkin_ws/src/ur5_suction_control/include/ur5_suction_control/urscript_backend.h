// URScript backend for a real UR5 (CB3 or e-Series): motion and I/O as URScript programs
// sent to the controller's secondary interface (port 30002), robot state read from the
// real-time interface (port 30003, ur_rt_packet.h). POSIX sockets, no ROS. Reconnects after
// a drop, with exponential back-off while the link keeps failing. Implausible packets are
// rejected and never become the state the planner sees. A motion is sent only while the
// robot is RUNNING with safety NORMAL; a stop during a motion ends it for good (the old
// program is stopped again whenever it is seen playing after the release), and its
// deadline runs on the controller's scaled time.
#pragma once
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <thread>
#include "ur5_suction_control/backend.h"
#include "ur5_suction_control/ur_rt_packet.h"

namespace ur5sc {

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
  double min_speed_scaling = 0.1;   // floor of the deadline's stretch: at most 1 / 0.1 = 10x
  double scaling_stall_timeout = 5.0;  // s of speed scaling < 1 % during a motion: stalled
  double restop_interval = 0.2;     // s between stop programs while a stopped motion resumes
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
  Status setVacuum(bool on) override;
  double vacuumPressure() override;
  void wait(double seconds) override;
  double now() override;
  double pollPeriod() const override { return cfg_.state_period; }
  int reconnects() const { return reconnects_.load(); }        // state + script links
  int rejectedPackets() const { return rejected_.load(); }
  int restops() const { return restops_.load(); }  // stop programs sent to a resumed motion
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
  Status startGate(const std::string& name, double max_age) const;
  Status watchMotion(const Trajectory& traj, const ExecOptions& opts, double max_age);
  Status haltOnStop(const std::string& name, const Status& mode, const JointVector& q, bool holding);
  void guardAfterStop(const RtState& s);
  UrScriptConfig cfg_;
  std::atomic<bool> stop_{false};
  std::atomic<int> reconnects_{0}, rejected_{0}, restops_{0};
  // Set when a stop ended a motion, cleared by the next command: while set, the old
  // program seen playing (or the arm moving) after the release is stopped again.
  std::atomic<bool> halted_{false}, halted_holding_{false};
  std::chrono::steady_clock::time_point last_restop_{};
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
