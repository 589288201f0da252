//! Prescribed motion of the tank: harmonic sway, heave and roll, a tabulated
//! ship motion, applied together and optionally ramped in. The simulation
//! runs in the tank-fixed frame; [`frame`] turns the kinematics into the
//! body force that frame feels.
//!
//! A point `r` fixed in the tank (tank-frame coordinates, equal to the
//! inertial ones at rest) is at `x(t) = D(t) + c + R(theta(t)) (r - c)`,
//! where `D = (x, y)` is the displacement of the sway and heave components
//! and of the table, `theta` the counter-clockwise roll angle, and `c` the
//! roll centre. Every harmonic component is `A sin(omega t + phase)`.

pub mod frame;
pub mod spline;

use crate::error::MpsError;
use spline::{CubicSpline, Derivatives};

/// Degree of freedom of a harmonic component.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dof {
    /// Horizontal displacement, m.
    Sway,
    /// Vertical displacement, m.
    Heave,
    /// Rotation about the roll centre, rad, counter-clockwise positive.
    Roll,
}

/// One component `amplitude sin(omega t + phase)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    pub dof: Dof,
    /// m for sway and heave, rad for roll.
    pub amplitude: f64,
    /// rad/s.
    pub omega: f64,
    /// rad.
    pub phase: f64,
}

impl Harmonic {
    fn at(&self, t: f64) -> Derivatives {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        let a = self.amplitude;
        Derivatives { value: a * s, rate: a * self.omega * c, acceleration: -a * self.omega * self.omega * s }
    }
}

/// A tabulated motion: natural cubic splines of the displacement and angle
/// columns that the table has.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionTable {
    x: Option<CubicSpline>,
    y: Option<CubicSpline>,
    theta: Option<CubicSpline>,
}

impl MotionTable {
    /// A table of times `t` (s, strictly increasing, two or more) and any of
    /// the displacement columns `x`, `y` (m) and the angle `theta` (rad).
    pub fn new(t: &[f64], x: Option<&[f64]>, y: Option<&[f64]>, theta: Option<&[f64]>) -> Result<Self, MpsError> {
        let invalid = |m: &str| Err(MpsError::InvalidInput(format!("motion table: {m}")));
        if t.len() < 2 || !t.iter().all(|v| v.is_finite()) || t.windows(2).any(|w| w[1] <= w[0]) {
            return invalid("t_s needs two or more finite, strictly increasing times");
        }
        let spline = |name: &str, column: Option<&[f64]>| -> Result<Option<CubicSpline>, MpsError> {
            match column {
                None => Ok(None),
                Some(c) if c.len() == t.len() && c.iter().all(|v| v.is_finite()) => Ok(Some(CubicSpline::new(t, c))),
                Some(_) => Err(MpsError::InvalidInput(format!("motion table: {name} needs one finite value per time"))),
            }
        };
        let table = Self { x: spline("x_m", x)?, y: spline("y_m", y)?, theta: spline("theta_rad", theta)? };
        if table.x.is_none() && table.y.is_none() && table.theta.is_none() {
            return invalid("needs one or more of x_m, y_m, theta_rad");
        }
        Ok(table)
    }
}

/// Displacement and angle of the tank with their first two time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kinematics {
    /// Horizontal displacement of the roll centre, m.
    pub x: Derivatives,
    /// Vertical displacement of the roll centre, m.
    pub y: Derivatives,
    /// Roll angle, rad, counter-clockwise positive.
    pub theta: Derivatives,
}

/// The whole prescribed motion.
#[derive(Clone, Debug, PartialEq)]
pub struct TankMotion {
    pub harmonics: Vec<Harmonic>,
    pub table: Option<MotionTable>,
    /// Roll centre in the tank frame, m.
    pub center: [f64; 2],
    /// Length of the half-cosine ramp `(1 - cos(pi t / T)) / 2` that
    /// multiplies the whole motion, s; 0 for none. A sudden start excites
    /// every mode of the tank; the ramp lets the forced response build up.
    pub ramp_duration: f64,
}

impl TankMotion {
    /// Checks every number; the error names the bad one.
    pub fn validate(&self) -> Result<(), MpsError> {
        let require = |ok: bool, m: String| if ok { Ok(()) } else { Err(MpsError::InvalidInput(m)) };
        for (k, h) in self.harmonics.iter().enumerate() {
            require(h.amplitude.is_finite(), format!("motion[{k}].amplitude: must be finite"))?;
            require(h.omega.is_finite() && h.omega >= 0.0, format!("motion[{k}].omega_rad_s: must be finite and >= 0"))?;
            require(h.phase.is_finite(), format!("motion[{k}].phase_rad: must be finite"))?;
        }
        require(self.center.iter().all(|c| c.is_finite()), "motion.center_m: must be finite".into())?;
        require(self.ramp_duration.is_finite() && self.ramp_duration >= 0.0, "ramp.duration_s: must be >= 0".into())
    }

    /// The tank's kinematics at time `t`, s.
    pub fn at(&self, t: f64) -> Kinematics {
        let mut k = Kinematics::default();
        for h in &self.harmonics {
            let channel = match h.dof {
                Dof::Sway => &mut k.x,
                Dof::Heave => &mut k.y,
                Dof::Roll => &mut k.theta,
            };
            add(channel, h.at(t));
        }
        if let Some(table) = &self.table {
            for (channel, spline) in [(&mut k.x, &table.x), (&mut k.y, &table.y), (&mut k.theta, &table.theta)] {
                if let Some(s) = spline {
                    add(channel, s.at(t));
                }
            }
        }
        let r = self.ramp(t);
        Kinematics { x: ramped(r, k.x), y: ramped(r, k.y), theta: ramped(r, k.theta) }
    }

    /// The ramp factor and its derivatives.
    fn ramp(&self, t: f64) -> Derivatives {
        let duration = self.ramp_duration;
        if duration <= 0.0 || t >= duration {
            return Derivatives { value: 1.0, ..Derivatives::default() };
        }
        if t <= 0.0 {
            return Derivatives::default();
        }
        let w = std::f64::consts::PI / duration;
        let (s, c) = (w * t).sin_cos();
        Derivatives { value: 0.5 * (1.0 - c), rate: 0.5 * w * s, acceleration: 0.5 * w * w * c }
    }
}

fn add(sum: &mut Derivatives, d: Derivatives) {
    sum.value += d.value;
    sum.rate += d.rate;
    sum.acceleration += d.acceleration;
}

/// The product of the ramp `r` and a motion `q`, by the product rule.
fn ramped(r: Derivatives, q: Derivatives) -> Derivatives {
    Derivatives {
        value: r.value * q.value,
        rate: r.rate * q.value + r.value * q.rate,
        acceleration: r.acceleration * q.value + 2.0 * r.rate * q.rate + r.value * q.acceleration,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sway_and_roll(ramp_duration: f64) -> TankMotion {
        TankMotion {
            harmonics: vec![
                Harmonic { dof: Dof::Sway, amplitude: 0.01, omega: 3.62, phase: 0.3 },
                Harmonic { dof: Dof::Roll, amplitude: 1f64.to_radians(), omega: 1.83, phase: 0.0 },
            ],
            table: None,
            center: [0.5, 0.0],
            ramp_duration,
        }
    }

    #[test]
    fn harmonic_components_are_a_sin_omega_t_plus_phase() {
        let k = sway_and_roll(0.0).at(0.7);
        assert!((k.x.value - 0.01 * (3.62f64 * 0.7 + 0.3).sin()).abs() < 1e-15);
        assert!((k.theta.acceleration + 1f64.to_radians() * 1.83 * 1.83 * (1.83f64 * 0.7).sin()).abs() < 1e-15);
        assert_eq!(k.y, Derivatives::default());
    }

    #[test]
    fn the_ramp_starts_from_rest_and_derivatives_are_consistent() {
        let motion = sway_and_roll(2.0);
        assert_eq!(motion.at(0.0), Kinematics::default());
        assert_eq!(motion.at(2.5), sway_and_roll(0.0).at(2.5));
        let h = 1e-5;
        for t in [0.4, 1.1, 1.9] {
            let (lo, mid, hi) = (motion.at(t - h), motion.at(t), motion.at(t + h));
            for (l, m, u) in [(lo.x, mid.x, hi.x), (lo.theta, mid.theta, hi.theta)] {
                assert!(((u.value - l.value) / (2.0 * h) - m.rate).abs() < 1e-8, "rate at {t}");
                assert!(((u.rate - l.rate) / (2.0 * h) - m.acceleration).abs() < 1e-7, "acceleration at {t}");
            }
        }
    }

    #[test]
    fn a_table_adds_to_the_harmonics() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let table = MotionTable::new(&t, Some(&[0.0, 0.1, 0.2, 0.3]), None, None).unwrap();
        let motion = TankMotion { table: Some(table), ..sway_and_roll(0.0) };
        let alone = sway_and_roll(0.0).at(1.5);
        assert!((motion.at(1.5).x.value - alone.x.value - 0.15).abs() < 1e-12);
        assert_eq!(motion.at(1.5).theta, alone.theta);
    }

    #[test]
    fn bad_tables_and_numbers_are_refused() {
        assert!(MotionTable::new(&[0.0, 0.0], Some(&[0.0, 1.0]), None, None).is_err());
        assert!(MotionTable::new(&[0.0, 1.0], Some(&[0.0]), None, None).is_err());
        assert!(MotionTable::new(&[0.0, 1.0], None, None, None).is_err());
        let mut motion = sway_and_roll(1.0);
        motion.harmonics[1].omega = f64::NAN;
        assert!(motion.validate().unwrap_err().to_string().contains("motion[1].omega_rad_s"));
    }
}
