//! The free-space Green's function of the 2D Laplacian, G = -ln(r)/(2 pi)
//! (so that -lap G = delta), and its integrals over straight elements with
//! linear shape functions: analytic where the collocation point is an end of
//! the element, Gauss-Legendre with adaptive subdivision elsewhere.

use tank::math::{Real, Vec2, PI};

const INV_2PI: Real = 1.0 / (2.0 * PI);

/// 2-point Gauss-Legendre on [-1, 1]: (abscissa, weight).
const GL2: [(Real, Real); 2] = [
    (-0.577_350_269_189_625_8, 1.0),
    (0.577_350_269_189_625_8, 1.0),
];

/// 4-point Gauss-Legendre on [-1, 1]: (abscissa, weight).
const GL4: [(Real, Real); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
];

/// 8-point Gauss-Legendre on [-1, 1].
const GL8: [(Real, Real); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// Distance from `x` to the segment [a, b].
pub fn distance_to_segment(x: Vec2, a: Vec2, b: Vec2) -> Real {
    let d = b - a;
    let l2 = d.norm_squared();
    let s = if l2 > 0.0 {
        ((x - a).dot(&d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + s * d - x).norm()
}

/// Outward normal of an element traversed from a to b on a counter-clockwise
/// boundary (the right of the tangent).
pub fn element_normal(a: Vec2, b: Vec2) -> Vec2 {
    let t = (b - a).normalize();
    Vec2::new(t.y, -t.x)
}

/// Integrals over the element [a, b] of G N_k ds and dG/dn_y N_k ds (k = 0, 1,
/// N_0 = 1 - xi, N_1 = xi), seen from the collocation point x:
/// `(g0, g1, h0, h1)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ElementIntegrals {
    /// int G (1 - xi) ds (m).
    pub g0: Real,
    /// int G xi ds (m).
    pub g1: Real,
    /// int dG/dn (1 - xi) ds (dimensionless).
    pub h0: Real,
    /// int dG/dn xi ds (dimensionless).
    pub h1: Real,
}

/// Integrals over [a, b] for a point `x` that is not on the element: adaptive
/// subdivision until each piece is at least twice its length away, then Gauss.
pub fn element_integrals(x: Vec2, a: Vec2, b: Vec2) -> ElementIntegrals {
    let n = element_normal(a, b);
    let mut out = ElementIntegrals::default();
    adaptive(x, a, b, n, 0.0, 1.0, 0, &mut out);
    out
}

#[allow(clippy::too_many_arguments)]
fn adaptive(
    x: Vec2,
    a: Vec2,
    b: Vec2,
    n: Vec2,
    xi0: Real,
    xi1: Real,
    depth: u32,
    out: &mut ElementIntegrals,
) {
    let pa = a + xi0 * (b - a);
    let pb = a + xi1 * (b - a);
    let len = (pb - pa).norm();
    let d = distance_to_segment(x, pa, pb);
    // Gauss-Legendre error for an integrand analytic in the Bernstein ellipse of
    // parameter rho ~ 4 d/len is about rho^(-2n): below 1e-8 with these limits.
    let rule: &[(Real, Real)] = if d >= 25.0 * len {
        &GL2
    } else if d >= 3.0 * len {
        &GL4
    } else if d >= len || depth >= 40 {
        &GL8
    } else {
        let xm = 0.5 * (xi0 + xi1);
        adaptive(x, a, b, n, xi0, xm, depth + 1, out);
        adaptive(x, a, b, n, xm, xi1, depth + 1, out);
        return;
    };
    let half = 0.5 * (xi1 - xi0);
    let mid = 0.5 * (xi1 + xi0);
    let l = (b - a).norm();
    for &(s, w) in rule {
        let xi = mid + half * s;
        let y = a + xi * (b - a);
        let r = y - x;
        let r2 = r.norm_squared();
        let g = -0.5 * r2.ln() * INV_2PI;
        let h = -r.dot(&n) / r2 * INV_2PI;
        let wj = w * half * l;
        out.g0 += wj * g * (1.0 - xi);
        out.g1 += wj * g * xi;
        out.h0 += wj * h * (1.0 - xi);
        out.h1 += wj * h * xi;
    }
}

/// Highest power of the far-field series (`panel_integrals`): enough for
/// |zeta| = 1/4, the nearest panel it is used for, to 1e-12.
const SERIES_MAX: usize = 24;

/// log2 of the relative truncation error the far-field series is cut at (1e-12).
const LOG2_SERIES_TOL: Real = -39.863_137_138_648_35;

/// The number of terms K for |zeta|^2 < 2^-n and the series' first power `extra`
/// (the row): the least even K with |zeta|^(K + 1 - extra) < 1e-12, i.e. K + 1 -
/// extra >= 2 log2(tol) / log2 |zeta|^2, at most SERIES_MAX.
const SERIES_TERMS: [[usize; 64]; 3] = series_terms();

const fn series_terms() -> [[usize; 64]; 3] {
    let mut t = [[SERIES_MAX; 64]; 3];
    let mut extra = 0;
    while extra < 3 {
        let mut n = 1;
        while n < 64 {
            // K + 1 - extra >= -2 log2(tol) / n.
            let need = -2.0 * LOG2_SERIES_TOL / n as Real;
            let mut k = 2;
            while k < SERIES_MAX && ((k + 1 - extra) as Real) < need {
                k += 2;
            }
            t[extra][n] = k;
            n += 1;
        }
        extra += 1;
    }
    t
}

/// The series is used when the point is at least this many element lengths
/// from the element's midpoint (|zeta| <= 1/4).
const SERIES_MIN_DISTANCE: Real = 2.0;

/// 1/(k (k + 2)) for odd k, 1/(k (k + 1)) for even k (the single layer's series).
const SERIES_G: [Real; SERIES_MAX + 1] = series_coefficients(0);
/// 1/k for odd k, 1/(k + 1) for even k (the double layer's and grad G's series).
const SERIES_H: [Real; SERIES_MAX + 1] = series_coefficients(1);
/// (k - 1)/k for odd k, 1 for even k (grad dG/dn's series).
const SERIES_U: [Real; SERIES_MAX + 1] = series_coefficients(2);

/// The coefficients above, by `kind` (0: G, 1: H, 2: U); index 0 unused.
const fn series_coefficients(kind: u8) -> [Real; SERIES_MAX + 1] {
    let mut c = [0.0; SERIES_MAX + 1];
    let mut k = 1;
    while k <= SERIES_MAX {
        let kr = k as Real;
        c[k] = match (kind, k % 2 == 1) {
            (0, true) => 1.0 / (kr * (kr + 2.0)),
            (0, false) => 1.0 / (kr * (kr + 1.0)),
            (1, true) => 1.0 / kr,
            (1, false) => 1.0 / (kr + 1.0),
            (_, true) => (kr - 1.0) / kr,
            (_, false) => 1.0,
        };
        k += 1;
    }
    c
}

/// A straight element with the quantities its far-field series needs, computed
/// once per geometry instead of once per collocation point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    /// Start point.
    pub a: Vec2,
    /// End point.
    pub b: Vec2,
    mid: Vec2,
    /// Unit tangent, a to b.
    tau: Vec2,
    len: Real,
    /// ln(len / 2).
    ln_half: Real,
}

impl Panel {
    /// The element from a to b.
    pub fn new(a: Vec2, b: Vec2) -> Self {
        let len = (b - a).norm();
        Self {
            a,
            b,
            mid: 0.5 * (a + b),
            tau: (b - a) / len,
            len,
            ln_half: (0.5 * len).ln(),
        }
    }

    /// zeta = tau L / (2 w) (complex, w = mid - x), ln|w| and the number of terms
    /// K, or None if x is too close for the series. The terms left out are below
    /// 1e-12 of the leading one: |zeta|^(K + 1 - extra) < 1e-12, with `extra` the
    /// power the slowest series starts at (1 for dG/dn, 2 for grad dG/dn, whose
    /// coefficients do not fall either).
    #[inline]
    fn zeta(&self, x: Vec2, extra: usize) -> Option<(Vec2, Real, usize)> {
        let w = self.mid - x;
        let w2 = w.norm_squared();
        let d = SERIES_MIN_DISTANCE * self.len;
        // Strictly beyond: |zeta|^2 < 1/16, so n >= 4 below and K <= 22.
        if w2 <= d * d {
            return None;
        }
        let ln_w = 0.5 * w2.ln();
        // tau conj(w) L / (2 |w|^2).
        let s = 0.5 * self.len / w2;
        let z = Vec2::new(
            s * (self.tau.x * w.x + self.tau.y * w.y),
            s * (self.tau.y * w.x - self.tau.x * w.y),
        );
        // |zeta|^2 = 2^e m, m in [1, 2): e + 1 >= log2 |zeta|^2, so the table's
        // K for n = -(e + 1) is at least the K asked for (no division here: it was
        // a sixth of the assembly's time).
        let zeta2 = s * 0.5 * self.len;
        let e = ((zeta2.to_bits() >> 52) & 0x7ff) as i64 - 1023;
        let n = (-(e + 1)).clamp(1, 63) as usize;
        let k = SERIES_TERMS[extra.min(2)][n];
        Some((z, ln_w, k))
    }
}

/// Complex product of (re, im) pairs.
#[inline]
fn cmul(a: Vec2, b: Vec2) -> Vec2 {
    Vec2::new(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x)
}

/// `element_integrals` for a panel: far from it (at least two lengths from its
/// midpoint), the exact series of the integrals in zeta = tau L / (2 (y_m - x))
/// (complex notation, y_m the midpoint, tau the unit tangent): with y - x =
/// w (1 + u zeta), u in [-1, 1],
///   ln|y - x| = ln|w| + Re sum_k (-1)^(k-1) (u zeta)^k / k,
///   dG/dn = -Re(n / (y - x)) / (2 pi), n = -i tau, so n / w = -2 i zeta / L,
/// integrated term by term against N_0 = (1 - u)/2 and N_1 = (1 + u)/2:
///   g_0,1 = -(L / 4 pi) (ln|w| + A_e -+ A_o), A_e = -sum_even Re zeta^k / (k (k + 1)),
///           A_o = sum_odd Re zeta^k / (k (k + 2)),
///   h_0,1 = -(B_o +- B_e) / (2 pi), B_o = sum_odd Im zeta^k / k,
///           B_e = sum_even Im zeta^k / (k + 1),
/// cut where |zeta|^K < 1e-12 (one logarithm instead of two to sixteen
/// Gauss points). Nearer, the adaptive Gauss rule of `element_integrals`.
pub fn panel_integrals(x: Vec2, p: &Panel) -> ElementIntegrals {
    let Some((z, ln_w, k)) = p.zeta(x, 1) else {
        return element_integrals(x, p.a, p.b);
    };
    let (mut ae, mut ao, mut be, mut bo) = (0.0, 0.0, 0.0, 0.0);
    // The odd and the even powers as two chains in zeta^2 (half the latency of one
    // chain in zeta, which bounded the loop).
    let z2 = cmul(z, z);
    let (mut zo, mut ze) = (z, z2);
    for j in (1..k).step_by(2) {
        ao += SERIES_G[j] * zo.x;
        bo += SERIES_H[j] * zo.y;
        ae -= SERIES_G[j + 1] * ze.x;
        be += SERIES_H[j + 1] * ze.y;
        zo = cmul(zo, z2);
        ze = cmul(ze, z2);
    }
    let c = p.len * 0.5 * INV_2PI;
    ElementIntegrals {
        g0: -c * (ln_w + ae - ao),
        g1: -c * (ln_w + ae + ao),
        h0: -(bo + be) * INV_2PI,
        h1: -(bo - be) * INV_2PI,
    }
}

/// `gradient_integrals` for a panel, by the series of `panel_integrals` far from
/// it; with P = zeta T and Q = zeta^2 U the series of the gradients,
///   grad G:     int grad_x G N_0,1 ds = tau conj(P_0,1) / (2 pi),
///               P_0,1 = sum_odd zeta^k / k +- sum_even zeta^k / (k + 1),
///   grad dG/dn: int grad_x dG/dn N_0,1 ds = -i tau conj(Q_0,1) / (pi L),
///               Q_0,1 = sum_even zeta^k +- sum_odd (k - 1) zeta^k / k
/// (from grad_x G = conj(1 / (y - x)) / (2 pi) and grad_x dG/dn =
/// -conj(n / (y - x)^2) / (2 pi) as complex numbers).
pub fn panel_gradient_integrals(x: Vec2, p: &Panel) -> GradientIntegrals {
    let Some((z, ln_w, k)) = p.zeta(x, 2) else {
        return gradient_integrals(x, p.a, p.b);
    };
    let (mut ae, mut ao) = (0.0, 0.0);
    let (mut pe, mut po) = (Vec2::zeros(), Vec2::zeros());
    let (mut ue, mut uo) = (Vec2::zeros(), Vec2::zeros());
    let z2 = cmul(z, z);
    let (mut zo, mut ze) = (z, z2);
    for j in (1..k).step_by(2) {
        ao += SERIES_G[j] * zo.x;
        po += SERIES_H[j] * zo;
        uo += SERIES_U[j] * zo;
        ae -= SERIES_G[j + 1] * ze.x;
        pe += SERIES_H[j + 1] * ze;
        ue += SERIES_U[j + 1] * ze;
        zo = cmul(zo, z2);
        ze = cmul(ze, z2);
    }
    let c = p.len * 0.5 * INV_2PI;
    let (p0, p1) = (po + pe, po - pe);
    let (q0, q1) = (ue + uo, ue - uo);
    let conj = |v: Vec2| Vec2::new(v.x, -v.y);
    // -i tau conj(Q) / (pi L): -i (a + i b) = b - i a.
    let hg = |q: Vec2| {
        let t = cmul(p.tau, conj(q));
        Vec2::new(t.y, -t.x) * (2.0 * INV_2PI / p.len)
    };
    GradientIntegrals {
        gg0: cmul(p.tau, conj(p0)) * INV_2PI,
        gg1: cmul(p.tau, conj(p1)) * INV_2PI,
        hg0: hg(q0),
        hg1: hg(q1),
        values: ElementIntegrals {
            g0: -c * (ln_w + ae - ao),
            g1: -c * (ln_w + ae + ao),
            h0: -p0.y * INV_2PI,
            h1: -p1.y * INV_2PI,
        },
    }
}

/// Analytic integrals when the collocation point is the element's start (`at_start`)
/// or end: int_0^L -ln(s)/(2 pi) (1 - s/L) ds = -(L/2pi)(ln L/2 - 3/4) and
/// int_0^L -ln(s)/(2 pi) s/L ds = -(L/2pi)(ln L/2 - 1/4); dG/dn = 0 on the element's line.
pub fn singular_integrals(a: Vec2, b: Vec2, at_start: bool) -> ElementIntegrals {
    let l = (b - a).norm();
    let near = -l * INV_2PI * (0.5 * l.ln() - 0.75);
    let far = -l * INV_2PI * (0.5 * l.ln() - 0.25);
    let (g0, g1) = if at_start { (near, far) } else { (far, near) };
    ElementIntegrals {
        g0,
        g1,
        h0: 0.0,
        h1: 0.0,
    }
}

/// Integrals for the interior representation of the gradient at x (zero by default):
/// int grad_x G N_k ds and int grad_x (dG/dn_y) N_k ds, k = 0, 1.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GradientIntegrals {
    /// int grad_x G (1 - xi) ds.
    pub gg0: Vec2,
    /// int grad_x G xi ds.
    pub gg1: Vec2,
    /// int grad_x dG/dn (1 - xi) ds.
    pub hg0: Vec2,
    /// int grad_x dG/dn xi ds.
    pub hg1: Vec2,
    /// The value integrals (for phi itself).
    pub values: ElementIntegrals,
}

/// The value and gradient integrals of an element seen from an interior point,
/// with adaptive subdivision (pieces at least twice their length away).
pub fn gradient_integrals(x: Vec2, a: Vec2, b: Vec2) -> GradientIntegrals {
    let n = element_normal(a, b);
    let mut out = GradientIntegrals::default();
    adaptive_grad(x, a, b, n, 0.0, 1.0, 0, &mut out);
    out
}

#[allow(clippy::too_many_arguments)]
fn adaptive_grad(
    x: Vec2,
    a: Vec2,
    b: Vec2,
    n: Vec2,
    xi0: Real,
    xi1: Real,
    depth: u32,
    out: &mut GradientIntegrals,
) {
    let pa = a + xi0 * (b - a);
    let pb = a + xi1 * (b - a);
    let len = (pb - pa).norm();
    let d = distance_to_segment(x, pa, pb);
    if d < 3.0 * len && depth < 48 {
        let xm = 0.5 * (xi0 + xi1);
        adaptive_grad(x, a, b, n, xi0, xm, depth + 1, out);
        adaptive_grad(x, a, b, n, xm, xi1, depth + 1, out);
        return;
    }
    let half = 0.5 * (xi1 - xi0);
    let mid = 0.5 * (xi1 + xi0);
    let l = (b - a).norm();
    for &(s, w) in &GL8 {
        let xi = mid + half * s;
        let y = a + xi * (b - a);
        let r = y - x;
        let wj = w * half * l;
        add_gradient_point(out, r, n, wj * (1.0 - xi), wj * xi);
    }
}

/// Adds one quadrature point, r = y - x, with the weights w0, w1 of the two shape
/// functions, to the value and gradient integrals.
fn add_gradient_point(out: &mut GradientIntegrals, r: Vec2, n: Vec2, w0: Real, w1: Real) {
    let r2 = r.norm_squared();
    let rn = r.dot(&n);
    let g = -0.5 * r2.ln() * INV_2PI;
    let h = -rn / r2 * INV_2PI;
    // grad_x G = r/(2 pi r^2); grad_x dG/dn = (n/r^2 - 2 (r.n) r/r^4)/(2 pi).
    let gg = r / r2 * INV_2PI;
    let hg = (n / r2 - 2.0 * rn * r / (r2 * r2)) * INV_2PI;
    out.values.g0 += w0 * g;
    out.values.g1 += w1 * g;
    out.values.h0 += w0 * h;
    out.values.h1 += w1 * h;
    out.gg0 += w0 * gg;
    out.gg1 += w1 * gg;
    out.hg0 += w0 * hg;
    out.hg1 += w1 * hg;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The singular formulas agree with a brute-force graded integration.
    #[test]
    fn singular_integrals_match_graded_quadrature() {
        let a = Vec2::new(0.3, -0.2);
        let b = Vec2::new(1.1, 0.4);
        let s = singular_integrals(a, b, true);
        // Integrate from a point approaching a along the element's line from outside.
        let x = a - 1e-9 * (b - a);
        let q = element_integrals(x, a, b);
        assert!((q.g0 - s.g0).abs() < 1e-7, "{} {}", q.g0, s.g0);
        assert!((q.g1 - s.g1).abs() < 1e-7, "{} {}", q.g1, s.g1);
        let e = singular_integrals(a, b, false);
        let x = b + 1e-9 * (b - a);
        let q = element_integrals(x, a, b);
        assert!((q.g0 - e.g0).abs() < 1e-7 && (q.g1 - e.g1).abs() < 1e-7);
    }

    /// Reference integrals by brute force: 400 pieces of 8-point Gauss, each piece
    /// at least 600 of its lengths from the point, so exact to rounding.
    fn reference(x: Vec2, a: Vec2, b: Vec2) -> GradientIntegrals {
        let n = element_normal(a, b);
        let mut out = GradientIntegrals::default();
        let pieces = 400;
        for i in 0..pieces {
            let (xi0, xi1) = (i as Real / pieces as Real, (i + 1) as Real / pieces as Real);
            let half = 0.5 * (xi1 - xi0);
            let mid = 0.5 * (xi1 + xi0);
            let l = (b - a).norm();
            for &(s, w) in &GL8 {
                let xi = mid + half * s;
                let r = a + xi * (b - a) - x;
                let wj = w * half * l;
                add_gradient_point(&mut out, r, n, wj * (1.0 - xi), wj * xi);
            }
        }
        out
    }

    /// The far-field series against brute-force quadrature, from two element lengths
    /// (the nearest it is used at) to a thousand, all around the element: within
    /// 1e-11 of each integral's own scale (L/4pi (1 + |ln r|) for G, L/(4 pi r) for
    /// dG/dn and grad G, L/(4 pi r^2) for grad dG/dn).
    #[test]
    fn far_field_series_matches_brute_force_quadrature() {
        // The term table never asks for more than the series has at |zeta| < 1/4.
        assert!(SERIES_TERMS
            .iter()
            .all(|t| t[4..].iter().all(|&k| k < SERIES_MAX)));
        let (a, b) = (Vec2::new(0.3, -0.2), Vec2::new(0.37, -0.17));
        let l = (b - a).norm();
        let p = Panel::new(a, b);
        let mid = 0.5 * (a + b);
        let mut worst: Real = 0.0;
        let mut used = 0;
        for &dist in &[2.001, 2.2, 2.5, 3.0, 4.0, 7.0, 12.0, 30.0, 100.0, 1000.0] {
            for j in 0..16 {
                let th = 0.1 + j as Real * PI / 8.0;
                let x = mid + dist * l * Vec2::new(th.cos(), th.sin());
                assert!(p.zeta(x, 0).is_some() && p.zeta(x, 2).is_some());
                used += 1;
                let r = (mid - x).norm();
                let reference = reference(x, a, b);
                let v = panel_integrals(x, &p);
                let gr = panel_gradient_integrals(x, &p);
                let sg = l / (4.0 * PI) * (1.0 + r.ln().abs());
                let sh = l / (4.0 * PI * r);
                let shg = sh / r;
                let e = [
                    (v.g0 - reference.values.g0).abs() / sg,
                    (v.g1 - reference.values.g1).abs() / sg,
                    (v.h0 - reference.values.h0).abs() / sh,
                    (v.h1 - reference.values.h1).abs() / sh,
                    (gr.values.g0 - reference.values.g0).abs() / sg,
                    (gr.values.g1 - reference.values.g1).abs() / sg,
                    (gr.values.h0 - reference.values.h0).abs() / sh,
                    (gr.values.h1 - reference.values.h1).abs() / sh,
                    (gr.gg0 - reference.gg0).norm() / sh,
                    (gr.gg1 - reference.gg1).norm() / sh,
                    (gr.hg0 - reference.hg0).norm() / shg,
                    (gr.hg1 - reference.hg1).norm() / shg,
                ];
                for (i, &ei) in e.iter().enumerate() {
                    assert!(
                        ei < 1e-11,
                        "r/L = {dist}, theta = {th:.2}: term {i} off by {ei:.2e}"
                    );
                    worst = worst.max(ei);
                }
            }
        }
        assert_eq!(used, 160);
        eprintln!("far-field series: worst relative error {worst:.2e}");
        // Nearer than two lengths the adaptive rule is used.
        assert!(p.zeta(mid + 1.9 * l * Vec2::new(0.0, 1.0), 0).is_none());
    }

    /// The double layer of a closed polygon seen from inside is -1 (Gauss's theorem).
    #[test]
    fn double_layer_of_closed_polygon_is_minus_one_inside() {
        let pts = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        for x in [
            Vec2::new(1.0, 0.5),
            Vec2::new(1.9, 0.01),
            Vec2::new(0.001, 0.999),
        ] {
            let mut sum = 0.0;
            for i in 0..4 {
                let e = element_integrals(x, pts[i], pts[(i + 1) % 4]);
                sum += e.h0 + e.h1;
            }
            assert!((sum + 1.0).abs() < 1e-9, "{x:?}: {sum}");
        }
    }
}
