//! Smoothing kernels. The default is the compact Gaussian of the paper
//! (Antuono et al. 2011, Section 1; Molteni & Colagrossi 2009), support 3h:
//! W(r, h) = (exp(-(r/h)^2) - exp(-9)) / (pi h^2 (1 - 10 exp(-9))) for r <= 3h.
//!
//! Both the value and the gradient are evaluated from r^2 without a square root
//! for the Gaussian: grad_i W_ij = F(r^2) r_ij with F = (1/r) dW/dr.
//!
//! The Gaussian's exponential is [`exp_neg`], written here in plain arithmetic so
//! that the pair loops evaluate it four at a time in SIMD registers
//! ([`exp_neg_lanes`], the same algorithm with fused multiply-adds, whose bits
//! [`exp_neg_fused`] gives one value at a time) and so that every machine gives the
//! same bits (a libm `exp` differs between libraries).

use tank::case::KernelKind;
use tank::math::{Real, PI};

use crate::lanes::{pow2_of_shifted, splat, Lanes, F4, SHIFT};

/// 1/n! for n = 0..13.
const TAYLOR: [Real; 14] = [
    1.0,
    1.0,
    0.5,
    0.16666666666666666,
    0.041666666666666664,
    0.008333333333333333,
    0.001388888888888889,
    0.0001984126984126984,
    2.48015873015873e-05,
    2.7557319223985893e-06,
    2.755731922398589e-07,
    2.505210838544172e-08,
    2.08767569878681e-09,
    1.6059043836821613e-10,
];
const LOG2E: Real = std::f64::consts::LOG2_E;
const LN2_HI: Real = 0.693_147_180_369_123_8;
const LN2_LO: Real = 1.908_214_929_270_587_7e-10;
/// Where exp_neg clamps its argument: exp(-708) is the smallest normal value's order.
const EXP_ARG_MAX: Real = 708.0;

/// exp(-x) for x >= 0, within 1 ulp (0.95 ulp measured against 200-bit arithmetic
/// on [0, 9]); x is clamped to 708, the end of the normal range.
///
/// Cody & Waite's reduction -x = k ln 2 + r with k the nearest integer and
/// |r| <= ln 2 / 2, ln 2 split in a 32-bit head (k ln2_hi exact) and a tail; e^r by
/// its Taylor polynomial to degree 13 (truncation r^14/14! < 5e-18) as
/// 1 + (r + r^2 P(r)), P by Estrin's scheme; 2^k put in the exponent bits. Only
/// additions, multiplications and integer operations on the bits, none fused (so
/// that it is fast on any machine): [`exp_neg_lanes`] fuses them, four at a time.
#[inline(always)]
pub fn exp_neg(x: Real) -> Real {
    let c = &TAYLOR;
    // Not x.min(708): a NaN stays NaN.
    let x = if EXP_ARG_MAX < x { EXP_ARG_MAX } else { x };
    let t = SHIFT - x * LOG2E;
    let k = t - SHIFT;
    let r = (-x - k * LN2_HI) - k * LN2_LO;
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let p23 = c[2] + c[3] * r;
    let p45 = c[4] + c[5] * r;
    let p67 = c[6] + c[7] * r;
    let p89 = c[8] + c[9] * r;
    let p1011 = c[10] + c[11] * r;
    let p1213 = c[12] + c[13] * r;
    let q0 = p23 + r2 * p45;
    let q1 = p67 + r2 * p89;
    let q2 = p1011 + r2 * p1213;
    let big_p = (q0 + r4 * q1) + r8 * q2;
    let e = 1.0 + (r + r2 * big_p);
    e * pow2_of_shifted(t)
}

/// exp(-x) as [`exp_neg`], each multiplication followed by an addition fused into
/// one multiply-add (one rounding instead of two): half the operations on lanes with
/// an FMA unit, within 1.5 ulp of the library's exp like [`exp_neg`] (tested on
/// [0, 40]) but not always its bits. Four at a time.
#[inline(always)]
pub fn exp_neg_lanes<L: Lanes>(l: L, x: F4) -> F4 {
    let c = &TAYLOR;
    let s = splat;
    let x = l.select_lt(s(EXP_ARG_MAX), x, s(EXP_ARG_MAX), x);
    let t = l.mul_add(x, s(-LOG2E), s(SHIFT));
    let k = l.sub(t, s(SHIFT));
    let r = l.mul_add(k, s(-LN2_LO), l.mul_add(k, s(-LN2_HI), l.mul(s(-1.0), x)));
    let r2 = l.mul(r, r);
    let r4 = l.mul(r2, r2);
    let r8 = l.mul(r4, r4);
    let pair = |a: usize| l.mul_add(s(c[a + 1]), r, s(c[a]));
    let (p23, p45, p67, p89, p1011, p1213) =
        (pair(2), pair(4), pair(6), pair(8), pair(10), pair(12));
    let q0 = l.mul_add(r2, p45, p23);
    let q1 = l.mul_add(r2, p89, p67);
    let q2 = l.mul_add(r2, p1213, p1011);
    let big_p = l.mul_add(r8, q2, l.mul_add(r4, q1, q0));
    let e = l.add(s(1.0), l.mul_add(r2, big_p, r));
    l.mul(e, l.pow2_of_shifted(t))
}

/// [`exp_neg_lanes`] of one value, the same bits: the lanes' twin for tests and
/// references (slow on a machine without an FMA unit, where the multiply-add is
/// done in software).
pub fn exp_neg_fused(x: Real) -> Real {
    exp_neg_lanes(crate::lanes::Scalar, splat(x))[0]
}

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
    /// -2 norm / h^2: F = gauss_f exp(-r^2/h^2) for the Gaussian.
    gauss_f: Real,
}

impl Kernel {
    /// A kernel of the given kind and smoothing length.
    pub fn new(kind: KernelKind, h: Real) -> Self {
        match kind {
            KernelKind::Gaussian => {
                let cut = (-9.0_f64).exp();
                let support = 3.0 * h;
                let norm = 1.0 / (PI * h * h * (1.0 - 10.0 * cut));
                Self {
                    kind,
                    h,
                    support,
                    support2: support * support,
                    inv_h2: 1.0 / (h * h),
                    norm,
                    cut,
                    gauss_f: -2.0 * norm / (h * h),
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
                    gauss_f: 0.0,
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
    /// Both are zero outside the support (and for a NaN r^2).
    #[inline(always)]
    pub fn w_and_f(&self, r2: Real) -> (Real, Real) {
        // As the lanes: zero unless r^2 < support^2 (so zero for a NaN).
        let inside = r2 < self.support2;
        if !inside {
            return (0.0, 0.0);
        }
        match self.kind {
            KernelKind::Gaussian => {
                let e = exp_neg(r2 * self.inv_h2);
                (self.norm * (e - self.cut), self.gauss_f * e)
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

impl Kernel {
    /// [`Kernel::w_and_f`] of four squared distances at once, bit for bit the same
    /// as one at a time; zero where `r2` is outside the support.
    #[inline(always)]
    pub fn w_and_f_lanes<L: Lanes>(&self, l: L, r2: F4) -> (F4, F4) {
        match self.kind {
            KernelKind::Gaussian => {
                let e = exp_neg_lanes(l, l.mul(r2, splat(self.inv_h2)));
                let (s2, zero) = (splat(self.support2), splat(0.0));
                let w = l.mul(splat(self.norm), l.sub(e, splat(self.cut)));
                let f = l.mul(splat(self.gauss_f), e);
                (l.select_lt(r2, s2, w, zero), l.select_lt(r2, s2, f, zero))
            }
            KernelKind::WendlandC2 => {
                let mut w = [0.0; 4];
                let mut f = [0.0; 4];
                for k in 0..4 {
                    (w[k], f[k]) = self.w_and_f(r2[k]);
                }
                (w, f)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tank::math::Vec2;

    /// exp_neg against the library's exp (itself within about 0.5 ulp of exact) over
    /// the range the kernel uses ([0, 9]) and beyond: within 1.5 ulp everywhere.
    #[test]
    fn exp_neg_is_within_one_and_a_half_ulp_of_exp() {
        let mut worst: Real = 0.0;
        let n = 400_000;
        for i in 0..=n {
            let x = 40.0 * i as Real / n as Real;
            let (a, b) = (exp_neg(x), (-x).exp());
            let ulp = Real::from_bits(b.to_bits() + 1) - b;
            worst = worst.max((a - b).abs() / ulp);
        }
        assert!(worst <= 1.5, "worst {worst} ulp");
        assert_eq!(exp_neg(0.0), 1.0);
        assert_eq!(exp_neg(800.0), exp_neg(708.0));
        assert!(exp_neg(708.0) > 0.0 && exp_neg(708.0) < 1e-307);
        assert!(exp_neg(Real::NAN).is_nan());
    }

    /// The fused exp is within 1.5 ulp of the library's, as the unfused one.
    #[test]
    fn exp_neg_fused_is_within_one_and_a_half_ulp_of_exp() {
        let mut worst: Real = 0.0;
        let n = 400_000;
        for i in 0..=n {
            let x = 40.0 * i as Real / n as Real;
            let (a, b) = (exp_neg_fused(x), (-x).exp());
            let ulp = Real::from_bits(b.to_bits() + 1) - b;
            worst = worst.max((a - b).abs() / ulp);
        }
        assert!(worst <= 1.5, "worst {worst} ulp");
        assert_eq!(exp_neg_fused(0.0), 1.0);
        assert_eq!(exp_neg_fused(800.0), exp_neg_fused(708.0));
        assert!(exp_neg_fused(708.0) > 0.0 && exp_neg_fused(708.0) < 1e-307);
        assert!(exp_neg_fused(Real::NAN).is_nan());
    }

    /// The lanes give the bits of one at a time (the fused exp's for the Gaussian),
    /// on this machine's fastest lanes and lane by lane.
    #[test]
    fn lanes_equal_one_at_a_time() {
        use crate::lanes::{Best, Scalar, WithLanes};
        struct Eval(Kernel, Vec<F4>);
        impl WithLanes for Eval {
            type Output = Vec<(F4, F4, F4)>;
            fn with<L: Lanes>(self, l: L) -> Self::Output {
                let (k, xs) = (self.0, self.1);
                xs.iter()
                    .map(|&x| {
                        let (w, f) = k.w_and_f_lanes(l, x);
                        (exp_neg_lanes(l, x), w, f)
                    })
                    .collect()
            }
        }
        for kind in [KernelKind::Gaussian, KernelKind::WendlandC2] {
            let k = Kernel::new(kind, 0.013);
            let s2 = k.support2;
            let xs: Vec<F4> = (0..500)
                .map(|i| {
                    let a = (i as Real * 0.618_034).fract() * 1.2 * s2;
                    [
                        a,
                        0.5 * a,
                        s2 * (1.0 - 1e-15),
                        if i % 7 == 0 { s2 } else { 0.0 },
                    ]
                })
                .chain([[Real::NAN, 800.0, 708.0, 1e-300]])
                .collect();
            for best in [Best::detect(), Best::Scalar(Scalar)] {
                let got = best.dispatch(Eval(k, xs.clone()));
                for (x, (e, w, f)) in xs.iter().zip(got) {
                    for l in 0..4 {
                        let (w1, f1) = match kind {
                            KernelKind::Gaussian if x[l] < s2 => {
                                let e = exp_neg_fused(x[l] * k.inv_h2);
                                (k.norm * (e - k.cut), k.gauss_f * e)
                            }
                            _ => k.w_and_f(x[l]),
                        };
                        // The same bits, or NaN both (a NaN's payload may differ).
                        let same = |a: Real, b: Real| {
                            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
                        };
                        assert!(same(e[l], exp_neg_fused(x[l])), "{best:?} {x:?}");
                        assert!(same(w[l], w1) && same(f[l], f1), "{kind:?} {best:?} {x:?}");
                    }
                }
            }
        }
    }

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
