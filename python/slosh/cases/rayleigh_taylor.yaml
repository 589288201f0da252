# Rayleigh-Taylor instability: heavy fluid over light, with a small standing-wave perturbation
# of the interface; the early growth rate against linear theory (docs/theory.md section 3.4).
#
# The Grenier-type set-up of docs/theory.md 3.4, in SI units with g = 1 m/s^2 so the numbers are
# its dimensionless ones:
#   wavelength 1 m: the tank is 1 m long and the wave is its mode 2, cos(2 pi x / L), so
#     k = 2 pi rad/m (a crest at each wall, a trough mid-tank);
#   densities 1.0 (light, below) and 1.8 kg/m^3 (heavy, above): Atwood number
#     A = (1.8 - 1) / (1.8 + 1) = 0.2857;
#   equal kinematic viscosity nu = 1/420 m^2/s (Re = sqrt(g lambda^3) / nu = 420): dynamic
#     viscosities 1.0/420 and 1.8/420 Pa s;
#   no surface tension (both fluids 0 against air, so the pair's tension is 0 and the
#     surface-tension model stays off).
# Theory, growth rate n of a(t) = a0 cosh(n t) from rest (docs/theory.md 3.4, semi-infinite fluids):
#   inviscid n = sqrt(A g k) = 1.3398 1/s; exact viscous (Chandrasekhar's relation) 1.1446 1/s.
#   Finite layers: each 0.5 m deep, k h = pi; between rigid walls the inviscid n changes by the
#   factor coth(pi)^(-1/2), -0.19%; the free surface above the heavy layer couples through
#   exp(-2 k h) = 0.2%. The side walls are no-slip; their Stokes layers, sqrt(nu / n) = 0.045 m
#   thick, slow the growth by a few % (the standing-wave estimate sqrt(nu n / 2) / L, 3%).
# Perturbation 0.025 m = lambda / 40 (k a0 = 0.16): at least one spacing, so the lattice holds
#   it (a smaller wave moves no particle); it is the light layer's wave, whose top is the
#   interface. Mode 2 puts the probe `mid` at a trough, half a wavelength from the walls.
# 0.1 m of air under the lid: a tank filled to the lid would leave the pressure solve without
#   a free surface to fix the pressure level.
# Spacing 0.025 m: 40 particles per wavelength (docs/theory.md 3.4 asks for at least 20).
# Time step: the default cap of 1 ms is lifted to 10 ms so that the Courant limit
#   0.15 l0 / U (U floored by the free-fall speed of the fluid column, about 1.5 m/s) sets it,
#   2.5 ms: with g = 1 the flow is slow, and the cap would only add steps.
# XSPH velocity smoothing is off: at its default (epsilon = 0.2 per step) it acts on the
#   interface's shear layer as a viscosity epsilon lambda / (4 dt), with the MPS lambda =
#   1.39 l0^2 of r_e = 2.1 l0: 0.017 m^2/s = 7 nu at this spacing and dt = 2.5 ms (19 nu at
#   dt = 1 ms, since it acts per step), and it cuts the measured growth rate by a fifth (by
#   nearly half at dt = 1 ms); tests/physics/test_rayleigh_taylor.py measures it.
# End 1.5 s: the wave grows to k a = 0.5 by then, the end of the linear window.
name: rayleigh-taylor
tank: {length_m: 1.0, height_m: 1.1}
layers:
  - {fluid: light, depth_m: 0.5, wave: {mode: 2, amplitude_m: 0.025}}
  - {fluid: heavy, depth_m: 0.5}
fluids:
  light: {density_kg_m3: 1.0, viscosity_pa_s: 0.002380952380952381, surface_tension_n_m: 0.0}
  heavy: {density_kg_m3: 1.8, viscosity_pa_s: 0.004285714285714286, surface_tension_n_m: 0.0}
resolution: {spacing_m: 0.025}
time: {end_s: 1.5, probe_interval_s: 0.01, snapshot_interval_s: 0.05}
physics: {gravity_m_s2: 1.0, velocity_smoothing_epsilon: 0.0}
solver: {time_step: {dt_max_s: 0.01}}
probes:
  - {name: mid, kind: elevation, x_m: 0.5, interface: heavy/light}
  - {name: left, kind: elevation, x_m: 0.0, interface: heavy/light}
