# Two-layer sloshing of water under diesel: Wen, Zhao & Wan (2021), section 2.1, after the
# experiment and IVOF simulation of Xue, Zheng, Lin et al. (ISOPE 2013).
#
# From the seed paper: water 0.10 m under diesel 0.05 m (Table 1), spacing 0.002 m, wave
# probes at the middle and at the left and right walls, pressure probes on the right wall;
# excitation "roll with an amplitude of 0.01 m at 7.57 rad/s", read as a sway of 0.01 m since
# the amplitude is a length (docs/theory.md section 1.4).
# Fluid properties (slosh/case/fluids.py): the seed's diesel viscosity 4.5e-2 Pa s is about 10x a
# real diesel, so 4.5e-3 Pa s is assumed; its surface tension is a handbook value.
# ASSUMED (not in the paper; docs/theory.md section 1.1): tank length 0.57 m (Lin's
# sloshing tank; first barotropic mode 5.989 rad/s, so 7.57 rad/s forces off resonance and
# the signals beat with a period near 4 s); tank height 0.3 m; pressure probes at 0.02, 0.06
# and 0.12 m up the right wall; wall probes 0.004 m (two spacings) from the walls; a
# two-period ramp. Linear theory at the left wall: FS 19.1 mm, diesel/water 10.1 mm.
name: two-layer sway (Xue tank)
tank: {length_m: 0.57, height_m: 0.3}
layers:
  - {fluid: water, depth_m: 0.10}
  - {fluid: diesel, depth_m: 0.05}
motion:
  - {dof: sway, amplitude_m: 0.01, omega_rad_s: 7.57, phase_rad: 0.0}
ramp: {periods: 2}
resolution: {spacing_m: 0.002}
time: {end_s: 20.0, probe_interval_s: 0.005, snapshot_interval_s: 0.1}
probes:
  - {name: eta1_middle, kind: elevation, x_m: 0.285, interface: free_surface}
  - {name: eta2_left, kind: elevation, x_m: 0.004, interface: free_surface}
  - {name: eta3_right, kind: elevation, x_m: 0.566, interface: free_surface}
  - {name: DW_middle, kind: elevation, x_m: 0.285, interface: diesel/water}
  - {name: DW_left, kind: elevation, x_m: 0.004, interface: diesel/water}
  - {name: DW_right, kind: elevation, x_m: 0.566, interface: diesel/water}
  - {name: P1, kind: pressure, x_m: 0.57, y_m: 0.02}
  - {name: P2, kind: pressure, x_m: 0.57, y_m: 0.06}
  - {name: P3, kind: pressure, x_m: 0.57, y_m: 0.12}
