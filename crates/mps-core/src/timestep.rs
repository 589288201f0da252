//! The time-step rule: fixed, or adaptive from a Courant number, the viscous
//! diffusion limit and the capillary-wave limit, with a cap, and optionally an
//! acceleration limit in place of the free-fall floor.

/// C_s of the capillary limit `dt <= C_s sqrt(rho_ab l0^3 / (2 pi sigma_ab))`
/// (Brackbill, Kothe & Zemach 1992, with Morris's 2000 factor 0.25 for
/// particles), rho_ab the mean density of the pair (half the liquid's against
/// air): the explicit surface force resolves the shortest capillary wave of
/// the lattice only on steps below it (docs/stabilisation.md, "The capillary
/// limit of the step").
pub const CAPILLARY_NUMBER: f64 = 0.25;

/// The share of the per-unit-time scheme's adaptive step, less its capillary
/// limit, that [`lattice_time`] is. Above 1, the scheme's own adaptive steps
/// carry part of the lattice-scale error (1 - 1 / share of it at a step of
/// the rule), so that the internal wave's energy is not taken per step where
/// the resolution shortens the step: at 0.5, where no adaptive step carried
/// any, the internal decay at 16 per layer read a damping ratio of 0.016
/// (issue 16's limit 0.01, laminar 0.0045) and 0.002 at 2. At 2 the coarse
/// hydrostatic stack of `slosh validate` (5 per layer) reads its
/// cyclohexane-water pressure +2.6% (limit 3%) once the free surface's
/// neighbourhood is left whole (+3.3% without; docs/stabilisation.md).
pub const LATTICE_TIME_SHARE: f64 = 2.0;

/// The share of the capillary limit ([`CAPILLARY_NUMBER`]) that
/// [`lattice_time`] is at most. That limit is the explicit surface force's
/// stability limit, not a share of a flow's time: a tense interface's lattice
/// moves on each such step, so a step of it projects all of the error. At
/// [`LATTICE_TIME_SHARE`] instead, the Laplace drop of
/// `tests/physics/test_laplace.py` read its jump -20% (limit 10%, snapshot scatter
/// 11 Pa against the jump's 4.4 Pa).
pub const CAPILLARY_LATTICE_SHARE: f64 = 0.5;

/// The adaptive rule of the per-unit-time scheme, without its cap: the
/// default Courant and viscous numbers and the acceleration number the
/// front-end sets (`slosh.scene.PER_UNIT_TIME_STEP`).
const SCHEME_RULE: TimeStepRule = TimeStepRule::Adaptive {
    courant: TimeStepRule::DEFAULT_ADAPTIVE.0,
    viscous_number: TimeStepRule::DEFAULT_ADAPTIVE.1,
    dt_max: f64::INFINITY,
    acceleration_number: Some(0.25),
};

/// The lattice's response time, s: [`LATTICE_TIME_SHARE`] of the step the
/// per-unit-time scheme's adaptive rule gives the present state (arguments
/// as in [`TimeStepRule::step`], the speed not floored) without its capillary
/// limit, and at most [`CAPILLARY_LATTICE_SHARE`] of that limit: the time in
/// which the flow's speed, its accelerations (an impact's pressure among
/// them), viscosity or the shortest capillary wave rearrange the lattice. The
/// time of [`crate::pressure::DivergenceRelaxation::Lattice`]: a step shorter than
/// it (a fixed step, a smaller Courant or acceleration number, the scheme's
/// own step) leaves the next step part of the lattice-scale error.
pub fn lattice_time(spacing: f64, speed: f64, kinematic_viscosity: f64, acceleration: f64, tension_per_density: f64) -> f64 {
    let flow = LATTICE_TIME_SHARE * SCHEME_RULE.step(spacing, speed, kinematic_viscosity, acceleration, 0.0);
    if tension_per_density > 0.0 {
        flow.min(CAPILLARY_LATTICE_SHARE * capillary_limit(spacing, tension_per_density))
    } else {
        flow
    }
}

/// The step the per-unit-time scheme's adaptive rule gives the present state
/// (arguments as in [`TimeStepRule::step`], the speed not floored): the
/// longest step the flow's own speed, acceleration, viscosity and tension
/// allow, against which a fixed step is checked.
pub fn stable_step(spacing: f64, speed: f64, kinematic_viscosity: f64, acceleration: f64, tension_per_density: f64) -> f64 {
    SCHEME_RULE.step(spacing, speed, kinematic_viscosity, acceleration, tension_per_density)
}

/// C_a sqrt(l0 / |a|): the step in which |a| moves a particle from rest by C_a^2 l0 / 2.
fn acceleration_limit(c_a: f64, spacing: f64, acceleration: f64) -> f64 {
    c_a * (spacing / acceleration).sqrt()
}

/// K l0^2 / nu: explicit viscous diffusion across a spacing.
fn viscous_limit(viscous_number: f64, spacing: f64, kinematic_viscosity: f64) -> f64 {
    viscous_number * spacing * spacing / kinematic_viscosity
}

/// See [`CAPILLARY_NUMBER`].
fn capillary_limit(spacing: f64, tension_per_density: f64) -> f64 {
    CAPILLARY_NUMBER * (spacing.powi(3) / (2.0 * std::f64::consts::PI * tension_per_density)).sqrt()
}

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStepRule {
    /// A constant step, s.
    Fixed(f64),
    /// `dt = min(C l0 / U, K l0^2 / nu_max, dt_max)`, under surface tension
    /// also the capillary limit of [`CAPILLARY_NUMBER`], and with an
    /// acceleration number C_a also `C_a sqrt(l0 / |a|_max)`.
    Adaptive {
        /// Courant number C. 0.15: the 2-D dam break of `tests/dam_break.rs`
        /// at a/20 blows up near the left wall at t = 0.22 s with 0.2 and runs
        /// 2 s cleanly with 0.15 (and 0.1); particles must not cross a large
        /// part of the kernel per step.
        courant: f64,
        /// Viscous number K; 0.125 bounds explicit viscous diffusion in 2-D.
        viscous_number: f64,
        /// Largest step allowed, s.
        dt_max: f64,
        /// C_a of the acceleration limit `dt <= C_a sqrt(l0 / |a|_max)`, |a|
        /// the larger of a fluid particle's body force per unit mass (gravity
        /// and the tank's fictitious forces) and its acceleration under that
        /// force and the pressure: a particle starting from rest then moves
        /// C_a^2 l0 / 2 in a step, an impact's pressure shortens the step as
        /// it strikes, and the shortest gravity wave of the lattice (k = pi /
        /// l0, period 2 pi sqrt(l0 / (pi g)) = 3.5 sqrt(l0 / g)) takes 3.5 /
        /// C_a steps. With it the speed U is the
        /// flow's own, so the step follows the flow; without it (`None`) U is
        /// floored by the free-fall speed of the whole column, which pins the
        /// step of a slow flow far below what the flow needs.
        acceleration_number: Option<f64>,
    },
}

impl TimeStepRule {
    /// The default adaptive rule's Courant number, viscous number and cap (s);
    /// see the fields of [`TimeStepRule::Adaptive`] for why.
    pub const DEFAULT_ADAPTIVE: (f64, f64, f64) = (0.15, 0.125, 1e-3);
}

impl Default for TimeStepRule {
    fn default() -> Self {
        let (courant, viscous_number, dt_max) = Self::DEFAULT_ADAPTIVE;
        TimeStepRule::Adaptive { courant, viscous_number, dt_max, acceleration_number: None }
    }
}

impl TimeStepRule {
    /// Whether the step is limited by the fluid's acceleration (an adaptive
    /// rule with an acceleration number), which then has to be computed.
    pub fn limits_acceleration(&self) -> bool {
        matches!(self, TimeStepRule::Adaptive { acceleration_number: Some(_), .. })
    }

    /// Whether the speed scale is floored by the column's free-fall speed:
    /// for the adaptive rule without an acceleration limit.
    pub fn floors_speed(&self) -> bool {
        matches!(self, TimeStepRule::Adaptive { acceleration_number: None, .. })
    }

    /// The step for the current state. `speed` is the velocity scale U: the
    /// largest fluid speed, floored by the caller with the free-fall speed of
    /// the fluid column where [`Self::floors_speed`] says so, so that a fluid
    /// at rest does not get a step too long to start moving.
    /// `kinematic_viscosity` is the largest nu = mu / rho, m^2/s,
    /// `acceleration` the largest acceleration |a| of the fluid, m/s^2, and
    /// `tension_per_density` the largest sigma_ab / rho_ab of the surface
    /// tension, m^3/s^2 (0 without it; see [`CAPILLARY_NUMBER`]).
    pub fn step(&self, spacing: f64, speed: f64, kinematic_viscosity: f64, acceleration: f64, tension_per_density: f64) -> f64 {
        match *self {
            TimeStepRule::Fixed(dt) => dt,
            TimeStepRule::Adaptive { courant, viscous_number, dt_max, acceleration_number } => {
                let mut dt = dt_max;
                if let Some(c_a) = acceleration_number.filter(|_| acceleration > 0.0) {
                    dt = dt.min(acceleration_limit(c_a, spacing, acceleration));
                }
                if speed > 0.0 {
                    dt = dt.min(courant * spacing / speed);
                }
                if kinematic_viscosity > 0.0 {
                    dt = dt.min(viscous_limit(viscous_number, spacing, kinematic_viscosity));
                }
                if tension_per_density > 0.0 {
                    dt = dt.min(capillary_limit(spacing, tension_per_density));
                }
                dt
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adaptive_step_takes_the_tightest_limit() {
        let rule = TimeStepRule::Adaptive { courant: 0.2, viscous_number: 0.125, dt_max: 1e-3, acceleration_number: None };
        assert!((rule.step(0.01, 2.0, 1e-6, 9.81, 0.0) - 1e-3).abs() < 1e-15);
        assert!((rule.step(0.01, 10.0, 1e-6, 9.81, 0.0) - 2e-4).abs() < 1e-15);
        assert!((rule.step(0.01, 1.0, 1.0, 9.81, 0.0) - 1.25e-5).abs() < 1e-15);
        assert_eq!(TimeStepRule::Fixed(1e-4).step(0.01, 100.0, 1.0, 9.81, 1.0), 1e-4);
        assert!(rule.floors_speed() && !rule.limits_acceleration());
        assert!(!TimeStepRule::Fixed(1e-4).limits_acceleration());
    }

    #[test]
    fn the_acceleration_limit_lets_a_slow_flow_take_the_step_its_waves_allow() {
        let rule = TimeStepRule::Adaptive { courant: 0.15, viscous_number: 0.125, dt_max: 0.02, acceleration_number: Some(0.25) };
        assert!(!rule.floors_speed() && rule.limits_acceleration());
        // At rest only gravity limits it: 0.25 sqrt(0.01 / 9.81) = 7.98 ms.
        let dt = rule.step(0.01, 0.0, 1e-6, 9.81, 0.0);
        assert!((dt - 0.25 * (0.01f64 / 9.81).sqrt()).abs() < 1e-15, "{dt}");
        // A particle released from rest moves C_a^2 l0 / 2 in that step.
        assert!((0.5 * 9.81 * dt * dt - 0.25f64.powi(2) * 0.01 / 2.0).abs() < 1e-15);
        // A fast flow is held by its Courant number as before.
        assert!((rule.step(0.01, 1.0, 1e-6, 9.81, 0.0) - 1.5e-3).abs() < 1e-15);
    }

    #[test]
    fn the_lattice_time_is_twice_the_scheme_s_step_and_follows_the_flow() {
        let rule = TimeStepRule::Adaptive { courant: 0.15, viscous_number: 0.125, dt_max: 0.02, acceleration_number: Some(0.25) };
        let (l0, nu) = (0.00625, 1e-6);
        // At rest: twice 0.25 sqrt(l0 / g), the scheme's step.
        assert_eq!(lattice_time(l0, 0.0, nu, 9.81, 0.0), 2.0 * rule.step(l0, 0.0, nu, 9.81, 0.0));
        assert!((lattice_time(l0, 0.0, nu, 9.81, 0.0) - 0.5 * (l0 / 9.81f64).sqrt()).abs() < 1e-15);
        // An impact's pressure at 16 g: a quarter of the time; a fast flow: its Courant time.
        assert!((lattice_time(l0, 0.0, nu, 16.0 * 9.81, 0.0) - 0.25 * lattice_time(l0, 0.0, nu, 9.81, 0.0)).abs() < 1e-15);
        assert!((lattice_time(l0, 2.0, nu, 9.81, 0.0) - 2.0 * 0.15 * l0 / 2.0).abs() < 1e-15);
        // A liquid of 3 Pa s and 1220 kg/m^3 diffuses across the spacing first (2 ms against 6.3).
        assert!((lattice_time(l0, 0.0, 3.0 / 1220.0, 9.81, 0.0) - 2.0 * 0.125 * l0 * l0 * 1220.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn under_surface_tension_the_lattice_time_is_at_most_half_the_capillary_limit() {
        // Water against water at 0.05 N/m, l0 = 1 mm: the capillary limit 0.446 ms rules the step,
        // and a step of it projects all of the lattice-scale error.
        let (l0, tension) = (1e-3, 0.05 / 1000.0);
        let theta = lattice_time(l0, 0.0, 1e-6, 9.81, tension);
        assert!((theta - 0.5 * capillary_limit(l0, tension)).abs() < 1e-15, "{theta}");
        assert!(theta < SCHEME_RULE.step(l0, 0.0, 1e-6, 9.81, tension));
        // A weak tension leaves the flow's time: 2 x 0.25 sqrt(l0 / g).
        assert_eq!(lattice_time(l0, 0.0, 1e-6, 9.81, 1e-9), lattice_time(l0, 0.0, 1e-6, 9.81, 0.0));
    }

    #[test]
    fn surface_tension_holds_the_step_to_the_shortest_capillary_wave() {
        let rule = TimeStepRule::Adaptive { courant: 0.15, viscous_number: 0.125, dt_max: 0.02, acceleration_number: Some(0.25) };
        // Water against water at 0.05 N/m, l0 = 1 mm: 0.25 sqrt(1e-9 / (2 pi 5e-5)) = 0.446 ms.
        let dt = rule.step(1e-3, 0.0, 1e-6, 9.81, 0.05 / 1000.0);
        assert!((dt - 4.46e-4).abs() < 1e-6, "{dt}");
        // Without tension the gravity limit holds: 0.25 sqrt(1e-3 / 9.81) = 2.52 ms.
        assert!(rule.step(1e-3, 0.0, 1e-6, 9.81, 0.0) > 2.5e-3);
    }
}
