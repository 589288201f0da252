# Three-layer sloshing with a vertical baffle: Wen, Zhao & Wan (2021), section 2.4. Roll 3 deg
# at 1.83 rad/s with a bottom-mounted baffle at mid-length, 0.075 m tall (the seed's heights
# are 0.075 / 0.225 / 0.490 m). Fluids and probes as in three_layer_roll.yaml.
# ASSUMED besides: baffle thickness 0.01 m (two spacings; not in the seed).
# ASSUMED, as in three_layer_roll.yaml (see docs/theory.md section 1.2): tank 1.0 m long and
# 0.8 m tall, three 0.20 m layers, roll centre (where there is roll) at the middle of the
# bottom [0.5, 0.0] m, a two-period ramp, spacing 0.005 m, probes 0.01 m from the walls.
name: three-layer roll 3 deg with a 0.075 m baffle
tank:
  length_m: 1.0
  height_m: 0.8
  baffles:
    - {x_m: 0.5, height_m: 0.075, thickness_m: 0.01}
layers:
  - {fluid: dichloromethane, depth_m: 0.2}
  - {fluid: water, depth_m: 0.2}
  - {fluid: cyclohexane, depth_m: 0.2}
motion:
  - {dof: roll, amplitude_deg: 3.0, omega_rad_s: 1.83, phase_rad: 0.0, center_m: [0.5, 0.0]}
ramp: {periods: 2}
resolution: {spacing_m: 0.005}
time: {end_s: 30.0, probe_interval_s: 0.01, snapshot_interval_s: 0.5}
probes:
  - {name: FS_left, kind: elevation, x_m: 0.01, interface: free_surface}
  - {name: CW_left, kind: elevation, x_m: 0.01, interface: cyclohexane/water}
  - {name: WD_left, kind: elevation, x_m: 0.01, interface: water/dichloromethane}
  - {name: FS_right, kind: elevation, x_m: 0.99, interface: free_surface}
  - {name: CW_right, kind: elevation, x_m: 0.99, interface: cyclohexane/water}
  - {name: WD_right, kind: elevation, x_m: 0.99, interface: water/dichloromethane}
  - {name: P_bottom_left, kind: pressure, x_m: 0.01, y_m: 0.01}
  # The load on the tank about the roll centre, with the baffle's share; the peak pressure on
  # a 2 cm sensor at the foot of the left wall, over every step.
  - {name: L, kind: load, parts: [left, right, bottom, baffles]}
  - {name: P_wall_peak, kind: pressure, x_m: 0.0, y_m: 0.02, size_m: 0.02, statistic: max}
