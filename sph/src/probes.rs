//! Kernel-based wave probes. The free-surface elevation on the vertical line
//! x = x_p is the height where the kernel-interpolated fill fraction
//! F(y) = sum_j W(|(x_p, y) - r_j|) V_j crosses 1/2, the first crossing met coming
//! down from above the highest particle near the line, refined by bisection.
//!
//! Next to a wall half of the kernel's support lies outside the water and F
//! under-fills (F is 1/2 inside still water at a vertical wall): the walls are
//! given as mirror lines, and F at a point within a support of a wall adds the
//! fluid seen from the point's mirror image, as the ghosts do for the solver.

use tank::math::{Real, Vec2};

use crate::kernel::Kernel;
use crate::neighbours::CellGrid;

/// How eta is measured, as written in summary.json.
pub const PROBE_METHOD: &str = "eta(x) is the height on the vertical line at x where the kernel fill fraction sum_j W V_j of the fluid particles crosses 1/2 (first crossing from above, bisection to 1e-6 dx)";

/// Measures the elevation of the free surface on vertical lines.
#[derive(Debug)]
pub struct ProbeField<'a> {
    grid: CellGrid,
    r: &'a [Vec2],
    vol: Vec<Real>,
    kernel: Kernel,
    dx: Real,
    bin: Real,
    x0: Real,
    top: Vec<Real>,
    /// The lowest particle's height: below it a probe line has no surface.
    ylow: Real,
    mirrors: Vec<MirrorLine>,
}

/// A straight wall for the probes: the line through `point` with the unit normal
/// `normal` (into the water), for query points with `y_min <= y <= y_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MirrorLine {
    /// A point of the wall (m).
    pub point: Vec2,
    /// Unit normal into the water.
    pub normal: Vec2,
    /// Lowest height (m) of the points it mirrors.
    pub y_min: Real,
    /// Highest height (m) of the points it mirrors.
    pub y_max: Real,
}

impl<'a> ProbeField<'a> {
    /// Prepares probes over fluid positions `r` with densities `rho` and particle masses `mass`.
    pub fn new(r: &'a [Vec2], rho: &[Real], mass: &[Real], kernel: Kernel, dx: Real) -> Self {
        let grid = CellGrid::build(r, kernel.support);
        let vol = rho.iter().zip(mass).map(|(&d, &m)| m / d).collect();
        let bin = kernel.support;
        let x0 = r.iter().map(|p| p.x).fold(Real::INFINITY, Real::min) - bin;
        let x1 = r.iter().map(|p| p.x).fold(Real::NEG_INFINITY, Real::max) + bin;
        let nb = if x1 > x0 {
            ((x1 - x0) / bin).ceil() as usize + 1
        } else {
            1
        };
        let mut top = vec![Real::NEG_INFINITY; nb];
        for p in r {
            let b = ((p.x - x0) / bin).floor() as usize;
            if let Some(t) = top.get_mut(b) {
                *t = t.max(p.y);
            }
        }
        let ylow = r.iter().map(|p| p.y).fold(Real::INFINITY, Real::min);
        Self {
            grid,
            r,
            vol,
            kernel,
            dx,
            bin,
            x0,
            top,
            ylow,
            mirrors: Vec::new(),
        }
    }

    /// The walls beside the water, mirrored into the fill fraction near them.
    pub fn with_walls(mut self, walls: Vec<MirrorLine>) -> Self {
        self.mirrors = walls;
        self
    }

    /// The fill fraction F at a point.
    pub fn fill(&self, p: Vec2) -> Real {
        let mut s = 0.0;
        self.grid.for_each_near(p, |j| {
            s += self.kernel.w((p - self.r[j]).norm_squared()) * self.vol[j]
        });
        for m in &self.mirrors {
            let d = (p - m.point).dot(&m.normal);
            if p.y < m.y_min || p.y > m.y_max || d < 0.0 || d >= self.kernel.support {
                continue;
            }
            let q = p - 2.0 * d * m.normal;
            self.grid.for_each_near(q, |j| {
                s += self.kernel.w((q - self.r[j]).norm_squared()) * self.vol[j]
            });
        }
        s
    }

    /// Elevation eta (m) at x, or None where no water is within the support of the line.
    pub fn elevation(&self, x: Real) -> Option<Real> {
        let b0 = ((x - self.kernel.support - self.x0) / self.bin)
            .floor()
            .max(0.0) as usize;
        let b1 = (((x + self.kernel.support - self.x0) / self.bin)
            .floor()
            .max(0.0) as usize)
            .min(self.top.len() - 1);
        let ymax = self
            .top
            .get(b0..=b1)?
            .iter()
            .copied()
            .fold(Real::NEG_INFINITY, Real::max);
        if !ymax.is_finite() {
            return None;
        }
        let step = 0.25 * self.dx;
        let mut hi = ymax + self.kernel.support;
        let ylow = self.ylow;
        let mut lo = hi - step;
        loop {
            if self.fill(Vec2::new(x, lo)) >= 0.5 {
                break;
            }
            hi = lo;
            lo -= step;
            if lo < ylow {
                return None;
            }
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.fill(Vec2::new(x, mid)) >= 0.5 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-6 * self.dx {
                break;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tank::case::KernelKind;

    #[test]
    fn flat_lattice_reads_zero_and_follows_a_step() {
        let dx = 0.02;
        let k = Kernel::new(KernelKind::Gaussian, 4.0 / 3.0 * dx);
        let mut r = Vec::new();
        for i in 0..100 {
            // The columns right of x = 1 hold two more rows: the surface is at +2 dx there.
            let rows = if i >= 50 { 52 } else { 50 };
            for j in 0..rows {
                r.push(Vec2::new(
                    (i as Real + 0.5) * dx,
                    -1.0 + (j as Real + 0.5) * dx,
                ));
            }
        }
        let rho = vec![1000.0; r.len()];
        let m = vec![1000.0 * dx * dx; r.len()];
        let p = ProbeField::new(&r, &rho, &m, k, dx);
        let eta = p.elevation(0.5).expect("water");
        assert!(eta.abs() < 0.02 * dx, "eta = {eta}");
        let eta = p.elevation(1.5).expect("water");
        assert!((eta - 2.0 * dx).abs() < 0.02 * dx, "eta = {eta}");
        assert!(p.elevation(5.0).is_none());
    }

    #[test]
    fn wall_mirror_restores_the_level_at_a_wall() {
        // Still water of 50 rows in [0, 1] between walls at x = 0 and x = 1: without
        // the walls the level reads low within a support of them; with the two
        // mirror lines it reads the level everywhere.
        let dx = 0.02;
        let k = Kernel::new(KernelKind::Gaussian, 4.0 / 3.0 * dx);
        let mut r = Vec::new();
        for i in 0..50 {
            for j in 0..50 {
                r.push(Vec2::new(
                    (i as Real + 0.5) * dx,
                    -1.0 + (j as Real + 0.5) * dx,
                ));
            }
        }
        let rho = vec![1000.0; r.len()];
        let m = vec![1000.0 * dx * dx; r.len()];
        let bare = ProbeField::new(&r, &rho, &m, k, dx);
        let low = bare.elevation(0.5 * dx).expect("water");
        assert!(low < -0.3 * dx, "without the wall eta = {low}");
        let walls = vec![
            MirrorLine {
                point: Vec2::new(0.0, 0.0),
                normal: Vec2::new(1.0, 0.0),
                y_min: -1.0,
                y_max: 1.0,
            },
            MirrorLine {
                point: Vec2::new(1.0, 0.0),
                normal: Vec2::new(-1.0, 0.0),
                y_min: -1.0,
                y_max: 1.0,
            },
        ];
        let p = ProbeField::new(&r, &rho, &m, k, dx).with_walls(walls);
        for x in [0.5 * dx, 0.25, 0.5, 1.0 - 0.5 * dx] {
            let eta = p.elevation(x).expect("water");
            assert!(eta.abs() < 0.02 * dx, "x = {x}: eta = {eta}");
        }
    }
}
