//! The delta-SPH equations of Antuono et al. (2011), eq. (5), as per-particle
//! gathers: each fluid particle i loops over its neighbours j (fluid and ghost)
//! and writes only its own outputs, so the result does not depend on the number
//! of threads.
//!
//! Notation: r_ij = r_i - r_j, grad_i W_ij = F(|r_ij|^2) r_ij, V_j = m/rho_j.

use tank::math::{Mat2, Real, Vec2};

use crate::kernel::Kernel;

/// Constants of the scheme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SchemeParams {
    /// Reference density rho0 (kg/m^3).
    pub rho0: Real,
    /// Sound speed c0 (m/s).
    pub c0: Real,
    /// Reference particle mass per unit width m0 = rho0 dx^2 (kg/m); m0/rho0 = dx^2 is a ghost's volume.
    pub mass: Real,
    /// Artificial viscosity coefficient alpha.
    pub alpha: Real,
    /// Diffusive-term coefficient delta.
    pub delta: Real,
    /// XSPH coefficient eps_X.
    pub xsph: Real,
    /// Gravity vector (m/s^2).
    pub gravity: Vec2,
}

impl SchemeParams {
    /// Linear state equation p = c0^2 (rho - rho0) (Pa).
    #[inline]
    pub fn pressure(&self, rho: Real) -> Real {
        self.c0 * self.c0 * (rho - self.rho0)
    }
    /// Inverse state equation rho = rho0 + p/c0^2 (kg/m^3).
    #[inline]
    pub fn density(&self, p: Real) -> Real {
        self.rho0 + p / (self.c0 * self.c0)
    }
}

/// The fields of all points (fluid first, then ghosts) that the sums read.
#[derive(Debug, Clone, Copy)]
pub struct Fields<'a> {
    /// Positions (m).
    pub r: &'a [Vec2],
    /// Velocities (m/s).
    pub u: &'a [Vec2],
    /// Densities (kg/m^3).
    pub rho: &'a [Real],
    /// Pressures (Pa).
    pub p: &'a [Real],
    /// Volumes m/rho (m^2 per unit width).
    pub vol: &'a [Real],
}

/// What the first pass gives for a fluid particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstPass {
    /// The renormalized density gradient <grad rho>^L_i (Randles & Libersky 1996) (kg/m^4).
    pub grad_rho: Vec2,
    /// The smallest eigenvalue of B_i = sum_j r_ji (x) grad_i W_ij V_j, whose inverse
    /// is the renormalization matrix L_i; about 1 inside the fluid, small at the free
    /// surface (Marrone et al. 2010).
    pub lambda_min: Real,
    /// L_i = B_i^-1, or the identity where B_i is singular.
    pub l: Mat2,
}

/// Smallest eigenvalue of a symmetric 2x2 matrix.
#[inline]
pub fn symmetric_min_eigenvalue(m: &Mat2) -> Real {
    let (a, b, d) = (m[(0, 0)], 0.5 * (m[(0, 1)] + m[(1, 0)]), m[(1, 1)]);
    let mean = 0.5 * (a + d);
    let dev = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    mean - dev
}

/// The renormalization matrix L = B^-1, falling back to the identity where B is
/// singular or badly conditioned (an isolated particle, a splash: fewer than
/// about three neighbours spread in two directions).
#[inline]
pub fn renormalization(b: &Mat2) -> Mat2 {
    let det = b.determinant();
    let scale = b.abs().max();
    if !(det.is_finite() && scale > 0.0 && det > 1e-3 * scale * scale) {
        return Mat2::identity();
    }
    Mat2::new(b[(1, 1)], -b[(0, 1)], -b[(1, 0)], b[(0, 0)]) / det
}

/// First pass for fluid particle i: B_i, L_i and <grad rho>^L_i =
/// L_i sum_j (rho_j - rho_i) grad_i W_ij V_j.
#[inline]
pub fn first_pass(i: usize, neighbours: &[u32], f: &Fields, k: &Kernel) -> FirstPass {
    let rhoi = f.rho[i];
    let mut g = Vec2::zeros();
    let b = renormalization_sum(i, neighbours, f, k, |j, gw| g += (f.rho[j] - rhoi) * gw);
    let l = renormalization(&b);
    FirstPass {
        grad_rho: l * g,
        lambda_min: symmetric_min_eigenvalue(&b),
        l,
    }
}

/// B_i = sum_j r_ji (x) grad_i W_ij V_j, the matrix whose inverse is L_i; `also(j, grad_i W_ij V_j)`
/// is called for every neighbour within the support, for the sums that go with it.
#[inline]
pub fn renormalization_sum(
    i: usize,
    neighbours: &[u32],
    f: &Fields,
    k: &Kernel,
    mut also: impl FnMut(usize, Vec2),
) -> Mat2 {
    let ri = f.r[i];
    let mut b = Mat2::zeros();
    for &j in neighbours {
        let j = j as usize;
        let rij = ri - f.r[j];
        let (_, fw) = k.w_and_f(rij.norm_squared());
        if fw == 0.0 {
            continue;
        }
        let gw = fw * rij * f.vol[j];
        // r_ji (x) grad W = -r_ij (x) grad W.
        b -= rij * gw.transpose();
        also(j, gw);
    }
    b
}

/// The time derivatives of one fluid particle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Rates {
    /// D r/Dt with the XSPH correction (m/s).
    pub dr: Vec2,
    /// D u/Dt (m/s^2).
    pub du: Vec2,
    /// D rho/Dt (kg/m^3/s).
    pub drho: Real,
}

/// Second pass for fluid particle i, eq. (5):
/// * continuity with the delta term: D rho_i/Dt = -rho_i sum (u_j - u_i).grad W V_j
///   + delta h c0 sum psi_ij.grad W V_j, psi_ij = 2 (rho_j - rho_i) r_ji/|r_ij|^2
///   - (<grad rho>^L_i + <grad rho>^L_j);
/// * momentum: rho_i D u_i/Dt = -sum (p_j + p_i) grad W V_j + rho_i g
///   + alpha h c0 rho0 sum pi_ij grad W V_j, pi_ij = (u_j - u_i).r_ji/|r_ij|^2;
/// * XSPH: D r_i/Dt = u_i + eps_X sum (u_j - u_i) W_ij V_j.
#[inline]
pub fn second_pass(
    i: usize,
    neighbours: &[u32],
    f: &Fields,
    grad_rho: &[Vec2],
    k: &Kernel,
    s: &SchemeParams,
) -> Rates {
    let ri = f.r[i];
    let ui = f.u[i];
    let rhoi = f.rho[i];
    let pi = f.p[i];
    let gi = grad_rho[i];
    let tiny = 1e-12 * k.h * k.h;
    let mut div = 0.0; // sum (u_j - u_i).grad W V_j
    let mut diff = 0.0; // sum psi_ij.grad W V_j
    let mut press = Vec2::zeros(); // sum (p_j + p_i) grad W V_j
    let mut visc = Vec2::zeros(); // sum pi_ij grad W V_j
    let mut xsph = Vec2::zeros(); // sum (u_j - u_i) W V_j
    for &j in neighbours {
        let j = j as usize;
        let rij = ri - f.r[j];
        let r2 = rij.norm_squared();
        let (w, fw) = k.w_and_f(r2);
        if fw == 0.0 || r2 < tiny {
            continue;
        }
        let vj = f.vol[j];
        let fv = fw * vj; // grad W V_j = fv r_ij
        let uji = f.u[j] - ui;
        let u_dot_r = uji.dot(&rij);
        div += fv * u_dot_r;
        // psi_ij.grad W V_j = fv [2 (rho_j - rho_i) r_ji.r_ij/r^2 - (G_i + G_j).r_ij]
        //                   = fv [-2 (rho_j - rho_i) - (G_i + G_j).r_ij].
        diff += fv * (-2.0 * (f.rho[j] - rhoi) - (gi + grad_rho[j]).dot(&rij));
        press += (f.p[j] + pi) * fv * rij;
        // pi_ij = (u_j - u_i).r_ji/r^2 = -u_dot_r/r^2.
        visc += (-u_dot_r / r2) * fv * rij;
        xsph += (w * vj) * uji;
    }
    let h = k.h;
    Rates {
        dr: ui + s.xsph * xsph,
        du: (-press + s.alpha * h * s.c0 * s.rho0 * visc) / rhoi + s.gravity,
        drho: -rhoi * div + s.delta * h * s.c0 * diff,
    }
}
