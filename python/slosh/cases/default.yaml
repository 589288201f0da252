# The built-in example run by `slosh run` without a case file: a coarse version of
# cases/three_layer_roll.yaml (Wen, Zhao & Wan 2021, case 1, after Molin et al. 2012).
#
# Dichloromethane / water / cyclohexane, 0.20 m each, in a 1.0 m tank rolled 1 deg at
# 1.83 rad/s about the middle of its bottom (near the first in-phase internal mode at
# 1.869 rad/s; the geometry and the roll centre are assumptions, see that file). Spacing
# 0.02 m (10 particles per layer), a one-period ramp and 15 s, about two minutes on two
# cores: coarse, for a first look at the interfaces outgrowing the free surface; use the
# full case for numbers.
name: default three-layer roll (coarse)
tank: {length_m: 1.0, height_m: 0.8}
layers:
  - {fluid: dichloromethane, depth_m: 0.2}
  - {fluid: water, depth_m: 0.2}
  - {fluid: cyclohexane, depth_m: 0.2}
motion:
  - {dof: roll, amplitude_deg: 1.0, omega_rad_s: 1.83, phase_rad: 0.0, center_m: [0.5, 0.0]}
ramp: {periods: 1}
resolution: {spacing_m: 0.02}
time: {end_s: 15.0, probe_interval_s: 0.02, snapshot_interval_s: 0.5}
probes:
  - {name: FS_left, kind: elevation, x_m: 0.04, interface: free_surface}
  - {name: CW_left, kind: elevation, x_m: 0.04, interface: cyclohexane/water}
  - {name: WD_left, kind: elevation, x_m: 0.04, interface: water/dichloromethane}
  - {name: P_bottom_left, kind: pressure, x_m: 0.04, y_m: 0.02}
