//! A natural cubic spline through tabulated samples, so that a tabulated
//! tank motion has a continuous velocity and acceleration (the fictitious
//! forces of the tank frame need the second derivative).

/// Value, first and second derivative of a sampled function at one time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Derivatives {
    pub value: f64,
    pub rate: f64,
    pub acceleration: f64,
}

/// A natural cubic spline (zero second derivative at both ends) through
/// `(t_k, y_k)`. Outside `[t_0, t_last]` it holds the end value with zero
/// rate and acceleration: the tank is at rest before and after the table.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Second derivative at each knot.
    m: Vec<f64>,
}

impl CubicSpline {
    /// The spline through the samples; `t` must be strictly increasing with
    /// at least two samples (the caller checks it and names the field).
    pub fn new(t: &[f64], y: &[f64]) -> Self {
        let n = t.len();
        assert!(n >= 2 && y.len() == n, "a spline needs two or more (t, y) samples");
        // The tridiagonal system of the knot second derivatives for the
        // natural end conditions, solved by the Thomas algorithm.
        let mut m = vec![0.0; n];
        if n > 2 {
            let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            let mut diag = vec![0.0; n];
            let mut rhs = vec![0.0; n];
            for k in 1..n - 1 {
                diag[k] = 2.0 * (h[k - 1] + h[k]);
                rhs[k] = 6.0 * ((y[k + 1] - y[k]) / h[k] - (y[k] - y[k - 1]) / h[k - 1]);
            }
            for k in 2..n - 1 {
                let factor = h[k - 1] / diag[k - 1];
                diag[k] -= factor * h[k - 1];
                rhs[k] -= factor * rhs[k - 1];
            }
            for k in (1..n - 1).rev() {
                m[k] = (rhs[k] - h[k] * m[k + 1]) / diag[k];
            }
        }
        Self { t: t.to_vec(), y: y.to_vec(), m }
    }

    /// Value and derivatives at time `s`.
    pub fn at(&self, s: f64) -> Derivatives {
        let last = self.t.len() - 1;
        if s <= self.t[0] {
            return Derivatives { value: self.y[0], ..Derivatives::default() };
        }
        if s >= self.t[last] {
            return Derivatives { value: self.y[last], ..Derivatives::default() };
        }
        let k = self.t.partition_point(|&tk| tk <= s) - 1;
        let h = self.t[k + 1] - self.t[k];
        let (a, b) = ((self.t[k + 1] - s) / h, (s - self.t[k]) / h);
        let (m0, m1) = (self.m[k], self.m[k + 1]);
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        Derivatives {
            value: a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0,
            rate: (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0,
            acceleration: a * m0 + b * m1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_the_samples_and_holds_outside() {
        let t = [0.0, 0.3, 0.7, 1.0, 1.6];
        let y = [0.0, 1.0, -0.5, 0.2, 0.4];
        let s = CubicSpline::new(&t, &y);
        for (tk, yk) in t.iter().zip(&y) {
            assert!((s.at(*tk).value - yk).abs() < 1e-12);
        }
        assert_eq!(s.at(-1.0), Derivatives { value: 0.0, rate: 0.0, acceleration: 0.0 });
        assert_eq!(s.at(9.0), Derivatives { value: 0.4, rate: 0.0, acceleration: 0.0 });
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let t: Vec<f64> = (0..12).map(|k| 0.1 * k as f64 + 0.01 * (k * k) as f64).collect();
        let y: Vec<f64> = t.iter().map(|&s| (3.0 * s).sin()).collect();
        let s = CubicSpline::new(&t, &y);
        let h = 1e-5;
        for probe in [0.05, 0.33, 0.71, 1.2, 1.9] {
            let (lo, mid, hi) = (s.at(probe - h), s.at(probe), s.at(probe + h));
            assert!(((hi.value - lo.value) / (2.0 * h) - mid.rate).abs() < 1e-6, "rate at {probe}");
            assert!(((hi.rate - lo.rate) / (2.0 * h) - mid.acceleration).abs() < 1e-5, "acceleration at {probe}");
        }
    }

    #[test]
    fn a_finely_sampled_sine_gives_its_acceleration() {
        // A ship-motion table sampled at 100 Hz: the interior acceleration of
        // A sin(omega t) must come out within 0.1% of -A omega^2 sin(omega t).
        let omega = 3.62;
        let t: Vec<f64> = (0..=1000).map(|k| 0.01 * k as f64).collect();
        let y: Vec<f64> = t.iter().map(|&s| 0.01 * (omega * s).sin()).collect();
        let s = CubicSpline::new(&t, &y);
        let peak = 0.01 * omega * omega;
        for probe in [2.0, 4.337, 6.5] {
            let exact = -peak * (omega * probe).sin();
            assert!((s.at(probe).acceleration - exact).abs() < 1e-3 * peak, "at {probe}");
        }
    }
}
