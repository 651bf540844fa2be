# bag_sim: every physical and sensor parameter, SI units, with where its value comes from.
# None of these values was chosen to make any grasp strategy reach a given success rate.

bag:
  density_ice: {value: 917.0, unit: kg/m^3, source: "density of ice at 0 degC (CRC Handbook); frozen plasma is mostly water (DESIGN.md physical references)"}
  density_film: {value: 1380.0, unit: kg/m^3, source: "plasticised PVC film 1.2-1.45 g/cm^3 (polymer handbooks), mid value"}
  volumes: {value: {small: 5.0e-4, big: 1.0e-3}, unit: m^3, source: "the paper: 500 cm^3 and 1000 cm^3 bags"}
  mesh_resolution: {value: 0.0025, unit: m, source: "half the 5 mm voxel of the perception pipeline, so the true mesh is finer than anything measured"}

d435:
  hfov_deg: {value: 87.0, unit: deg, source: "Intel RealSense D400 datasheet: depth FOV 87 x 58 deg"}
  baseline: {value: 0.050, unit: m, source: "D435 stereo baseline 50 mm (datasheet)"}
  subpixel: {value: 0.08, unit: px, source: "Intel 'Tuning depth cameras for best performance': RMS error = z^2 * subpixel / (f * baseline), subpixel ~0.08 typical"}
  min_depth: {value: 0.195, unit: m, source: "D435 minimum depth ~0.195 m at 848x480 (datasheet, min-Z)"}
  max_depth: {value: 10.0, unit: m, source: "D435 ideal range up to 10 m (datasheet)"}
  depth_unit: {value: 0.001, unit: m, source: "realsense-ros default depth scale 1 mm (16UC1)"}
  slope_dropout_start_deg: {value: 60.0, unit: deg, source: "assumed: active stereo loses texture on surfaces seen near grazing incidence; dropouts start ~60 deg (Intel depth-quality whitepaper shows holes on steep walls)"}
  slope_dropout_full_deg: {value: 85.0, unit: deg, source: "assumed: no depth at grazing incidence"}
  specular_cone_deg: {value: 15.0, unit: deg, source: "assumed: wet/glossy surfaces saturate the IR imagers when the surface faces the emitter (within ~15 deg of the ray)"}
  specular_dropout_max: {value: 0.85, unit: "1", source: "assumed: most pixels of a saturated specular highlight are invalid"}
  wet_dropout: {value: 0.03, unit: "1", source: "assumed: scattered invalid pixels on a wet surface (per unit gloss)"}
  transparent_dropout: {value: 0.45, unit: "1", source: "assumed: clear film over clear ice returns no stereo match for a large fraction of pixels (transparent objects, ClearGrasp, Sajjan et al. 2020)"}
  transparent_passthrough: {value: 0.35, unit: "1", source: "assumed: fraction of transparent-bag pixels whose depth is that of the surface behind (ClearGrasp observation)"}
  flying_pixel_edge: {value: 0.02, unit: "m/m", source: "assumed: depth jump between neighbours > 2 % of z is a depth edge"}
  flying_pixel_prob: {value: 0.5, unit: "1", source: "assumed: half the edge pixels are mixed foreground/background (flying pixels)"}
  color_noise: {value: 0.012, unit: "1 (of full scale)", source: "assumed: ~3 grey levels of 8-bit sensor noise"}

cup:
  radius: {value: 0.025, unit: m, source: "the paper: retractable rubber cup of 5 cm diameter"}
  rim_samples: {value: 32, unit: "1", source: "SuctionNet-1Billion uses 72 bins at r = 10 mm; 32 at 25 mm keeps ~5 mm between samples (the 5 mm voxel)"}
  interior_rings: {value: 3, unit: "1", source: "rings of samples inside the rim for holes and bumps"}
  lip_compliance: {value: 0.0025, unit: m, source: "Dex-Net 3.0: seal needs every spring stretched < ~10 %; 10 % of a 25 mm cone/flexion spring = 2.5 mm of rim deviation from the fitted plane"}
  perimeter_stretch_max: {value: 0.10, unit: "1", source: "Dex-Net 3.0 perimeter spring limit ~10 %"}
  interior_clearance: {value: 0.005, unit: m, source: "SuctionNet-1Billion: no point inside the rim may rise > 5 mm"}
  angle_tolerance_deg: {value: 25.0, unit: deg, source: "assumed: bellows/retractable cups conform to surfaces inclined by ~20-30 deg to their axis (manufacturers' catalogues); middle value"}
  spring_rate: {value: 600.0, unit: N/m, source: "assumed: spring-loaded level compensator, ~6 N at the paper's 1 cm push (catalogue level compensators give a few N to ~15 N over their stroke)"}
  steep_edge_deg: {value: 45.0, unit: deg, source: "geometry: rim points on a body wall steeper than 45 deg to the bag plane are 'at the edge' (the paper's edge failures)"}

vacuum:
  pump_max_vacuum: {value: 52000.0, unit: Pa, source: "the paper: venturi pump ~52 kPa"}
  seal_detect_vacuum: {value: 20000.0, unit: Pa, source: "assumed: vacuum switch set point at ~40 % of the pump's vacuum, below which the controller reports no seal; a seal that passes the geometric checks reaches the pump vacuum (venturi at zero flow)"}

hold:
  gravity: {value: 9.81, unit: m/s^2, source: "standard gravity"}
  transport_acceleration: {value: 2.0, unit: m/s^2, source: "assumed: peak acceleration of a UR5 pick-and-place move at moderate speed"}
  friction_cup_wet_ice_mean: {value: 0.10, unit: "1", source: "rubber on wet ice near 0 degC: 0.05-0.2 (tyre/ice friction literature; DESIGN.md: 0.1-0.3); low end because the paper's bags turn wet within seconds"}
  friction_cup_wet_ice_std: {value: 0.02, unit: "1", source: "spread in the style of Dex-Net 3.0's friction sampling (sigma/mean = 0.2)"}
  friction_bag_support: {value: 0.20, unit: "1", source: "assumed: wet frozen PVC on wood/laminate; DESIGN.md 0.1-0.3 order"}
  peel_model: {value: "ring_no_tension", unit: "-", source: "the rim ring carries (F_suction - F_pull)/(2 pi r) per length plus M cos(phi)/(pi r^2); it peels when the minimum goes negative: M_max = (F_suction - F_pull) * r / 2"}

melt:
  heat_flux: {value: 300.0, unit: W/m^2, source: "natural convection h ~10 W/m^2K plus radiation ~5 W/m^2K over a ~20 K difference between room and a 0 degC wet surface"}
  latent_heat: {value: 334000.0, unit: J/kg, source: "latent heat of fusion of ice"}
  reference_layer: {value: 5.0e-4, unit: m, source: "assumed: a 0.5 mm melt layer lets the film slide on the ice core (soft, deformable surface, the paper's melting failures)"}
  reference_hazard: {value: 0.02, unit: 1/s, source: "assumed: a fully loaded seal on a 0.5 mm melt layer breaks on average after 50 s; hazard scales with melt layer and with the seal's load utilisation"}
