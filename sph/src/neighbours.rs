//! Neighbour search: uniform cell grids built by counting sort. [`CellGrid`]
//! indexes a set of points (the probes' fluid); [`SortedCells`] sorts the points
//! of a force evaluation by cell, so that each point's candidates are a few
//! contiguous ranges in memory, searched anew at every evaluation (no list kept
//! between them, so no skin and nothing to rebuild).

use rayon::prelude::*;
use tank::math::{Real, Vec2};

/// A uniform grid of square cells over a set of points, points sorted by cell
/// (counting sort), so that each cell's points are contiguous.
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    origin: Vec2,
    cell: Real,
    nx: usize,
    ny: usize,
    /// start[c]..start[c+1] is the range of `sorted` in cell c.
    start: Vec<u32>,
    /// Point indices sorted by cell.
    sorted: Vec<u32>,
}

impl CellGrid {
    /// Builds the grid of `points` with cells of side `cell` (m).
    pub fn build(points: &[Vec2], cell: Real) -> Self {
        let mut g = Self::default();
        g.rebuild(points, cell);
        g
    }

    /// Rebuilds in place, reusing the buffers.
    pub fn rebuild(&mut self, points: &[Vec2], cell: Real) {
        let (mut lo, mut hi) = (
            Vec2::repeat(Real::INFINITY),
            Vec2::repeat(Real::NEG_INFINITY),
        );
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if points.is_empty() {
            lo = Vec2::zeros();
            hi = Vec2::zeros();
        }
        self.origin = lo - Vec2::repeat(cell);
        self.cell = cell;
        self.nx = ((hi.x - self.origin.x) / cell).floor() as usize + 2;
        self.ny = ((hi.y - self.origin.y) / cell).floor() as usize + 2;
        let ncell = self.nx * self.ny;
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        for p in points {
            let c = self.cell_of(*p);
            self.start[c + 1] += 1;
        }
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
        self.sorted.clear();
        self.sorted.resize(points.len(), 0);
        let mut fill = self.start[..ncell].to_vec();
        for (i, p) in points.iter().enumerate() {
            let c = self.cell_of(*p);
            self.sorted[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
    }

    /// Cell coordinates of a point (clamped to the grid).
    #[inline]
    fn coords(&self, p: Vec2) -> (usize, usize) {
        let cx = ((p.x - self.origin.x) / self.cell).floor().max(0.0) as usize;
        let cy = ((p.y - self.origin.y) / self.cell).floor().max(0.0) as usize;
        (cx.min(self.nx - 1), cy.min(self.ny - 1))
    }

    #[inline]
    fn cell_of(&self, p: Vec2) -> usize {
        let (cx, cy) = self.coords(p);
        cy * self.nx + cx
    }

    /// The point indices sorted by cell (a locality-preserving order).
    pub fn sorted(&self) -> &[u32] {
        &self.sorted
    }

    /// Calls `f(j)` for every point j in the 3x3 block of cells around `p`
    /// (a superset of the points within one cell side of p), in a fixed order.
    #[inline]
    pub fn for_each_near(&self, p: Vec2, mut f: impl FnMut(usize)) {
        let (cx, cy) = self.coords(p);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.nx - 1);
        for y in cy.saturating_sub(1)..=(cy + 1).min(self.ny - 1) {
            let row = y * self.nx;
            let (a, b) = (
                self.start[row + x0] as usize,
                self.start[row + x1 + 1] as usize,
            );
            for &j in &self.sorted[a..b] {
                f(j as usize);
            }
        }
    }
}

/// Cells either side of a point's own that its neighbours within the search radius
/// can be in: cells of side radius / REACH.
const REACH: usize = 2;

/// The points of one force evaluation (two sets, fluid then ghosts, numbered on from
/// each other) sorted by cell, with their coordinates in that order. Cells are a half
/// of the search radius, so the points within the radius of any point are among the
/// (2 REACH + 1)^2 = 25 cells around its cell: five contiguous ranges of the sorted
/// points, one per row of cells, read in order from memory (twice as many candidates
/// as neighbours, where cells of the radius would give 2.9 times).
///
/// The coordinate arrays run on [`PAD`] entries past the points, far away from
/// them, so that a loop may read a few entries past its range's end. The sort is stable (a counting
/// sort by cell, then by point number), so the order depends only on the positions.
#[derive(Debug, Clone, Default)]
pub struct SortedCells {
    origin: Vec2,
    inv_cell: Real,
    nx: usize,
    ny: usize,
    /// start[c]..start[c+1] is the range of sorted positions in cell c.
    start: Vec<u32>,
    /// order[m]: the point at sorted position m.
    pub order: Vec<u32>,
    /// rank[i]: the sorted position of point i.
    pub rank: Vec<u32>,
    /// x in sorted order, then PAD entries far away (m).
    pub x: Vec<Real>,
    /// y in sorted order, then PAD entries far away (m).
    pub y: Vec<Real>,
}

/// Entries past the points in the sorted arrays (a SIMD load's width less one).
pub const PAD: usize = 3;

/// Where the padding entries sit (m): far from every point, with squares still finite.
pub const FAR: Real = 1e150;

impl SortedCells {
    /// Sorts the points `a` (numbered 0..) and `b` (numbered on from a.len()) by cells
    /// for a search radius `radius` (m), reusing the buffers. With `clip`, the grid
    /// covers at most that box (lower left, upper right corners): points beyond it go
    /// to its edge cells, so that a point thrown far away (a run gone wrong) costs
    /// nothing; they are still found by points within the radius of them.
    pub fn rebuild(&mut self, a: &[Vec2], b: &[Vec2], radius: Real, clip: Option<(Vec2, Vec2)>) {
        let n = a.len() + b.len();
        let (mut lo, mut hi) = (
            Vec2::repeat(Real::INFINITY),
            Vec2::repeat(Real::NEG_INFINITY),
        );
        for p in a
            .iter()
            .chain(b)
            .filter(|p| p.x.is_finite() && p.y.is_finite())
        {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if let Some((clo, chi)) = clip {
            lo = lo.sup(&clo);
            hi = hi.inf(&chi);
        }
        if !(lo.x <= hi.x && lo.y <= hi.y) {
            (lo, hi) = (Vec2::zeros(), Vec2::zeros());
        }
        // Cells of radius / REACH, or larger where the points are spread so thinly that
        // the grid would have many more cells than points (the candidates are then a
        // superset still).
        let extent = hi - lo;
        // A hair over radius / REACH, so that rounding in the cell index never puts
        // two points within the radius more than REACH cells apart.
        let mut cell = radius * (1.0 + 1e-12) / REACH as Real;
        let budget = 4.0 * (n as Real + 64.0);
        let cells = |c: Real| (extent.x / c + 1.0) * (extent.y / c + 1.0);
        let too_many = |c: Real| cells(c).partial_cmp(&budget) != Some(std::cmp::Ordering::Less);
        if too_many(cell) {
            cell = cell.max((extent.x.max(extent.y) / budget.sqrt()).max(Real::MIN_POSITIVE));
            while too_many(cell) {
                cell *= 2.0;
            }
        }
        self.inv_cell = 1.0 / cell;
        self.origin = lo;
        self.nx = (extent.x / cell).floor() as usize + 1;
        self.ny = (extent.y / cell).floor() as usize + 1;
        let ncell = self.nx * self.ny;
        // rank[i] holds point i's cell until the sort is done.
        let mut rank = std::mem::take(&mut self.rank);
        rank.clear();
        rank.extend(a.iter().chain(b).map(|&p| self.cell_of(p) as u32));
        self.rank = rank;
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        for &c in &self.rank {
            self.start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
        self.order.clear();
        self.order.resize(n, 0);
        {
            let mut fill = self.start[..ncell].to_vec();
            for (i, &c) in self.rank.iter().enumerate() {
                self.order[fill[c as usize] as usize] = i as u32;
                fill[c as usize] += 1;
            }
        }
        let na = a.len();
        let x_of = |i: u32| {
            let i = i as usize;
            if i < na {
                a[i].x
            } else {
                b[i - na].x
            }
        };
        // Within each cell by x (stable, by number at equal x): a row of cells is then
        // sorted by x, so that the neighbours of a point in each row are one run of the
        // row's range and the fours of candidates are mostly all in or all out.
        // Row by row in parallel (each row's points are one slice of the order).
        let (start, nx) = (&self.start, self.nx);
        let mut rows = Vec::with_capacity(self.ny);
        let mut rest: &mut [u32] = &mut self.order;
        for row in 0..self.ny {
            let len = (start[(row + 1) * nx] - start[row * nx]) as usize;
            let (head, tail) = std::mem::take(&mut rest).split_at_mut(len);
            rows.push((row, head));
            rest = tail;
        }
        rows.into_par_iter().for_each(|(row, points)| {
            let first = start[row * nx];
            for c in row * nx..(row + 1) * nx {
                let cell =
                    &mut points[(start[c] - first) as usize..(start[c + 1] - first) as usize];
                for k in 1..cell.len() {
                    let mut j = k;
                    while j > 0 && x_of(cell[j - 1]) > x_of(cell[j]) {
                        cell.swap(j - 1, j);
                        j -= 1;
                    }
                }
            }
        });
        for (m, &i) in self.order.iter().enumerate() {
            self.rank[i as usize] = m as u32;
        }
        self.x.clear();
        self.x.resize(n + PAD, FAR);
        self.y.clear();
        self.y.resize(n + PAD, FAR);
        self.x[..n]
            .par_iter_mut()
            .zip(self.y[..n].par_iter_mut())
            .zip(&self.order)
            .for_each(|((x, y), &i)| {
                let i = i as usize;
                let p = if i < na { a[i] } else { b[i - na] };
                (*x, *y) = (p.x, p.y);
            });
    }

    /// The position of sorted point m (m).
    #[inline(always)]
    pub fn r(&self, m: usize) -> Vec2 {
        Vec2::new(self.x[m], self.y[m])
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Bands of whole rows of cells, as ranges of sorted positions, in order: each
    /// with at least `min_points` points and REACH rows (but the last), so that the
    /// points within the search radius of a band's points are in it and its two
    /// neighbour bands.
    pub fn bands(&self, min_points: usize) -> Vec<(usize, usize)> {
        let mut out = vec![];
        let (mut first, mut rows) = (0, 0);
        for row in 0..self.ny {
            rows += 1;
            let end = self.start[(row + 1) * self.nx] as usize;
            if rows >= REACH && end - first >= min_points {
                out.push((first, end));
                (first, rows) = (end, 0);
            }
        }
        if first < self.len() || out.is_empty() {
            out.push((first, self.len()));
        }
        out
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Cell coordinates of a point (clamped to the grid; NaN to 0). The float to
    /// integer cast truncates toward zero and saturates, which is the floor here
    /// (negative values go to 0, the grid's first cell, as the clamp would).
    #[inline(always)]
    fn coords(&self, p: Vec2) -> (usize, usize) {
        let cx = ((p.x - self.origin.x) * self.inv_cell) as usize;
        let cy = ((p.y - self.origin.y) * self.inv_cell) as usize;
        (cx.min(self.nx - 1), cy.min(self.ny - 1))
    }

    #[inline(always)]
    fn cell_of(&self, p: Vec2) -> usize {
        let (cx, cy) = self.coords(p);
        cy * self.nx + cx
    }

    /// The ranges of sorted positions of the cells around `p`, one per row of cells:
    /// a superset of the points within the search radius of p.
    #[inline(always)]
    pub fn ranges(&self, p: Vec2) -> [(usize, usize); 2 * REACH + 1] {
        let mut out = [(0, 0); 2 * REACH + 1];
        if self.order.is_empty() {
            return out;
        }
        let (cx, cy) = self.coords(p);
        let x0 = cx.saturating_sub(REACH);
        let x1 = (cx + REACH).min(self.nx - 1);
        let y0 = cy.saturating_sub(REACH);
        for (k, y) in (y0..=(cy + REACH).min(self.ny - 1)).enumerate() {
            let row = y * self.nx;
            out[k] = (
                self.start[row + x0] as usize,
                self.start[row + x1 + 1] as usize,
            );
        }
        out
    }

    /// Calls `f(m)` for every sorted position m of a point within `radius` of `p`
    /// (radius at most the search radius of the build), in sorted order.
    #[inline]
    pub fn for_each_within(&self, p: Vec2, radius: Real, mut f: impl FnMut(usize)) {
        let r2 = radius * radius;
        for (a, b) in self.ranges(p) {
            for m in a..b {
                if (self.r(m) - p).norm_squared() < r2 {
                    f(m);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud(n: usize) -> Vec<Vec2> {
        // A deterministic scattered cloud (a low-discrepancy sequence).
        (0..n)
            .map(|i| {
                Vec2::new(
                    (i as Real * 0.618_034).fract() * 3.0,
                    (i as Real * 0.754_877).fract() * 2.0,
                )
            })
            .collect()
    }

    #[test]
    fn sorted_cells_find_exactly_the_points_within_the_radius() {
        let pts = cloud(2000);
        let extra: Vec<Vec2> = cloud(300)
            .iter()
            .map(|p| p * 0.5 + Vec2::new(-0.1, 2.0))
            .collect();
        let r = 0.11;
        let mut cells = SortedCells::default();
        cells.rebuild(&pts, &extra, r, None);
        let all: Vec<Vec2> = pts.iter().chain(&extra).copied().collect();
        for (i, &p) in all.iter().enumerate() {
            assert_eq!(cells.r(cells.rank[i] as usize), p);
            assert_eq!(cells.order[cells.rank[i] as usize] as usize, i);
        }
        for i in (0..all.len()).step_by(37) {
            let mut brute: Vec<usize> = (0..all.len())
                .filter(|&j| (all[j] - all[i]).norm() < r)
                .collect();
            let mut got = vec![];
            cells.for_each_within(all[i], r, |m| got.push(cells.order[m] as usize));
            brute.sort_unstable();
            got.sort_unstable();
            assert_eq!(got, brute, "point {i}");
        }
    }

    #[test]
    fn sorted_cells_survive_a_point_far_away() {
        // A point 1e300 m away (a run gone wrong) must neither overflow the grid nor
        // hide the neighbours of the others.
        let mut pts = cloud(500);
        pts.push(Vec2::new(1e300, -1e300));
        pts.push(Vec2::new(Real::NAN, 0.0));
        let brute = pts.iter().filter(|p| (*p - pts[0]).norm() < 0.2).count();
        for clip in [None, Some((Vec2::new(-1.0, -1.0), Vec2::new(4.0, 3.0)))] {
            let mut cells = SortedCells::default();
            cells.rebuild(&pts, &[], 0.2, clip);
            assert!(cells.start.len() < 10 * pts.len(), "{clip:?}");
            let mut got = 0;
            cells.for_each_within(pts[0], 0.2, |_| got += 1);
            assert_eq!(got, brute, "{clip:?}");
        }
    }
}
