description: Fitted by `make calibrate` (bag_experiment/scripts/calibrate) on dev
  seeds; load_physics applies these values over physics.yaml. Do not edit by hand.
date: '2026-12-18'
scenes: 232
render_subset: 24
seeds: dev, from 1000000
optimizer_seed: 0
held_out:
  methods:
  - normal_error
  columns:
  - random small
  - random big
log_likelihood:
  fit: -117.324
  held_out: -40.778
mean_abs_error_points:
  fit: 27.43
  held_out: 15.94
fitted:
  bag.freeze_expansion:
    value: 1.09
    range:
    - 1.08
    - 1.091
  bag.fill_shift:
    value: 0.0
    range:
    - -0.05
    - 0.05
  bag.outline_scale:
    value: 1.0
    range:
    - 1.0
    - 1.05
  bag.flat_underside_fraction:
    value: 0.75
    range:
    - 0.5
    - 1.0
  tubing.outer_diameter:
    value: 0.0041
    range:
    - 0.0039
    - 0.0045
  tubing.inner_diameter:
    value: 0.003
    range:
    - 0.0028
    - 0.0032
  tubing.modulus:
    value: 10000000.0
    range:
    - 6000000.0
    - 20000000.0
  camera.elevation_floor_raise_deg:
    value: 0.0
    range:
    - 0.0
    - 15.0
  flange.sag:
    value: 0.003
    range:
    - 0.001
    - 0.005
  flange.wave_amplitude:
    value: 0.0015
    range:
    - 0.0005
    - 0.003
  flange.wrinkle_amplitude:
    value: 0.0006
    range:
    - 0.0002
    - 0.0012
  cup.lip_deflection_rest:
    value: 0.0013654634785487236
    range:
    - 0.001
    - 0.0025
  cup.lip_conformity_full:
    value: 0.00593572752746792
    range:
    - 0.003
    - 0.008
  cup.bellows_stroke:
    value: 0.011252045399328631
    range:
    - 0.008
    - 0.014
  cup.perimeter_stretch_max:
    value: 0.13440595602293204
    range:
    - 0.08
    - 0.15
  cup.interior_clearance:
    value: 0.008749317146438488
    range:
    - 0.008
    - 0.015
  cup.angle_tolerance_deg:
    value: 30.422676955933344
    range:
    - 15.0
    - 35.0
  cup.spring_rate:
    value: 860.6275620581639
    range:
    - 300.0
    - 1500.0
  execution.hand_eye_translation_sigma:
    value: 0.0014577470517048424
    range:
    - 0.0005
    - 0.002
  execution.hand_eye_rotation_sigma_deg:
    value: 0.4130587162306859
    range:
    - 0.3
    - 2.0
  execution.approach_noise_deg:
    value: 0.30169080889870803
    range:
    - 0.1
    - 1.0
  hold.transport_acceleration:
    value: 2.6583705894046665
    range:
    - 1.0
    - 4.0
  hold.friction_cup_frosted_mean:
    value: 0.5487235246625783
    range:
    - 0.3
    - 0.9
  hold.friction_cup_wet_mean:
    value: 0.18865166323733815
    range:
    - 0.05
    - 0.3
  hold.friction_bag_support:
    value: 0.29988364546878576
    range:
    - 0.1
    - 0.3
  melt.ice_conductivity:
    value: 2.0359216939126337
    range:
    - 1.6
    - 2.6
  melt.ice_specific_heat:
    value: 2067.8911249716916
    range:
    - 1850.0
    - 2100.0
  melt.film_thickness:
    value: 0.00033890439223039335
    range:
    - 0.0003
    - 0.0005
  melt.film_density:
    value: 1382.1188267996104
    range:
    - 1200.0
    - 1450.0
  melt.film_specific_heat:
    value: 1502.5872961867622
    range:
    - 1000.0
    - 1600.0
  melt.film_conductivity:
    value: 0.13398596431549425
    range:
    - 0.13
    - 0.19
  melt.convection_coefficient:
    value: 3.6917580720866487
    range:
    - 3.0
    - 10.0
  melt.emissivity:
    value: 0.8506402751324076
    range:
    - 0.85
    - 0.97
  melt.reference_hazard:
    value: 0.02174066476510749
    range:
    - 0.005
    - 0.05
  room.room_temperature:
    value: 19.766233102624348
    range:
    - 18.0
    - 26.0
  room.relative_humidity:
    value: 0.4511038119826188
    range:
    - 0.3
    - 0.6
evaluations: 38
