//! Smoothing kernels. The default is the compact Gaussian of the paper
//! (Antuono et al. 2011, Section 1; Molteni & Colagrossi 2009), support 3h:
//! W(r, h) = (exp(-(r/h)^2) - exp(-9)) / (pi h^2 (1 - 10 exp(-9))) for r <= 3h.
//!
//! Both the value and the gradient are evaluated from r^2 without a square root
//! for the Gaussian: grad_i W_ij = F(r^2) r_ij with F = (1/r) dW/dr.

use tank::case::KernelKind;
use tank::math::{Real, PI};

/// A radially symmetric 2D kernel with compact support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kernel {
    /// Which kernel.
    pub kind: KernelKind,
    /// Smoothing length h (m).
    pub h: Real,
    /// Support radius (m): 3h for the Gaussian, 2h for Wendland C2.
    pub support: Real,
    support2: Real,
    inv_h2: Real,
    norm: Real,
    cut: Real,
}

impl Kernel {
    /// A kernel of the given kind and smoothing length.
    pub fn new(kind: KernelKind, h: Real) -> Self {
        match kind {
            KernelKind::Gaussian => {
                let cut = (-9.0_f64).exp();
                let support = 3.0 * h;
                Self {
                    kind,
                    h,
                    support,
                    support2: support * support,
                    inv_h2: 1.0 / (h * h),
                    norm: 1.0 / (PI * h * h * (1.0 - 10.0 * cut)),
                    cut,
                }
            }
            KernelKind::WendlandC2 => {
                let support = 2.0 * h;
                Self {
                    kind,
                    h,
                    support,
                    support2: support * support,
                    inv_h2: 1.0 / (h * h),
                    norm: 7.0 / (4.0 * PI * h * h),
                    cut: 0.0,
                }
            }
        }
    }

    /// Square of the support radius (m^2).
    #[inline]
    pub fn support2(&self) -> Real {
        self.support2
    }

    /// W(r) (1/m^2) from r^2; zero outside the support.
    #[inline]
    pub fn w(&self, r2: Real) -> Real {
        self.w_and_f(r2).0
    }

    /// (W, F) from r^2, with F = (1/r) dW/dr (1/m^4), so that grad_i W_ij = F r_ij.
    /// Both are zero outside the support.
    #[inline]
    pub fn w_and_f(&self, r2: Real) -> (Real, Real) {
        if r2 >= self.support2 {
            return (0.0, 0.0);
        }
        match self.kind {
            KernelKind::Gaussian => {
                let e = (-r2 * self.inv_h2).exp();
                (
                    self.norm * (e - self.cut),
                    -2.0 * self.norm * self.inv_h2 * e,
                )
            }
            KernelKind::WendlandC2 => {
                let q = (r2 * self.inv_h2).sqrt();
                let a = 1.0 - 0.5 * q;
                let a3 = a * a * a;
                (
                    self.norm * a3 * a * (2.0 * q + 1.0),
                    -5.0 * self.norm * self.inv_h2 * a3,
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tank::math::Vec2;

    fn lattice_sum(k: &Kernel, dx: Real, at: Vec2, f: impl Fn(Vec2) -> Real) -> (Real, Vec2) {
        // Sum over a lattice of spacing dx centred at the origin, points (i dx, j dx).
        let n = (k.support / dx).ceil() as i64 + 2;
        let mut s = 0.0;
        let mut g = Vec2::zeros();
        for i in -n..=n {
            for j in -n..=n {
                let rj = Vec2::new(i as Real * dx, j as Real * dx);
                let rij = at - rj;
                let (w, fw) = k.w_and_f(rij.norm_squared());
                s += f(rj) * w * dx * dx;
                g += f(rj) * fw * rij * dx * dx;
            }
        }
        (s, g)
    }

    #[test]
    fn gaussian_integrates_to_one() {
        // Radial quadrature of the continuous kernel: 2 pi int_0^3h W r dr = 1.
        let k = Kernel::new(KernelKind::Gaussian, 0.1);
        let n = 200_000;
        let dr = k.support / n as Real;
        let integral: Real = (0..n)
            .map(|i| (i as Real + 0.5) * dr)
            .map(|r| 2.0 * PI * r * k.w(r * r) * dr)
            .sum();
        assert!((integral - 1.0).abs() < 1e-9, "{integral}");
        let kw = Kernel::new(KernelKind::WendlandC2, 0.1);
        let integral: Real = (0..n)
            .map(|i| (i as Real + 0.5) * (kw.support / n as Real))
            .map(|r| 2.0 * PI * r * kw.w(r * r) * (kw.support / n as Real))
            .sum();
        assert!((integral - 1.0).abs() < 1e-9, "{integral}");
    }

    #[test]
    fn compact_support() {
        let k = Kernel::new(KernelKind::Gaussian, 1.0);
        assert_eq!(k.w_and_f(9.0), (0.0, 0.0));
        assert_eq!(k.w_and_f(9.0 + 1e-12), (0.0, 0.0));
        // Continuous at the edge: W(3h^-) is tiny (the exp(-9) shift makes it vanish).
        assert!(k.w(9.0 - 1e-9) < 1e-12);
        assert!(k.w(0.0) > 0.0);
    }

    #[test]
    fn gradient_is_antisymmetric_and_matches_derivative() {
        let k = Kernel::new(KernelKind::Gaussian, 0.7);
        let ri = Vec2::new(0.3, -0.2);
        let rj = Vec2::new(-0.5, 0.4);
        let (_, f) = k.w_and_f((ri - rj).norm_squared());
        let gi = f * (ri - rj);
        let gj = f * (rj - ri);
        assert_eq!(gi, -gj);
        // F r equals dW/dr by central differences.
        let r = (ri - rj).norm();
        let e = 1e-6;
        let dwdr = (k.w((r + e) * (r + e)) - k.w((r - e) * (r - e))) / (2.0 * e);
        assert!(
            (f * r - dwdr).abs() < 1e-6 * dwdr.abs(),
            "{} {}",
            f * r,
            dwdr
        );
    }

    /// The paper: with h/dx = 4/3, a linear field is reproduced on a lattice with an
    /// error of order 1e-4 (Section 1). Measured here: 2.2e-5 for the value (worst of
    /// three points on and off the lattice); the gradient sum_j f_j grad W_ij V_j of
    /// the same field is off by 2.0e-3 (the kernel's kink at r = 3h). At h/dx = 1 the
    /// errors are 2.5e-4 and 2.6e-2: more than three times worse, so the test can fail.
    #[test]
    fn linear_field_on_lattice_at_h_over_dx_4_3() {
        let dx = 0.01;
        let a = Vec2::new(2.0, -3.0);
        let f = |r: Vec2| 1.0 + a.dot(&r);
        let errors = |h_over_dx: Real| {
            let k = Kernel::new(KernelKind::Gaussian, h_over_dx * dx);
            let mut ev: Real = 0.0;
            let mut eg: Real = 0.0;
            for at in [
                Vec2::zeros(),
                Vec2::new(0.3 * dx, 0.45 * dx),
                Vec2::new(0.5 * dx, 0.5 * dx),
            ] {
                let (s, g) = lattice_sum(&k, dx, at, f);
                ev = ev.max((s - f(at)).abs() / f(at));
                eg = eg.max((g - a).norm() / a.norm());
            }
            (ev, eg)
        };
        let (ev, eg) = errors(4.0 / 3.0);
        let (ev1, eg1) = errors(1.0);
        assert!(ev < 3e-4, "value error {ev:e}");
        assert!(eg < 3e-3, "gradient error {eg:e}");
        assert!(
            ev1 > 3.0 * ev && eg1 > 3.0 * eg,
            "h/dx = 1: {ev1:e} {eg1:e} vs {ev:e} {eg:e}"
        );
    }
}
