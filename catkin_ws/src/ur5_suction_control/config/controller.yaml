# ur5_suction_control: cell, limits, thresholds. SI units (m, rad, s, Pa).
# Read once by the controller core (ControllerConfig); a missing or bad key is a hard
# error naming the key.
frames:
  base: base_link
  tcp: suction_cup
joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint,
              wrist_1_joint, wrist_2_joint, wrist_3_joint]

limits:
  # Planning limits of the time-optimal parameterization (Ruckig, README "Trajectories");
  # the URDF's own limits (+-2 pi, elbow +-pi, pi rad/s) bound them.
  # Velocity: UR5 (CB3 and e-Series) datasheet, 180 deg/s = 3.14 rad/s on every joint.
  # 3.0 rad/s keeps a 4.5 % margin below it, so that the controller's tracking overshoot
  # stays under the hardware limit (a joint over its limit is a protective stop).
  max_joint_velocity: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]      # rad/s
  # Acceleration: UR publishes none ("the robot does not inherently have any limits on joint
  # accelerations (only on torques)"); 5.0 rad/s^2 is the value UR's own ROS driver gives
  # MoveIt, "chosen conservatively" (Universal_Robots_ROS2_Driver, ur_moveit_config/config/
  # joint_limits.yaml). No further margin: it is already a conservative planning value.
  max_joint_acceleration: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]  # rad/s^2
  # Jerk: UR publishes none either. 100 rad/s^3 ramps to the acceleration limit in 0.05 s
  # (6 CB3 control periods of 8 ms), a fifth of the 500 rad/s^3 MoveIt's example
  # configuration uses for a UR5-sized arm (moveit_resources, panda_moveit_config
  # joint_limits.yaml), so the motion stays smooth on the real controller.
  max_joint_jerk: [100.0, 100.0, 100.0, 100.0, 100.0, 100.0]    # rad/s^3
  # TCP: 1 m/s is the UR5 datasheet's tool speed; 0.5 m/s, half of it, as every line runs
  # next to the bag and the table. 2.25 m/s^2: the translational acceleration of MoveIt's
  # Pilz industrial motion planner's documented Cartesian limits (pilz_cartesian_limits.yaml).
  max_tcp_speed: 0.5           # m/s along Cartesian lines
  max_tcp_acceleration: 2.25   # m/s^2 along Cartesian lines
  sample_time: 0.008           # s, trajectory sample period (UR: 125 Hz)

ik:
  position_tolerance: 1.0e-7   # m, every answer verified by FK
  orientation_tolerance: 1.0e-7  # rad
  refine_iterations: 20        # KDL Newton steps on each closed-form seed
  random_restarts: 30          # KDL NR restarts if no closed-form seed converged
  restart_iterations: 60

singularity:
  min_abs_sin_q5: 0.05         # wrist singularity (|sin q5|)
  min_abs_sin_q3: 0.05         # elbow singularity (|sin q3|, arm stretched or folded)
  min_wrist_center_radius: 0.08  # m, shoulder singularity (wrist centre near joint-1 axis)
  min_manipulability: 1.0e-3   # sqrt(det(J J^T)), J with translation rows in m

collision:
  margin: 0.01                 # m, clearance added to every capsule radius
  table_z: 0.0                 # table top plane z in base_link
  table_exempt_links: [base_link, shoulder_link]  # mounted on the table
  path_joint_step: 0.02        # rad, max joint change between checked configurations
  boxes:                       # axis-aligned boxes in base_link: centre, size
    - {name: camera_post, center: [0.50, 0.45, 0.50], size: [0.05, 0.05, 1.00]}
    - {name: bin_wall_north, center: [0.0, -0.40, 0.075], size: [0.40, 0.01, 0.15]}
    - {name: bin_wall_south, center: [0.0, -0.70, 0.075], size: [0.40, 0.01, 0.15]}
    - {name: bin_wall_east, center: [0.20, -0.55, 0.075], size: [0.01, 0.30, 0.15]}
    - {name: bin_wall_west, center: [-0.20, -0.55, 0.075], size: [0.01, 0.30, 0.15]}

safety:
  # Every TCP target (and every TCP position along every planned path) must lie in this
  # box; z below table_z + min_tcp_height is "below_table".
  workspace_min: [-0.90, -0.90, 0.0]
  workspace_max: [0.90, 0.90, 1.00]
  min_tcp_height: 0.0          # m above the table plane

pick:
  # Deadlines: seal_timeout and motion_timeout_factor below bound the seal wait and each
  # motion; the seal oracle's (sim) is the node's ~oracle_timeout (README: Deadlines).
  pregrasp_distance: 0.10      # m, back along the grasp normal
  push_depth: 0.01             # m past the surface (paper: 1 cm)
  lift_distance: 0.15          # m, retreat along the grasp normal after the seal
  line_step: 0.004             # m, Cartesian sample spacing for approach / lift
  max_line_joint_step: 0.15    # rad, continuity: larger change between samples = flip
  approach_speed: 0.05         # m/s, TCP speed limit near the bag: the last contact_slow_distance + push
  contact_slow_distance: 0.01  # m above the contact where the approach slows to approach_speed (retreat: off the bag)
  seal_pressure_threshold: 30000.0   # Pa below ambient: seal made / kept
  no_seal_pressure: 5000.0     # Pa: below this at the timeout = "no_seal", else "timeout"
  seal_timeout: 1.0            # s to wait for the seal
  # Released: the cup reads below release_pressure. 1 kPa on the 25 mm cup is 2.0 N, below
  # the weight of the lightest bag the cell handles (0.25 kg: 2.5 N), so no bag hangs on.
  release_pressure: 1000.0     # Pa
  release_time: 0.5            # s: deadline for the release after vacuum off, else vacuum_fault
  motion_timeout_factor: 1.5   # backend must finish a trajectory within factor*duration+1 s
  max_seal_attempts: 1         # seal feedback: contacts per pick over the ranked grasps; 1 = no retry
  max_approach_tilt_deg: 60.0  # cup axis within this cone of straight down (table normal); (0, 90]
  max_state_age: 0.25          # s, robot state older than this is not planned or moved from; (0, 1]
  place_position: [0.0, -0.55, 0.35]     # m, above the bin centre
  place_quat_xyzw: [1.0, 0.0, 0.0, 0.0]  # tool +z pointing down
  # Home is where the arm waits while the camera takes the next cloud, so no link may stand
  # between the camera and the bags (tests/unit/test_home_out_of_view.py, over the camera
  # poses bag_sim draws): over the bin, tool down, elbow up (the place pose with wrist 3 at 0).
  # A pick ends where it let go of the bag, and the next one starts there.
  home_joints: [1.371015475755, -1.431832532812, 1.246612206025, -1.385576000008, -1.570796326795, 0.0]  # TCP (0, -0.55, 0.35)

hold:
  # The controller's own hold check of the carry (README: Carry hold check): the vacuum it
  # relies on is pick.seal_pressure_threshold (the carry stops below it) over the cup's area,
  # divided by safety_factor; the load m (g - a_tcp) at every carry sample, with its moment
  # from com_offset, must stay within it. The fastest speed scale that passes is used.
  cup_radius: 0.025            # m, the paper's retractable rubber cup of 5 cm diameter
  friction: 0.5                # rubber lip on frosted PVC film below 0 degC: 0.3-0.6 rubber on cold frost/ice (Roberts & Richardson, Wear 67, 1981), 0.5-1 on dry smooth polymer (Persson, J. Phys. Cond. Matter 18, 2006); the cold-frost middle
  safety_factor: 1.5           # on the vacuum force: Schmalz's minimum for smooth, dense workpieces (Schmalz, vacuum gripper design: S >= 1.5, 2 for swivelling or porous loads)
  com_offset: 0.02             # m, bag centre of mass to the cup centre: half a frozen bag's ~4 cm thickness (the grasps aim at the body's flat centre), taken in its worst direction
  max_bag_mass: 1.1            # kg, the heaviest bag the cell handles (1000 ml of frozen plasma ~1.03 kg plus film and tubing); used when a pick gives no bag_mass
  speed_scales: [1.0, 0.8, 0.6, 0.45, 0.3]  # carry speed scales k tried fastest first: velocity x k, acceleration x k^2

sim:
  dt: 0.008                    # s, integration step (simulated)
  vacuum_rise_time_constant: 0.08  # s, first-order pressure rise after a seal
  vacuum_decay_time_constant: 0.05 # s, pressure decay after release / seal loss
