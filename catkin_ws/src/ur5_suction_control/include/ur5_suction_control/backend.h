// Hardware abstraction used by the pick sequence: the sim backend and the URScript
// backend implement it. All times in the backend's clock (simulated seconds for sim).
#pragma once
#include <limits>
#include "ur5_suction_control/trajectory.h"

namespace ur5sc {

// The latest joint state the backend holds, with its age. `plausible` is false when the
// newest data the backend received was rejected (non-finite, out of range, all zeros
// while the arm was elsewhere); `q` is then the last accepted state and `why` says why.
struct StateSample {
  JointVector q = JointVector::Zero();
  double age = std::numeric_limits<double>::infinity();  // s since received; inf = none yet
  bool plausible = true;
  std::string why;
};

struct ExecOptions {
  bool monitor_vacuum = false;   // stop the arm when the pressure drops below min_pressure
  double min_pressure = 0.0;     // Pa
  bool holding = false;          // the cup holds the bag: any stop keeps the vacuum on
  double timeout = 0.0;          // s; 0 = none
  double max_state_age = 0.0;    // s; refuse to start / stop when the state gets older; 0 = none
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual JointVector jointPositions() = 0;
  // Joint state with its age; backends without a link (sim) report age 0.
  virtual StateSample jointState() {
    StateSample s;
    s.q = jointPositions();
    s.age = 0.0;
    return s;
  }
  // Runs the trajectory; ok, or seal_lost (arm stopped), timeout, backend_error,
  // stale_state (refused before any command), state_lost (state lost mid-motion: stopped);
  // URScript also the robot's modes (protective_stop, emergency_stop, ..., ur_rt_packet.h).
  virtual Status execute(const Trajectory& traj, const ExecOptions& opts) = 0;
  virtual Status setVacuum(bool on) = 0;
  virtual double vacuumPressure() = 0;  // Pa below ambient
  virtual void wait(double seconds) = 0;
  // s between fresh readings of the state and the vacuum: the step of the seal poll.
  virtual double pollPeriod() const = 0;
  virtual double now() = 0;
  // Extra information for a failure report; may be "".
  virtual std::string diagnosis() { return ""; }
};

}  // namespace ur5sc
