//! Collocation of c phi = int (G dphi/dn - phi dG/dn) ds at the boundary points,
//! assembled in parallel (one row per task), factorized once with faer's LU with
//! partial pivoting, and solved for any number of right-hand sides (phi, then
//! phi_t) with a residual check.

use faer::prelude::*;
use faer::Mat;
use rayon::prelude::*;
use tank::math::{Real, Vec2};

use crate::green::{panel_integrals, singular_integrals, Panel};
use crate::mesh::{Boundary, Side};
use crate::BemError;

/// Below this many nodes the assembly runs serially: the rows are too cheap
/// for threads to pay on a shared machine (measured: 244 nodes took 4 ms on one
/// thread and 18-27 ms on two while another build ran).
pub const PARALLEL_MIN: usize = 400;

/// The assembled and factorized boundary system of one geometry.
pub struct System {
    m: usize,
    /// H_ij with the free term on the diagonal (row sums zero: rigid mode), row-major M x M.
    h: Vec<Real>,
    /// G per element end, row-major M x 2M (column 2e + k for end k of element e).
    g: Vec<Real>,
    a: Mat<Real>,
    lu: faer::linalg::solvers::PartialPivLu<Real>,
    dirichlet: Vec<bool>,
    fs_element: Vec<bool>,
    points: Vec<Vec2>,
    anorm: Real,
}

/// Boundary data or solution: phi at every point, dphi/dn at both ends of every element.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryField {
    /// phi per point (m^2/s for the potential, m^2/s^2 for phi_t).
    pub phi: Vec<Real>,
    /// dphi/dn per element end (m/s, or m/s^2 for phi_t).
    pub q: Vec<[Real; 2]>,
}

impl System {
    /// Assembles (in parallel over rows, on rayon's current pool) and factorizes the system.
    pub fn new(b: &Boundary) -> Self {
        let m = b.len();
        Self::assemble(b, m >= PARALLEL_MIN && rayon::current_num_threads() > 1)
    }

    /// Assembles and factorizes, in parallel over rows or serially (the serial twin).
    pub fn assemble(b: &Boundary, parallel: bool) -> Self {
        let m = b.len();
        let elems: Vec<(usize, usize, Panel)> = (0..m)
            .map(|e| {
                let (i0, i1) = b.element_points(e);
                (i0, i1, Panel::new(b.points[i0], b.points[i1]))
            })
            .collect();
        let mut h = vec![0.0; m * m];
        let mut g = vec![0.0; m * 2 * m];
        let row = |i: usize, hrow: &mut [Real], grow: &mut [Real]| {
            let x = b.points[i];
            for (e, (i0, i1, panel)) in elems.iter().enumerate() {
                let (i0, i1) = (*i0, *i1);
                let r = if i0 == i {
                    singular_integrals(panel.a, panel.b, true)
                } else if i1 == i {
                    singular_integrals(panel.a, panel.b, false)
                } else {
                    panel_integrals(x, panel)
                };
                hrow[i0] += r.h0;
                hrow[i1] += r.h1;
                grow[2 * e] = r.g0;
                grow[2 * e + 1] = r.g1;
            }
            // Free term from the rigid mode: phi = 1 gives c_i = -sum_j h_ij.
            hrow[i] = 0.0;
            let s: Real = hrow.iter().sum();
            hrow[i] = -s;
        };
        if parallel {
            h.par_chunks_mut(m)
                .zip(g.par_chunks_mut(2 * m))
                .enumerate()
                .with_max_len(8)
                .for_each(|(i, (hrow, grow))| row(i, hrow, grow));
        } else {
            h.chunks_mut(m)
                .zip(g.chunks_mut(2 * m))
                .enumerate()
                .for_each(|(i, (hrow, grow))| row(i, hrow, grow));
        }
        let fs_element: Vec<bool> = (0..m).map(|e| b.side[e] == Side::FreeSurface).collect();
        let a = Mat::from_fn(m, m, |i, j| {
            if b.dirichlet[j] {
                // Unknown dphi/dn at a free-surface point, shared by its free-surface elements.
                let prev = (j + m - 1) % m;
                let mut v = 0.0;
                if fs_element[j] {
                    v -= g[i * 2 * m + 2 * j];
                }
                if fs_element[prev] {
                    v -= g[i * 2 * m + 2 * prev + 1];
                }
                v
            } else {
                h[i * m + j]
            }
        });
        let anorm = (0..m)
            .map(|i| (0..m).map(|j| a[(i, j)].abs()).sum::<Real>())
            .fold(0.0, Real::max);
        let lu = a.partial_piv_lu();
        Self {
            m,
            h,
            g,
            a,
            lu,
            dirichlet: b.dirichlet.clone(),
            fs_element,
            points: b.points.clone(),
            anorm,
        }
    }

    /// Solves with `known`: phi at Dirichlet points and dphi/dn at the ends of
    /// solid elements (other entries ignored). Returns the full boundary field.
    pub fn solve(&self, known: &BoundaryField) -> Result<BoundaryField, BemError> {
        let m = self.m;
        let row = |i: usize| {
            let hrow = &self.h[i * m..(i + 1) * m];
            let grow = &self.g[i * 2 * m..(i + 1) * 2 * m];
            let mut s = 0.0;
            for j in 0..m {
                if self.dirichlet[j] {
                    s -= hrow[j] * known.phi[j];
                }
                if !self.fs_element[j] {
                    s += grow[2 * j] * known.q[j][0] + grow[2 * j + 1] * known.q[j][1];
                }
            }
            s
        };
        let rhs: Vec<Real> = if m >= PARALLEL_MIN {
            (0..m).into_par_iter().map(row).collect()
        } else {
            (0..m).map(row).collect()
        };
        let bmat = Mat::from_fn(m, 1, |i, _| rhs[i]);
        let x = self.lu.solve(&bmat);
        // Residual check: faer returns NaN or garbage silently for a singular matrix.
        let ax = &self.a * &x;
        let mut worst = (0usize, 0.0);
        let mut xmax: Real = 0.0;
        let mut bmax: Real = 0.0;
        for i in 0..m {
            let r = (ax[(i, 0)] - rhs[i]).abs();
            xmax = xmax.max(x[(i, 0)].abs());
            bmax = bmax.max(rhs[i].abs());
            // NaN residuals win, so that a NaN solution names its node.
            if r.is_nan() || r > worst.1 {
                worst = (i, r);
            }
        }
        let scale = self.anorm * xmax + bmax;
        let rel = worst.1 / scale.max(Real::MIN_POSITIVE);
        if !rel.is_finite() || rel > 1e-8 || !xmax.is_finite() {
            let p = self.points[worst.0];
            return Err(BemError::Singular {
                node: worst.0,
                x: p.x,
                y: p.y,
                residual: rel,
            });
        }
        let mut out = known.clone();
        for j in 0..m {
            if self.dirichlet[j] {
                let prev = (j + m - 1) % m;
                if self.fs_element[j] {
                    out.q[j][0] = x[(j, 0)];
                }
                if self.fs_element[prev] {
                    out.q[prev][1] = x[(j, 0)];
                }
            } else {
                out.phi[j] = x[(j, 0)];
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{build, Paddle, WallSpacing};
    use tank::wavemaker::RigidMotion;

    /// A harmonic field e^{ky} cos kx in a rectangle, boundary data exact: the
    /// solved phi (walls) and dphi/dn (free surface) converge at second order
    /// away from the free-surface/wall corners and at first order at them
    /// (the known behaviour of a Dirichlet-Neumann double node with collocation).
    #[test]
    fn harmonic_field_converges_at_second_order_away_from_corners() {
        let errs: Vec<(Real, Real)> = [20usize, 40]
            .iter()
            .map(|&n| {
                let fs: Vec<Vec2> = (0..=n)
                    .map(|j| Vec2::new(2.0 * j as Real / n as Real, 0.0))
                    .collect();
                let sp = WallSpacing {
                    vertical: 2.0 / n as Real,
                    bottom: 2.0 / n as Real,
                    bottom_grading: None,
                };
                let b = build(&fs, 1.0, 2.0, Paddle::None, RigidMotion::fixed(), sp);
                let sys = System::new(&b);
                let k = 1.3;
                let f = |p: Vec2| (k * p.y).exp() * (k * p.x).cos();
                let grad = |p: Vec2| {
                    Vec2::new(
                        -k * (k * p.y).exp() * (k * p.x).sin(),
                        k * (k * p.y).exp() * (k * p.x).cos(),
                    )
                };
                let known = BoundaryField {
                    phi: b.points.iter().map(|&p| f(p)).collect(),
                    q: (0..b.len())
                        .map(|e| {
                            let (pa, pb) = b.element(e);
                            let nn = b.normal(e);
                            [grad(pa).dot(&nn), grad(pb).dot(&nn)]
                        })
                        .collect(),
                };
                let sol = sys.solve(&known).expect("solves");
                let (mut inner, mut corner): (Real, Real) = (0.0, 0.0);
                for j in 0..b.len() {
                    let p = b.points[j];
                    let e = (sol.phi[j] - known.phi[j])
                        .abs()
                        .max((sol.q[j][0] - known.q[j][0]).abs())
                        .max((sol.q[j][1] - known.q[j][1]).abs());
                    let near = (p - Vec2::new(0.0, 0.0))
                        .norm()
                        .min((p - Vec2::new(2.0, 0.0)).norm());
                    if near > 0.3 {
                        inner = inner.max(e);
                    } else {
                        corner = corner.max(e);
                    }
                }
                (inner, corner)
            })
            .collect();
        assert!(errs[1].0 < 0.3 * errs[0].0, "{errs:?}");
        assert!(errs[1].0 < 1e-3, "{errs:?}");
        assert!(errs[1].1 < 0.6 * errs[0].1, "{errs:?}");
    }
}

#[cfg(test)]
mod twins {
    use super::*;
    use crate::mesh::{build, Paddle, WallSpacing};
    use tank::wavemaker::RigidMotion;

    /// The parallel assembly is the serial one, bit for bit (each row is computed by one task).
    #[test]
    fn parallel_and_serial_assembly_agree() {
        let fs: Vec<Vec2> = (0..=30)
            .map(|j| Vec2::new(j as Real / 10.0, 0.05 * (j as Real).sin()))
            .collect();
        let sp = WallSpacing {
            vertical: 0.1,
            bottom: 0.2,
            bottom_grading: None,
        };
        let b = build(&fs, 1.0, 3.0, Paddle::Piston, RigidMotion::fixed(), sp);
        let p = System::assemble(&b, true);
        let s = System::assemble(&b, false);
        assert_eq!(p.h, s.h);
        assert_eq!(p.g, s.g);
    }
}
