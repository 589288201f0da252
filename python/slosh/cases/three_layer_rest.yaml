# Three stratified liquids at rest: the hydrostatic check of the multiphase pressure solve.
#
# Densities 1300 / 1000 / 780 kg/m^3 bottom to top (dichloromethane, water, cyclohexane), the
# seed paper's three-layer stack (Wen, Zhao & Wan 2021; values in slosh/case/fluids.py), scaled down
# to 0.05 m per layer in a 0.2 m x 0.2 m tank so that it runs in about a minute at spacing
# 0.005 m (10 particles over each layer, 40 across the tank).
# Theory: gauge pressure p(y) = sum over the layers above y of rho_i g h_i, with g = 9.81 m/s^2:
#   at the cyclohexane/water interface, y = 0.10 m:       780 * 9.81 * 0.05 =  382.59 Pa
#   at the water/dichloromethane interface, y = 0.05 m:  382.59 + 1000 * 9.81 * 0.05 =  873.09 Pa
#   near the bottom, y = 0.01 m (2 spacings up): 873.09 + 1300 * 9.81 * 0.04 = 1383.21 Pa
# The probe points lie midway between lattice rows and columns. A probe fits the pressures of
# the phase at its point (radius 2 spacings) and so does not average across the kink of p(y)
# at an interface (a plain average there reads 0.6% at y = 0.05 m and 1.0% at y = 0.10 m
# above the interface value on the rest lattice). The regression test averages the last second of 3 s (the start-up transient, the
# particles settling under gravity, decays in the first); the interfaces should stay within
# one spacing of their rest heights and no particle should cross them.
name: three-layer rest
tank: {length_m: 0.2, height_m: 0.2}
layers:
  - {fluid: dichloromethane, depth_m: 0.05}
  - {fluid: water, depth_m: 0.05}
  - {fluid: cyclohexane, depth_m: 0.05}
resolution: {spacing_m: 0.005}
time: {end_s: 3.0, probe_interval_s: 0.01, snapshot_interval_s: 0.5}
probes:
  - {name: P_bottom, kind: pressure, x_m: 0.1, y_m: 0.01}
  - {name: P_WD, kind: pressure, x_m: 0.1, y_m: 0.05}
  - {name: P_CW, kind: pressure, x_m: 0.1, y_m: 0.1}
  - {name: WD_mid, kind: elevation, x_m: 0.1, interface: water/dichloromethane}
  - {name: CW_mid, kind: elevation, x_m: 0.1, interface: cyclohexane/water}
  - {name: WD_left, kind: elevation, x_m: 0.0125, interface: water/dichloromethane}
  - {name: CW_left, kind: elevation, x_m: 0.0125, interface: cyclohexane/water}
  - {name: FS_mid, kind: elevation, x_m: 0.1}
