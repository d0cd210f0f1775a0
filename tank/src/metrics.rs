//! Error metrics of Appendix B (Antuono et al. 2011), on signals sampled on
//! arbitrary grids: the two signals are interpolated linearly onto a common
//! uniform grid over the range they share (never truncated to the shorter index range).

use crate::math::Real;

/// A sampled signal f(s): s strictly increasing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Signal {
    /// Abscissa (x in m for a snapshot, t in s for a probe record).
    pub s: Vec<Real>,
    /// Values (eta in m).
    pub f: Vec<Real>,
}

impl Signal {
    /// A signal from its samples.
    pub fn new(s: Vec<Real>, f: Vec<Real>) -> Self {
        debug_assert_eq!(s.len(), f.len());
        Self { s, f }
    }

    /// Linear interpolation at `x` (clamped at the ends).
    pub fn at(&self, x: Real) -> Real {
        let n = self.s.len();
        if n == 0 {
            return Real::NAN;
        }
        if x <= self.s[0] {
            return self.f[0];
        }
        if x >= self.s[n - 1] {
            return self.f[n - 1];
        }
        let i = self.s.partition_point(|&v| v <= x).saturating_sub(1);
        let (s0, s1) = (self.s[i], self.s[i + 1]);
        let w = (x - s0) / (s1 - s0);
        self.f[i] * (1.0 - w) + self.f[i + 1] * w
    }

    /// The range [s0, sf] covered.
    pub fn range(&self) -> Option<(Real, Real)> {
        Some((*self.s.first()?, *self.s.last()?))
    }
}

/// The common uniform grid of two signals over [max s0, min sf], with as many
/// points as the denser of them has over that range (at least 2).
fn common_grid(a: &Signal, b: &Signal, range: Option<(Real, Real)>) -> Vec<Real> {
    let (Some((a0, a1)), Some((b0, b1))) = (a.range(), b.range()) else {
        return vec![];
    };
    let (mut lo, mut hi) = (a0.max(b0), a1.min(b1));
    if let Some((r0, r1)) = range {
        lo = lo.max(r0);
        hi = hi.min(r1);
    }
    if hi <= lo {
        return vec![];
    }
    let count = |s: &Signal| s.s.iter().filter(|&&v| v >= lo && v <= hi).count();
    let n = count(a).max(count(b)).max(2) * 2;
    (0..n)
        .map(|i| lo + (hi - lo) * i as Real / (n - 1) as Real)
        .collect()
}

fn trapezoid(grid: &[Real], g: impl Fn(Real) -> Real) -> Real {
    grid.windows(2)
        .map(|w| 0.5 * (w[1] - w[0]) * (g(w[0]) + g(w[1])))
        .sum()
}

/// eps_21 = int |f_1 - f_2| ds, eq. (B.1), over the shared range (optionally limited to `range`).
pub fn l1_difference(f1: &Signal, f2: &Signal, range: Option<(Real, Real)>) -> Real {
    let grid = common_grid(f1, f2, range);
    trapezoid(&grid, |s| (f1.at(s) - f2.at(s)).abs())
}

/// The convergence rate C = log(eps_21/eps_32)/log 2, eq. (B.2), written so
/// that a converging sequence (eps_32 < eps_21) has C > 0. The paper prints the
/// ratio upside down (docs/design.md section 10.1).
pub fn convergence_rate(eps_21: Real, eps_32: Real) -> Real {
    (eps_21 / eps_32).ln() / 2.0_f64.ln()
}

/// eps_R = int |f - f_B| ds / int |f_B| ds, eq. (B.3), against the reference (BEM) signal f_B.
pub fn relative_error(f: &Signal, reference: &Signal, range: Option<(Real, Real)>) -> Real {
    let grid = common_grid(f, reference, range);
    let num = trapezoid(&grid, |s| (f.at(s) - reference.at(s)).abs());
    let den = trapezoid(&grid, |s| reference.at(s).abs());
    num / den
}

/// The mean zero-up-crossing wave height of a record over [t0, t1]: for each
/// pair of successive upward zero crossings (of eta minus its window mean) inside
/// the window, the crest-to-trough height between them; returns the mean height (m)
/// and the number of waves, or None with fewer than one whole wave.
pub fn mean_wave_height(record: &Signal, t0: Real, t1: Real) -> Option<(Real, usize)> {
    let idx: Vec<usize> = (0..record.s.len())
        .filter(|&i| record.s[i] >= t0 && record.s[i] <= t1)
        .collect();
    if idx.len() < 4 {
        return None;
    }
    let mean = idx.iter().map(|&i| record.f[i]).sum::<Real>() / idx.len() as Real;
    let ups: Vec<usize> = idx
        .windows(2)
        .filter(|w| record.f[w[0]] - mean < 0.0 && record.f[w[1]] - mean >= 0.0)
        .map(|w| w[1])
        .collect();
    let heights: Vec<Real> = ups
        .windows(2)
        .map(|w| {
            let seg = &record.f[w[0]..w[1]];
            let hi = seg.iter().copied().fold(Real::NEG_INFINITY, Real::max);
            let lo = seg.iter().copied().fold(Real::INFINITY, Real::min);
            hi - lo
        })
        .collect();
    if heights.is_empty() {
        return None;
    }
    Some((
        heights.iter().sum::<Real>() / heights.len() as Real,
        heights.len(),
    ))
}

/// The convergence rate of three resolutions r1 < r2 < r3 in a geometric
/// sequence: log(eps_21/eps_32)/log(r3/r2); eq. (B.2) when the ratio is 2.
pub fn convergence_rate_ratio(eps_21: Real, eps_32: Real, ratio: Real) -> Real {
    (eps_21 / eps_32).ln() / ratio.ln()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sine(n: usize, amp: Real, shift: Real) -> Signal {
        let s: Vec<Real> = (0..n).map(|i| i as Real / (n - 1) as Real).collect();
        let f = s
            .iter()
            .map(|&x| amp * (2.0 * crate::math::PI * (x - shift)).sin())
            .collect();
        Signal::new(s, f)
    }

    #[test]
    fn relative_error_of_scaled_signal() {
        // f = 0.9 f_B everywhere: eps_R = 0.1 exactly, whatever the grids.
        let b = sine(401, 1.0, 0.0);
        let f = sine(157, 0.9, 0.0);
        assert_relative_eq!(relative_error(&f, &b, None), 0.1, epsilon = 2e-3);
    }

    #[test]
    fn l1_of_a_constant_offset() {
        let a = Signal::new(vec![0.0, 1.0, 2.0], vec![1.0, 1.0, 1.0]);
        let b = Signal::new(vec![0.5, 3.0], vec![0.0, 0.0]);
        // Shared range [0.5, 2]: integral of 1 over it.
        assert_relative_eq!(l1_difference(&a, &b, None), 1.5, epsilon = 1e-12);
    }

    #[test]
    fn wave_height_of_a_sine_record() {
        // eta = 0.3 sin(2 pi t / 0.7) + 0.05 sampled at 200 points per period:
        // height 0.6 (to the sampling error 1 - cos(pi/200) ~ 1e-4), about 10 waves in [0.3, 8].
        let s: Vec<Real> = (0..3000).map(|i| i as Real * 0.0035).collect();
        let f = s
            .iter()
            .map(|&t| 0.3 * (2.0 * crate::math::PI * t / 0.7).sin() + 0.05)
            .collect();
        let (h, n) = mean_wave_height(&Signal::new(s, f), 0.3, 8.0).expect("waves");
        assert_relative_eq!(h, 0.6, epsilon = 1e-3);
        assert!((9..=11).contains(&n), "{n} waves");
        assert!(mean_wave_height(&sine(101, 1.0, 0.0), 0.0, 0.02).is_none());
    }

    #[test]
    fn rate_of_second_order_sequence_is_two() {
        assert_relative_eq!(convergence_rate_ratio(0.9, 0.1, 3.0), 2.0, epsilon = 1e-12);
        assert_relative_eq!(convergence_rate(0.4, 0.1), 2.0, epsilon = 1e-12);
        assert!(convergence_rate(0.1, 0.2) < 0.0);
    }
}
