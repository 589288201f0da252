# Three-layer sloshing under roll: case 1 of Wen, Zhao & Wan (2021), section 2.2, after the
# experiment of Molin, Remy, Audiffren et al. (ISOPE 2012).
#
# From the seed paper:
#   fluids, bottom to top: dichloromethane 1300 kg/m^3, water 1000, cyclohexane 780 (Table 2;
#     viscosities read as Pa s, the table's m^2/s heading is a typo; slosh/case/fluids.py);
#   excitation: roll 1 deg at 1.83 rad/s (the figure captions; the text swaps cases 1 and 2),
#     close to the first internal mode of the middle layer;
#   elevations of the free surface (FS) and of the cyclohexane/water (CW) and
#     water/dichloromethane (WD) interfaces at the left wall.
# ASSUMED (not stated in the paper; see docs/theory.md section 1.2):
#   tank length 1.0 m and three 0.20 m layers (the only geometry that puts both 1.83 and
#     3.62 rad/s on the in-phase internal modes: n = 1 at 1.869 rad/s, n = 3 at 3.623 rad/s);
#   tank height 0.8 m (any height that keeps the liquid off the lid);
#   roll centre at the middle of the bottom, [0.5, 0.0] m (linear theory then gives a steady
#     FS / CW / WD response of 3.8 / 42.4 / 37.9 mm at the left wall);
#   a two-period half-cosine ramp, spacing 0.005 m (40 particles per layer, about 27,000
#     particles in all), and the elevation probes 0.01 m (two spacings) from the left wall,
#     outside the first particle column's wall layer.
# The seed shows the interfaces still growing at 90 s (the beat period of the detuned forcing
# is about 160 s in linear theory).
name: three-layer roll (Molin tank, case 1)
tank: {length_m: 1.0, height_m: 0.8}
layers:
  - {fluid: dichloromethane, depth_m: 0.2}
  - {fluid: water, depth_m: 0.2}
  - {fluid: cyclohexane, depth_m: 0.2}
motion:
  - {dof: roll, amplitude_deg: 1.0, omega_rad_s: 1.83, phase_rad: 0.0, center_m: [0.5, 0.0]}
ramp: {periods: 2}
resolution: {spacing_m: 0.005}
time: {end_s: 90.0, probe_interval_s: 0.01, snapshot_interval_s: 0.5}
probes:
  - {name: FS_left, kind: elevation, x_m: 0.01, interface: free_surface}
  - {name: CW_left, kind: elevation, x_m: 0.01, interface: cyclohexane/water}
  - {name: WD_left, kind: elevation, x_m: 0.01, interface: water/dichloromethane}
  - {name: FS_right, kind: elevation, x_m: 0.99, interface: free_surface}
  - {name: CW_right, kind: elevation, x_m: 0.99, interface: cyclohexane/water}
  - {name: WD_right, kind: elevation, x_m: 0.99, interface: water/dichloromethane}
  - {name: P_bottom_left, kind: pressure, x_m: 0.01, y_m: 0.01}
