#include "sim_pacing.h"

namespace ur5sc {

void SimPacer::restart(double sim_t0) {
  sim_wall0_ = ros::WallTime::now();
  sim_t0_ = sim_t0;
}

void SimPacer::pace(const SimState& s) {
  const ros::WallTime target = sim_wall0_ + ros::WallDuration((s.t - sim_t0_) / time_scale_);
  const ros::WallTime now = ros::WallTime::now();
  if (target > now) (target - now).sleep();
}

}  // namespace ur5sc
