# The built-in example run by `slosh run` without a case file: a small 2-D dam break.
#
# The Martin & Moyce (1952) geometry of cases/dam_break.yaml (column a = 0.146 m wide and
# 2a tall, tank 4a long) at the coarse spacing a / 10 = 0.0146 m, so that it finishes in
# about a minute on two cores. The surge reaches the right wall near t = 0.28 s.
name: default dam break
tank: {length_m: 0.584, height_m: 0.3504}
blocks:
  - {fluid: water, x_m: [0.0, 0.146], y_m: [0.0, 0.292]}
resolution: {spacing_m: 0.0146}
time: {end_s: 1.0, probe_interval_s: 0.01, snapshot_interval_s: 0.05}
probes:
  - {name: front, kind: front}
  - {name: H_2a, kind: elevation, x_m: 0.292}
  - {name: P_right_wall, kind: pressure, x_m: 0.584, y_m: 0.02}
