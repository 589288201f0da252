//! The body force per unit mass in the tank-fixed frame: gravity seen from
//! the moving tank plus the fictitious forces of its motion.
//!
//! With `D` the displacement of the roll centre `c`, `theta` the roll angle,
//! `Omega = theta'` and `alpha = theta''`, a particle at `r` moving at `u`
//! relative to the tank accelerates relative to it by
//!
//! `a = R(theta)^T (g - D'') - alpha e_z x (r - c) - Omega e_z x (Omega e_z x (r - c)) - 2 Omega e_z x u + F / rho`:
//!
//! gravity rotated into the tank frame less the translational acceleration,
//! then the Euler, centrifugal and Coriolis terms. In 2-D, `e_z x v` is
//! `(-v_y, v_x)` and the centrifugal term is `+Omega^2 (r - c)`.

use super::Kinematics;

/// The tank frame's body force at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyForce {
    /// `R^T (g - D'')`, m/s^2: the part that is the same everywhere.
    uniform: [f64; 2],
    /// Angular velocity, rad/s.
    omega: f64,
    /// Angular acceleration, rad/s^2.
    alpha: f64,
    /// Roll centre, m.
    center: [f64; 2],
}

impl BodyForce {
    /// Gravity alone: the tank at rest.
    pub fn still(gravity: [f64; 2]) -> Self {
        Self { uniform: gravity, omega: 0.0, alpha: 0.0, center: [0.0; 2] }
    }

    /// The body force of a tank moving with `k` about roll centre `center`
    /// under inertial gravity `gravity`.
    pub fn of_tank(gravity: [f64; 2], k: &Kinematics, center: [f64; 2]) -> Self {
        let (s, c) = k.theta.value.sin_cos();
        let (gx, gy) = (gravity[0] - k.x.acceleration, gravity[1] - k.y.acceleration);
        Self { uniform: [c * gx + s * gy, -s * gx + c * gy], omega: k.theta.rate, alpha: k.theta.acceleration, center }
    }

    /// Acceleration at `r` of fluid at rest in the tank, m/s^2: all but the
    /// Coriolis term. The walls are at rest in this frame, so this is also
    /// what the wall boundary conditions balance.
    #[inline]
    pub fn at(&self, r: [f64; 2]) -> [f64; 2] {
        let d = [r[0] - self.center[0], r[1] - self.center[1]];
        let w2 = self.omega * self.omega;
        [self.uniform[0] + self.alpha * d[1] + w2 * d[0], self.uniform[1] - self.alpha * d[0] + w2 * d[1]]
    }

    /// The Coriolis acceleration `-2 Omega e_z x u` of fluid moving at `u`, m/s^2.
    #[inline]
    pub fn coriolis(&self, u: [f64; 2]) -> [f64; 2] {
        [2.0 * self.omega * u[1], -2.0 * self.omega * u[0]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::{Dof, Harmonic, TankMotion};

    /// A body in free fall seen from a tank that sways, heaves and rolls
    /// hard: its tank-frame acceleration, by finite differences of its
    /// tank-frame path, must be the body force plus the Coriolis term.
    #[test]
    fn free_fall_seen_from_the_moving_tank() {
        let motion = TankMotion {
            harmonics: vec![
                Harmonic { dof: Dof::Sway, amplitude: 0.3, omega: 2.0, phase: 0.4 },
                Harmonic { dof: Dof::Heave, amplitude: 0.2, omega: 3.0, phase: 1.0 },
                Harmonic { dof: Dof::Roll, amplitude: 0.5, omega: 1.5, phase: 0.2 },
            ],
            table: None,
            center: [0.5, 0.1],
            ramp_duration: 0.0,
        };
        let g = [0.0, -9.81];
        let (x0, v0) = ([0.2, 0.6], [1.0, 0.5]);
        let c = motion.center;
        let tank_frame = |t: f64| -> [f64; 2] {
            let inertial = [x0[0] + v0[0] * t + 0.5 * g[0] * t * t, x0[1] + v0[1] * t + 0.5 * g[1] * t * t];
            let k = motion.at(t);
            let (s, cs) = k.theta.value.sin_cos();
            let (dx, dy) = (inertial[0] - k.x.value - c[0], inertial[1] - k.y.value - c[1]);
            [c[0] + cs * dx + s * dy, c[1] - s * dx + cs * dy]
        };
        let h = 1e-4;
        for t in [0.3, 1.1, 2.7] {
            let (lo, r, hi) = (tank_frame(t - h), tank_frame(t), tank_frame(t + h));
            let u = [(hi[0] - lo[0]) / (2.0 * h), (hi[1] - lo[1]) / (2.0 * h)];
            let a = [(hi[0] - 2.0 * r[0] + lo[0]) / (h * h), (hi[1] - 2.0 * r[1] + lo[1]) / (h * h)];
            let body = BodyForce::of_tank(g, &motion.at(t), c);
            let (f, cor) = (body.at(r), body.coriolis(u));
            for axis in 0..2 {
                assert!((a[axis] - f[axis] - cor[axis]).abs() < 1e-4, "t = {t}, axis {axis}: {a:?} vs {f:?} + {cor:?}");
            }
        }
    }

    #[test]
    fn a_still_tank_feels_gravity_alone() {
        let body = BodyForce::of_tank([0.0, -9.81], &Kinematics::default(), [0.5, 0.0]);
        assert_eq!(body, BodyForce { center: [0.5, 0.0], ..BodyForce::still([0.0, -9.81]) });
        assert_eq!(body.at([3.0, 2.0]), [0.0, -9.81]);
        assert_eq!(body.coriolis([1.0, 1.0]), [0.0, -0.0]);
    }
}
