# Classic 2-D dam break (Martin & Moyce 1952, their 2-D column of aspect ratio 2).
#
# A water column of width a = 0.146 m and height 2a = 0.292 m stands against the left
# wall of a tank 4a = 0.584 m long. The tank height, 0.3504 m = 48 spacings, only has to
# hold the splash. Spacing a / 20 = 0.0073 m (20 x 40 particles in the column), a coarse
# resolution that still follows the measured surge front.
# The `front` probe gives the surge front x (the leading edge on the floor); compare x / a
# against T = t sqrt(2 g / a) with Martin & Moyce's data. The surge reaches the right wall
# near T = 3.2 (t = 0.28 s); the run continues through the run-up and the plunging wave.
# The other probes are indicative: the depth at x = 2a, and the pressure on the right wall
# 0.016 m above the floor (the impact).
name: dam break
tank: {length_m: 0.584, height_m: 0.3504}
blocks:
  - {fluid: water, x_m: [0.0, 0.146], y_m: [0.0, 0.292]}
resolution: {spacing_m: 0.0073}
time: {end_s: 1.0, probe_interval_s: 0.005, snapshot_interval_s: 0.05}
probes:
  - {name: front, kind: front}
  - {name: H_2a, kind: elevation, x_m: 0.292}
  - {name: P_right_wall, kind: pressure, x_m: 0.584, y_m: 0.016}
