// Hardware abstraction used by the pick sequence: the sim backend and the URScript
// backend implement it. All times in the backend's clock (simulated seconds for sim).
#pragma once
#include "ur5_suction_control/trajectory.h"

namespace ur5sc {

struct VacuumContext {        // what the oracle (sim) needs when the vacuum turns on
  Eigen::Vector3d cup_center = Eigen::Vector3d::Zero();  // rim centre at first contact
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();   // unit, cup -> into the surface
  double push_depth = 0.0;
  double transport_time = 0.0;
};

struct ExecOptions {
  bool monitor_vacuum = false;   // stop the arm when the pressure drops below min_pressure
  double min_pressure = 0.0;     // Pa
  bool starts_lift = false;      // this motion lifts the grasped object (sim seal clock)
  double timeout = 0.0;          // s; 0 = none
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual JointVector jointPositions() = 0;
  // Runs the trajectory; ok, or seal_lost (arm stopped), timeout, backend_error.
  virtual Status execute(const Trajectory& traj, const ExecOptions& opts) = 0;
  virtual Status setVacuum(bool on, const VacuumContext& ctx) = 0;
  virtual double vacuumPressure() = 0;  // Pa below ambient
  virtual void wait(double seconds) = 0;
  virtual double now() = 0;
  // Extra information for a failure report (e.g. the oracle's cause); may be "".
  virtual std::string diagnosis() { return ""; }
};

}  // namespace ur5sc
