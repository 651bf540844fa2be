// Paces the sim backend's simulated time against wall time by ~time_scale: each simulated
// step waits until its wall time (dt / time_scale after the pick's start).
#pragma once
#include <ros/ros.h>
#include "ur5_suction_control/sim_backend.h"

namespace ur5sc {

class SimPacer {
 public:
  explicit SimPacer(double time_scale) : time_scale_(time_scale) {}
  // A pick starts at simulated time `sim_t0`, now.
  void restart(double sim_t0);
  // Sleeps until the wall time of the simulated state `s`.
  void pace(const SimState& s);

 private:
  double time_scale_;
  ros::WallTime sim_wall0_;
  double sim_t0_ = 0.0;
};

}  // namespace ur5sc
