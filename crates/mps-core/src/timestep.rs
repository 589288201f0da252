//! The time-step rule: fixed, or adaptive from a Courant number and the
//! viscous diffusion limit, with a cap.

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStepRule {
    /// A constant step, s.
    Fixed(f64),
    /// `dt = min(C l0 / U, K l0^2 / nu_max, dt_max)`.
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
        TimeStepRule::Adaptive { courant, viscous_number, dt_max }
    }
}

impl TimeStepRule {
    /// The step for the current state. `speed` is the velocity scale U: the
    /// largest fluid speed, floored by the free-fall speed of the fluid column
    /// so that a fluid at rest does not get a step too long to start moving.
    /// `kinematic_viscosity` is the largest nu = mu / rho, m^2/s.
    pub fn step(&self, spacing: f64, speed: f64, kinematic_viscosity: f64) -> f64 {
        match *self {
            TimeStepRule::Fixed(dt) => dt,
            TimeStepRule::Adaptive { courant, viscous_number, dt_max } => {
                let mut dt = dt_max;
                if speed > 0.0 {
                    dt = dt.min(courant * spacing / speed);
                }
                if kinematic_viscosity > 0.0 {
                    dt = dt.min(viscous_number * spacing * spacing / kinematic_viscosity);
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
        let rule = TimeStepRule::Adaptive { courant: 0.2, viscous_number: 0.125, dt_max: 1e-3 };
        assert!((rule.step(0.01, 2.0, 1e-6) - 1e-3).abs() < 1e-15);
        assert!((rule.step(0.01, 10.0, 1e-6) - 2e-4).abs() < 1e-15);
        assert!((rule.step(0.01, 1.0, 1.0) - 1.25e-5).abs() < 1e-15);
        assert_eq!(TimeStepRule::Fixed(1e-4).step(0.01, 100.0, 1.0), 1e-4);
    }
}
