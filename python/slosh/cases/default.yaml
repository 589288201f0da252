# The built-in example run by `slosh run` without a case file: a small 2-D dam break.
#
# The Martin & Moyce (1952) geometry of cases/dam_break.yaml (column a = 0.146 m wide and
# 2a tall, tank 4a long) at its coarse spacing a / 20 = 0.0073 m. The surge reaches the
# right wall near t = 0.28 s, runs up it and falls back as a plunging wave; 2 s of it take
# about a minute on two cores.
name: default dam break
tank: {length_m: 0.584, height_m: 0.3504}
blocks:
  - {fluid: water, x_m: [0.0, 0.146], y_m: [0.0, 0.292]}
resolution: {spacing_m: 0.0073}
time: {end_s: 2.0, probe_interval_s: 0.01, snapshot_interval_s: 0.05}
probes:
  - {name: front, kind: front}
  - {name: H_2a, kind: elevation, x_m: 0.292}
  - {name: P_right_wall, kind: pressure, x_m: 0.584, y_m: 0.016}
