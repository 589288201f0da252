# Still water at rest: the hydrostatic check of the pressure solve and the walls.
#
# 0.3 m of water in a 0.4 m x 0.5 m tank, spacing 0.01 m (30 particles over the depth).
# Theory: gauge pressure p = rho g (h - y). The bottom probes sit at y = 0.02 m, so
# p = 1000 * 9.81 * (0.30 - 0.02) = 2746.8 Pa. The probe points lie midway between
# lattice rows and columns, so their averaging disc (radius 2 spacings) is symmetric.
# 2.5 s lets the start-up transient (the particles settle under gravity) decay; the
# regression test averages the last second. The free surface should stay at rest.
name: hydrostatic
tank: {length_m: 0.4, height_m: 0.5}
layers:
  - {fluid: water, depth_m: 0.3}
resolution: {spacing_m: 0.01}
time: {end_s: 2.5, probe_interval_s: 0.01, snapshot_interval_s: 0.5}
probes:
  - {name: P_bottom_mid, kind: pressure, x_m: 0.2, y_m: 0.02}
  - {name: P_bottom_left, kind: pressure, x_m: 0.05, y_m: 0.02}
  - {name: P_mid_depth, kind: pressure, x_m: 0.2, y_m: 0.15}
  - {name: FS_mid, kind: elevation, x_m: 0.2}
