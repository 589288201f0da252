# Three-layer sloshing under sway: case 2 of Wen, Zhao & Wan (2021), section 2.2 (Molin et al.
# 2012 tank). Sway 0.01 m at 3.62 rad/s (the figure captions; the text swaps cases 1 and 2),
# on the n = 3 in-phase internal mode (3.623 rad/s in linear theory): near-resonant, so the
# interface response is set by damping (linear theory with zeta = 0.02: FS / CW / WD 12.7 /
# 15.2 / 14.6 mm at the left wall). Fluids and probes as in three_layer_roll.yaml.
# ASSUMED, as in three_layer_roll.yaml (see docs/theory.md section 1.2): tank 1.0 m long and
# 0.8 m tall, three 0.20 m layers, roll centre (where there is roll) at the middle of the
# bottom [0.5, 0.0] m, a two-period ramp, spacing 0.005 m, probes 0.01 m from the walls.
name: three-layer sway (Molin tank, case 2)
tank: {length_m: 1.0, height_m: 0.8}
layers:
  - {fluid: dichloromethane, depth_m: 0.2}
  - {fluid: water, depth_m: 0.2}
  - {fluid: cyclohexane, depth_m: 0.2}
motion:
  - {dof: sway, amplitude_m: 0.01, omega_rad_s: 3.62, phase_rad: 0.0}
ramp: {periods: 2}
resolution: {spacing_m: 0.005}
time: {end_s: 60.0, probe_interval_s: 0.01, snapshot_interval_s: 0.5}
probes:
  - {name: FS_left, kind: elevation, x_m: 0.01, interface: free_surface}
  - {name: CW_left, kind: elevation, x_m: 0.01, interface: cyclohexane/water}
  - {name: WD_left, kind: elevation, x_m: 0.01, interface: water/dichloromethane}
  - {name: FS_right, kind: elevation, x_m: 0.99, interface: free_surface}
  - {name: CW_right, kind: elevation, x_m: 0.99, interface: cyclohexane/water}
  - {name: WD_right, kind: elevation, x_m: 0.99, interface: water/dichloromethane}
  - {name: P_bottom_left, kind: pressure, x_m: 0.01, y_m: 0.01}
