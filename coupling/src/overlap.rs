//! The overlap zone: the BEM flow sampled on columns, interpolated in space and
//! time for the SPH, and the relaxation weight.
//!
//! The BEM's interior evaluation (boundary integral with the nearest node's
//! Taylor field subtracted, `bem::interior`) is too costly to call for every
//! particle at every SPH step, so it is done once per BEM time level on a fixed
//! set of columns x_i (spacing `coupling.sample_dx`) at the terrain-following
//! heights y = -H + s_j (H + eta(x_i)), s_j = (j + 1/2)/n (points strictly
//! inside the water, so the integral is never taken on the boundary). Between
//! columns the fields are cubic in x (four-point Lagrange); along a column linear in s, and linearly
//! extrapolated above the top level (a particle above the BEM's surface gets the
//! continued profile, clamped at s = 1.1). Between two BEM time levels the
//! sampled fields are linear in time.

use tank::math::{Real, Vec2};

/// The relaxation weight of Jacobsen, Fuhrman & Fredsoe (2012), eq. (9):
/// w(chi) = 1 - (exp(chi^3.5) - 1)/(exp(1) - 1), chi = (x - x_c)/L_o clamped to [0, 1]:
/// 1 (the BEM's value) at x_c, 0 (the SPH's own value) at x_c + L_o.
pub fn relaxation_weight(chi: Real) -> Real {
    let c = chi.clamp(0.0, 1.0);
    1.0 - (c.powf(3.5).exp() - 1.0) / (std::f64::consts::E - 1.0)
}

/// The four columns around x and their cubic Lagrange weights (x clamped to the
/// columns; the stencil shifted inward at the ends). Cubic, not linear: the
/// moving wall follows the depth-averaged velocity between columns, and a linear
/// interpolation of a wave of k dx_s = 0.35 (the packet's shortest component on
/// columns 0.1 H apart) is off by (k dx_s)^2/8 = 1.5% of its amplitude between
/// them, a drift of the wall against the flux through x_c that the mass balance
/// reads; the cubic's error is (k dx_s)^4 3/128 = 3.5e-4.
fn stencil(xs: &[Real], x: Real) -> (usize, [Real; 4]) {
    let n = xs.len();
    let dx = xs[1] - xs[0];
    let f = ((x - xs[0]) / dx).clamp(0.0, (n - 1) as Real);
    if n < 4 {
        let i = (f.floor() as usize).min(n - 2);
        let w = f - i as Real;
        return (i, [1.0 - w, w, 0.0, 0.0]);
    }
    let b = (f.floor() as usize).clamp(1, n - 3);
    let w = f - b as Real;
    (
        b - 1,
        [
            -w * (w - 1.0) * (w - 2.0) / 6.0,
            (w + 1.0) * (w - 1.0) * (w - 2.0) / 2.0,
            -(w + 1.0) * w * (w - 2.0) / 2.0,
            (w + 1.0) * w * (w - 1.0) / 6.0,
        ],
    )
}

/// The columns of `xs` the interpolation at x reads (the stencil of
/// [`Slice::eta_at`], [`Slice::flux_at`] and the others).
pub fn columns_at(xs: &[Real], x: Real) -> std::ops::Range<usize> {
    let (i, _) = stencil(xs, x);
    i..(i + 4).min(xs.len())
}

/// The BEM flow on the sampling columns at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// Time (s).
    pub t: Real,
    /// Column positions (m), increasing and evenly spaced.
    pub xs: Vec<Real>,
    /// Free-surface elevation at each column (m).
    pub eta: Vec<Real>,
    /// Number of levels per column.
    pub levels: usize,
    /// Velocity at column i, level j: `u[i * levels + j]` (m/s).
    pub u: Vec<Vec2>,
    /// Depth-averaged horizontal velocity Q/(H + eta) at each column (m/s): the
    /// midpoint rule in s on the levels, which are the midpoints of n equal cells.
    pub mean_u: Vec<Real>,
    /// Still water depth (m).
    pub depth: Real,
    /// Pressure over density at column i, level j, as `u` (m^2/s^2); empty if not
    /// sampled (see [`Slice::with_pressure`]).
    pub p: Vec<Real>,
}

impl Slice {
    /// The sampling points of columns `xs` with elevations `eta`: y = -H + s_j (H + eta).
    pub fn points(xs: &[Real], eta: &[Real], levels: usize, depth: Real) -> Vec<Vec2> {
        let mut p = Vec::with_capacity(xs.len() * levels);
        for (&x, &e) in xs.iter().zip(eta) {
            for j in 0..levels {
                let s = (j as Real + 0.5) / levels as Real;
                p.push(Vec2::new(x, -depth + s * (depth + e)));
            }
        }
        p
    }

    /// A slice from the velocities at [`Slice::points`].
    pub fn new(
        t: Real,
        xs: Vec<Real>,
        eta: Vec<Real>,
        levels: usize,
        depth: Real,
        u: Vec<Vec2>,
    ) -> Self {
        let mean_u = (0..xs.len())
            .map(|i| {
                u[i * levels..(i + 1) * levels]
                    .iter()
                    .map(|v| v.x)
                    .sum::<Real>()
                    / levels as Real
            })
            .collect();
        Self {
            t,
            xs,
            eta,
            levels,
            u,
            mean_u,
            depth,
            p: vec![],
        }
    }

    /// The slice with the pressure over density at [`Slice::points`] (m^2/s^2).
    pub fn with_pressure(mut self, p: Vec<Real>) -> Self {
        assert_eq!(p.len(), self.u.len(), "one pressure per sampling point");
        self.p = p;
        self
    }

    fn stencil(&self, x: Real) -> (usize, [Real; 4]) {
        stencil(&self.xs, x)
    }

    /// sum_k l_k f(i + k) over the stencil of x (the zero weights of the linear
    /// fallback are skipped: their columns may not exist).
    fn interpolate<T>(&self, x: Real, f: impl Fn(usize) -> T) -> T
    where
        T: std::ops::Add<Output = T> + std::ops::Mul<Real, Output = T>,
    {
        let (i, l) = self.stencil(x);
        let mut s = f(i) * l[0];
        for (k, &w) in l.iter().enumerate().skip(1) {
            if w != 0.0 {
                s = s + f(i + k) * w;
            }
        }
        s
    }

    /// Elevation (m) at x, cubic between columns.
    pub fn eta_at(&self, x: Real) -> Real {
        self.interpolate(x, |k| self.eta[k])
    }

    /// Depth-averaged horizontal velocity (m/s) at x.
    pub fn mean_u_at(&self, x: Real) -> Real {
        self.interpolate(x, |k| self.mean_u[k])
    }

    /// Volume flux Q = (H + eta) mean_u (m^2/s) at x.
    pub fn flux_at(&self, x: Real) -> Real {
        self.interpolate(x, |k| (self.depth + self.eta[k]) * self.mean_u[k])
    }

    /// Level index and weight of height y in column i: linear in s between the
    /// levels, extrapolated below the first (down to the bottom, s = 0) and above the
    /// last (to s = 1.1). Below the first level the extrapolation from the first two
    /// carries the vertical velocity down to about zero at the bottom, and with it
    /// dv/dy = -du/dx: held constant there, the flow would have the
    /// full du/dx as divergence in the bottom layer (half a level, H/24 with 12
    /// levels), which compressed and stretched the buffer's bottom rows.
    fn level(&self, i: usize, y: Real) -> (usize, Real) {
        let n = self.levels;
        let s = ((y + self.depth) / (self.depth + self.eta[i])).clamp(0.0, 1.1);
        let f = (s * n as Real - 0.5).clamp(-0.5, (n - 1) as Real + 0.6 * n as Real);
        let j = (f.floor().max(0.0) as usize).min(n - 2);
        (j, f - j as Real)
    }

    fn column_velocity(&self, i: usize, y: Real) -> Vec2 {
        let (j, w) = self.level(i, y);
        let col = &self.u[i * self.levels..(i + 1) * self.levels];
        (1.0 - w) * col[j] + w * col[j + 1]
    }

    fn column_pressure(&self, i: usize, y: Real) -> Real {
        let (j, w) = self.level(i, y);
        let col = &self.p[i * self.levels..(i + 1) * self.levels];
        (1.0 - w) * col[j] + w * col[j + 1]
    }

    /// Velocity (m/s) at a point: linear in s along the four nearest columns, cubic between them.
    pub fn velocity_at(&self, p: Vec2) -> Vec2 {
        self.interpolate(p.x, |k| self.column_velocity(k, p.y))
    }

    /// Pressure over density (m^2/s^2) at p, interpolated as the velocity; needs a
    /// slice made [`Slice::with_pressure`].
    pub fn pressure_at(&self, p: Vec2) -> Real {
        assert!(
            !self.p.is_empty(),
            "the slice was sampled without its pressure"
        );
        self.interpolate(p.x, |k| self.column_pressure(k, p.y))
    }
}

/// Two consecutive slices and linear interpolation in time between them.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeWindow {
    /// The earlier slice.
    pub a: Slice,
    /// The later slice.
    pub b: Slice,
}

impl TimeWindow {
    /// The weight of the later slice at t, clamped to [0, 1]: never an extrapolation
    /// (after the BEM has stopped, its last level stands).
    fn weight(&self, t: Real) -> Real {
        let d = self.b.t - self.a.t;
        if d <= 0.0 {
            return 0.0;
        }
        ((t - self.a.t) / d).clamp(0.0, 1.0)
    }
    /// Elevation (m) at x and time t.
    pub fn eta_at(&self, x: Real, t: Real) -> Real {
        let w = self.weight(t);
        (1.0 - w) * self.a.eta_at(x) + w * self.b.eta_at(x)
    }
    /// Velocity (m/s) at p and time t.
    pub fn velocity_at(&self, p: Vec2, t: Real) -> Vec2 {
        let w = self.weight(t);
        (1.0 - w) * self.a.velocity_at(p) + w * self.b.velocity_at(p)
    }
    /// Volume flux (m^2/s) at x and time t.
    pub fn flux_at(&self, x: Real, t: Real) -> Real {
        let w = self.weight(t);
        (1.0 - w) * self.a.flux_at(x) + w * self.b.flux_at(x)
    }
    /// Pressure over density (m^2/s^2) at p and t, linear in time.
    pub fn pressure_at(&self, p: Vec2, t: Real) -> Real {
        let w = self.weight(t);
        (1.0 - w) * self.a.pressure_at(p) + w * self.b.pressure_at(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn weight_goes_from_one_to_zero() {
        assert_relative_eq!(relaxation_weight(0.0), 1.0);
        assert_relative_eq!(relaxation_weight(1.0), 0.0, epsilon = 1e-15);
        assert_relative_eq!(relaxation_weight(-1.0), 1.0);
        assert_relative_eq!(relaxation_weight(2.0), 0.0, epsilon = 1e-15);
        let mut last = 1.0;
        for i in 1..=100 {
            let w = relaxation_weight(i as Real / 100.0);
            assert!(w < last);
            last = w;
        }
    }

    /// Between two levels the fields are linear in time; outside them the nearer
    /// level stands (after the BEM has stopped, the strip of BEM water between x_c
    /// and the wall keeps its last elevation instead of being extrapolated).
    #[test]
    fn time_window_interpolates_and_never_extrapolates() {
        let slice = |t: Real, e: Real| {
            Slice::new(
                t,
                vec![0.0, 1.0],
                vec![e, e],
                2,
                1.0,
                vec![Vec2::zeros(); 4],
            )
        };
        let w = TimeWindow {
            a: slice(1.0, 0.1),
            b: slice(2.0, 0.3),
        };
        assert_relative_eq!(w.eta_at(0.5, 1.5), 0.2, epsilon = 1e-15);
        assert_relative_eq!(w.eta_at(0.5, 7.0), 0.3, epsilon = 1e-15);
        assert_relative_eq!(w.eta_at(0.5, 0.0), 0.1, epsilon = 1e-15);
    }

    /// A linear wave's velocity field is reproduced from its samples to the
    /// interpolation error, and the depth average is its flux over the depth.
    #[test]
    fn slice_interpolates_a_linear_wave() {
        let (h, g, a) = (1.0, 9.81, 0.01);
        let k = 2.0;
        let w = (g * k * (k * h as Real).tanh()).sqrt();
        let field = |p: Vec2| {
            let c = a * w / (k * h).sinh();
            Vec2::new(
                c * (k * (p.y + h)).cosh() * (k * p.x).cos(),
                c * (k * (p.y + h)).sinh() * (k * p.x).sin(),
            )
        };
        let xs: Vec<Real> = (0..41).map(|i| 0.05 * i as Real).collect();
        let eta: Vec<Real> = xs.iter().map(|&x| a * (k * x).cos()).collect();
        let levels = 16;
        let pts = Slice::points(&xs, &eta, levels, h);
        let u = pts.iter().map(|&p| field(p)).collect();
        let s = Slice::new(0.0, xs, eta, levels, h, u);
        let umax = a * w / (k * h).tanh();
        for &(x, y) in &[(0.33, -0.5), (1.01, -0.02), (1.5, -0.97), (0.7, 0.0)] {
            let p = Vec2::new(x, y);
            let e = (s.velocity_at(p) - field(p)).norm();
            assert!(e < 0.01 * umax, "at ({x}, {y}): {e:.3e} of {umax:.3e}");
        }
        // Flux: the integral of u_x from the bottom to the sampled surface,
        // a omega / (k sinh kH) sinh k(H + eta) cos kx (a omega/k cos kx to first order).
        for &x in &[0.2, 0.9, 1.6] {
            let e = a * (k * x).cos();
            let q = a * w / (k * (k * h).sinh()) * (k * (h + e)).sinh() * (k * x).cos();
            let err = (s.flux_at(x) - q).abs();
            assert!(err < 2e-3 * a * w / k, "flux at {x}: {err:.3e}");
        }
    }

    /// Between columns the depth-averaged velocity and the flux of a short wave
    /// (k dx_s = 0.35, the packet's shortest component on its columns) are exact to
    /// the cubic's error, (k dx_s)^4 3/128 = 3.5e-4 of the amplitude; a linear
    /// interpolation is off by up to (k dx_s)^2/8 = 1.5% midway and fails this.
    #[test]
    fn depth_average_between_columns_is_cubic() {
        let (h, sdx, k) = (1.0, 0.1, 3.5);
        let (a, u0) = (1e-3, 0.2); // tiny elevation, so the flux is u0 (H + eta) cos kx
        let xs: Vec<Real> = (0..30).map(|i| sdx * i as Real).collect();
        let eta: Vec<Real> = xs.iter().map(|&x| a * (k * x).sin()).collect();
        let levels = 8;
        let pts = Slice::points(&xs, &eta, levels, h);
        let u = pts
            .iter()
            .map(|p| Vec2::new(u0 * (k * p.x).cos(), 0.0))
            .collect();
        let s = Slice::new(0.0, xs, eta, levels, h, u);
        let mut worst: Real = 0.0;
        for i in 0..270 {
            let x = 0.1 + 0.01 * i as Real + 0.0037;
            worst = worst.max((s.mean_u_at(x) - u0 * (k * x).cos()).abs() / u0);
            let q = u0 * (k * x).cos() * (h + a * (k * x).sin());
            worst = worst.max((s.flux_at(x) - q).abs() / u0);
        }
        assert!(worst < 5e-4, "relative error {worst:.3e}");
    }
}
