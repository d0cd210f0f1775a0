//! Linear (and weakly nonlinear) water-wave theory used to set up cases and to
//! validate the solvers: the dispersion relation, Biesel's wave-maker transfer
//! functions, Lighthill's viscous damping of a standing wave (eq. 9 of Antuono
//! et al. 2011) and the Tadjbakhsh & Keller (1960) frequency correction.

use crate::math::{Real, PI};

/// Wave number k (1/m) of the linear dispersion relation omega^2 = g k tanh(k H),
/// solved by Newton's method from the deep-water guess.
pub fn wavenumber(omega: Real, depth: Real, g: Real) -> Real {
    let k_deep = omega * omega / g;
    // Start from the larger of the deep-water and shallow-water estimates so that
    // Newton converges monotonically (f is convex in k).
    let mut k = k_deep.max(omega / (g * depth).sqrt());
    for _ in 0..100 {
        let t = (k * depth).tanh();
        let f = g * k * t - omega * omega;
        let df = g * t + g * k * depth * (1.0 - t * t);
        let dk = f / df;
        k -= dk;
        if dk.abs() <= 1e-15 * k {
            break;
        }
    }
    k
}

/// Angular frequency omega (rad/s) of a linear wave of length `wavelength` in water of `depth`.
pub fn omega_from_wavelength(wavelength: Real, depth: Real, g: Real) -> Real {
    let k = 2.0 * PI / wavelength;
    (g * k * (k * depth).tanh()).sqrt()
}

/// Phase speed omega/k (m/s).
pub fn phase_speed(k: Real, depth: Real, g: Real) -> Real {
    (g / k * (k * depth).tanh()).sqrt()
}

/// Group velocity d omega / d k (m/s).
pub fn group_velocity(k: Real, depth: Real, g: Real) -> Real {
    let kh = k * depth;
    let n = 0.5 * (1.0 + 2.0 * kh / (2.0 * kh).sinh());
    n * phase_speed(k, depth, g)
}

/// Biesel's linear transfer function H/S (wave height over full stroke) of a
/// piston wave maker: H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh).
pub fn biesel_piston(k: Real, depth: Real) -> Real {
    let kh2 = 2.0 * k * depth;
    2.0 * (kh2.cosh() - 1.0) / (kh2.sinh() + kh2)
}

/// Biesel's linear transfer function H/S of a flap hinged at `hinge_height`
/// above the bottom (S is the full stroke at the still water level).
///
/// With the flap displacement X(y) = (S/2) (y + H - h_f)/(H - h_f) for y > -H + h_f
/// (zero below), the far-field amplitude of the progressive mode is
/// a = 2 omega/(k) * int_{-H}^{0} X(y) cosh k(y+H) dy * k / (sinh kH cosh kH + kH)
/// (Dean & Dalrymple 1991, section 6.2, generalized to a raised hinge).
pub fn biesel_flap(k: Real, depth: Real, hinge_height: Real) -> Real {
    let d = depth - hinge_height; // length of the moving part, m
                                  // I = int_{-H+h_f}^{0} (y + d')/d * cosh k(y+H) dy with y + H = z, z in [h_f, H],
                                  // the displacement weight (z - h_f)/d.
    let z0 = hinge_height;
    let z1 = depth;
    // int (z - z0) cosh kz dz = (z - z0) sinh(kz)/k - cosh(kz)/k^2
    let prim = |z: Real| (z - z0) * (k * z).sinh() / k - (k * z).cosh() / (k * k);
    let integral = (prim(z1) - prim(z0)) / d;
    // Piston: weight 1 over the depth, integral sinh(kH)/k, and H/S = 2 (cosh 2kH - 1)/(sinh 2kH + 2kH).
    // General: H/S = 4 k sinh(kH) * integral / (sinh 2kH + 2kH).
    let kh = k * depth;
    4.0 * k * kh.sinh() * integral / ((2.0 * kh).sinh() + 2.0 * kh)
}

/// Numerical kinematic viscosity of the SPH artificial viscosity, eq. (6):
/// nu = alpha c0 h / 8 (m^2/s).
pub fn sph_viscosity(alpha: Real, c0: Real, h: Real) -> Real {
    alpha * c0 * h / 8.0
}

/// Lighthill's viscous damping rate of the kinetic energy, beta = 4 nu k^2 (1/s), eq. (9).
pub fn lighthill_beta(nu: Real, k: Real) -> Real {
    4.0 * nu * k * k
}

/// Lighthill's kinetic energy of a linear standing wave (per unit width and
/// unit density, m^4/s^2), eq. (9): E = eps^2 g lambda H^2 / 32 exp(-beta t) (1 + cos 2 omega t),
/// with eps = 2A/H.
pub fn lighthill_kinetic_energy(
    eps: Real,
    g: Real,
    wavelength: Real,
    depth: Real,
    beta: Real,
    omega: Real,
    t: Real,
) -> Real {
    eps * eps * g * wavelength * depth * depth / 32.0
        * (-beta * t).exp()
        * (1.0 + (2.0 * omega * t).cos())
}

/// Tadjbakhsh & Keller (1960) frequency of a standing wave of amplitude a:
/// omega = omega_0 [1 + (k a)^2 (9 s^-4 - 12 s^-2 - 3 - 2 s^2)/64], s = tanh kH.
pub fn tadjbakhsh_keller_omega(k: Real, depth: Real, amplitude: Real, g: Real) -> Real {
    let s = (k * depth).tanh();
    let omega0 = (g * k * s).sqrt();
    let ka = k * amplitude;
    omega0 * (1.0 + ka * ka * (9.0 / s.powi(4) - 12.0 / (s * s) - 3.0 - 2.0 * s * s) / 64.0)
}

/// Water-depth regime as the paper's mu = 2 pi H / lambda = kH (Section 3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// mu > 3.
    Deep,
    /// 0.3 < mu <= 3.
    Intermediate,
    /// mu <= 0.3.
    Shallow,
}

/// The regime of kH.
pub fn regime(kh: Real) -> Regime {
    if kh > 3.0 {
        Regime::Deep
    } else if kh > 0.3 {
        Regime::Intermediate
    } else {
        Regime::Shallow
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn dispersion_roundtrip_all_regimes() {
        for &(lambda, h) in &[(1.0, 1.0), (2.0, 1.0), (7.4, 1.0), (30.0, 1.0)] {
            let w = omega_from_wavelength(lambda, h, 9.81);
            let k = wavenumber(w, h, 9.81);
            assert_relative_eq!(k, 2.0 * PI / lambda, max_relative = 1e-12);
        }
    }

    /// The derived omega column of the paper's cases table (H = g = 1).
    #[test]
    fn dispersion_matches_cases_table() {
        assert_relative_eq!(omega_from_wavelength(2.0, 1.0, 1.0), 1.769, epsilon = 5e-4);
        assert_relative_eq!(omega_from_wavelength(12.0, 1.0, 1.0), 0.502, epsilon = 5e-4);
        assert_relative_eq!(omega_from_wavelength(30.0, 1.0, 1.0), 0.208, epsilon = 5e-4);
    }

    #[test]
    fn flap_hinged_at_bottom_matches_closed_form() {
        // Dean & Dalrymple: H/S = 4 sinh kh (kh sinh kh - cosh kh + 1)/(kh (sinh 2kh + 2kh)).
        for &kh in &[0.5_f64, 1.0, 2.0, 3.0] {
            let closed = 4.0 * kh.sinh() * (kh * kh.sinh() - kh.cosh() + 1.0)
                / (kh * ((2.0 * kh).sinh() + 2.0 * kh));
            assert_relative_eq!(biesel_flap(kh, 1.0, 0.0), closed, max_relative = 1e-12);
        }
    }

    #[test]
    fn flap_with_hinge_at_bottom_of_piston_limit() {
        // A flap whose hinge goes to -infinity is a piston; with a finite depth, a flap
        // hinged at the bottom makes smaller waves than a piston of the same stroke.
        for &kh in &[0.5, 1.0, 2.0] {
            assert!(biesel_flap(kh, 1.0, 0.0) < biesel_piston(kh, 1.0));
        }
        // Deep water: the piston's H/S tends to 2.
        assert_relative_eq!(biesel_piston(20.0, 1.0), 2.0, max_relative = 1e-6);
    }

    /// The paper's Table 4 strokes reproduce the eps of Tables 1-2 (docs/design.md section 6.3).
    #[test]
    fn biesel_reproduces_table_eps() {
        // (lambda/H, stroke/H, hinge/H, eps = 2A/H = wave height / H)
        let flaps = [
            (2.0, 0.025, 0.0, 0.03),
            (2.0, 0.1, 0.0, 0.13),
            (1.4, 0.028, 0.3, 0.04),
            (1.0, 0.02, 0.5, 0.03),
            (3.0, 0.102, 0.0, 0.11),
        ];
        for &(l, s, hf, eps) in &flaps {
            let k = 2.0 * PI / l;
            let hw = biesel_flap(k, 1.0, hf) * s;
            assert!(
                (hw - eps).abs() / eps < 0.2,
                "flap lambda={l}: H={hw} eps={eps}"
            );
        }
        let k = 2.0 * PI / 7.4;
        let hw = biesel_piston(k, 1.0) * 0.052;
        assert!((hw - 0.04).abs() / 0.04 < 0.2, "piston IW_03: {hw}");
    }

    #[test]
    fn lighthill_beta_of_figure_2() {
        // alpha = 0.05, c0 = 10 sqrt(gH), H/dx = 120, h/dx = 4/3, lambda = H: beta = 0.1097 sqrt(g/H).
        let dx = 1.0 / 120.0;
        let nu = sph_viscosity(0.05, 10.0, 4.0 / 3.0 * dx);
        let beta = lighthill_beta(nu, 2.0 * PI);
        assert_relative_eq!(beta, 0.1097, epsilon = 1e-4);
    }

    #[test]
    fn tadjbakhsh_keller_sign_change_near_kh_1_06() {
        let shift =
            |kh: Real| tadjbakhsh_keller_omega(kh, 1.0, 0.1 / kh, 1.0) - (kh * kh.tanh()).sqrt();
        assert!(shift(PI) < 0.0);
        assert!(shift(0.8) > 0.0);
        assert!(shift(1.0) > 0.0 && shift(1.1) < 0.0);
    }
}
