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

/// Integrals for the interior representation of the gradient at x:
/// int grad_x G N_k ds and int grad_x (dG/dn_y) N_k ds, k = 0, 1.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    let mut out = GradientIntegrals {
        gg0: Vec2::zeros(),
        gg1: Vec2::zeros(),
        hg0: Vec2::zeros(),
        hg1: Vec2::zeros(),
        values: ElementIntegrals::default(),
    };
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
        let r2 = r.norm_squared();
        let rn = r.dot(&n);
        let g = -0.5 * r2.ln() * INV_2PI;
        let h = -rn / r2 * INV_2PI;
        // grad_x G = r/(2 pi r^2); grad_x dG/dn = (n/r^2 - 2 (r.n) r/r^4)/(2 pi).
        let gg = r / r2 * INV_2PI;
        let hg = (n / r2 - 2.0 * rn * r / (r2 * r2)) * INV_2PI;
        let wj = w * half * l;
        let (w0, w1) = (wj * (1.0 - xi), wj * xi);
        out.values.g0 += w0 * g;
        out.values.g1 += w1 * g;
        out.values.h0 += w0 * h;
        out.values.h1 += w1 * h;
        out.gg0 += w0 * gg;
        out.gg1 += w1 * gg;
        out.hg0 += w0 * hg;
        out.hg1 += w1 * hg;
    }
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
