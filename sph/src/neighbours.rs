//! Neighbour search: a uniform cell grid built by counting sort, and a flat
//! neighbour list (offsets + indices) with a skin, rebuilt when a point has
//! moved more than half the skin since the list was built.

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

/// For each query point i, the indices j of the points within `radius` of it
/// (i itself excluded when the query set is the point set), stored flat.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    /// offsets[i]..offsets[i+1] indexes `indices` for query i.
    pub offsets: Vec<u32>,
    /// Neighbour indices into the point set.
    pub indices: Vec<u32>,
    /// The radius the list was built with (m).
    pub radius: Real,
}

impl NeighbourList {
    /// Builds the list of `points` within `radius` of each `queries[i]`; if
    /// `exclude_self` the query i is point i and is left out. Each query is
    /// handled on its own (parallel over queries, order fixed): the result does
    /// not depend on the number of threads.
    pub fn build(points: &[Vec2], queries: &[Vec2], radius: Real, exclude_self: bool) -> Self {
        let grid = CellGrid::build(points, radius);
        let r2 = radius * radius;
        let lists: Vec<Vec<u32>> = queries
            .par_iter()
            .enumerate()
            .map(|(i, &q)| {
                let mut v = Vec::with_capacity(64);
                grid.for_each_near(q, |j| {
                    if (exclude_self && j == i) || (points[j] - q).norm_squared() >= r2 {
                        return;
                    }
                    v.push(j as u32);
                });
                v
            })
            .collect();
        let mut offsets = Vec::with_capacity(queries.len() + 1);
        offsets.push(0u32);
        let mut total = 0u32;
        for l in &lists {
            total += l.len() as u32;
            offsets.push(total);
        }
        let mut indices = Vec::with_capacity(total as usize);
        for l in lists {
            indices.extend_from_slice(&l);
        }
        Self {
            offsets,
            indices,
            radius,
        }
    }

    /// The neighbours of query i.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Mean number of neighbours per query.
    pub fn mean_count(&self) -> Real {
        let n = self.offsets.len().saturating_sub(1).max(1);
        self.indices.len() as Real / n as Real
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
    fn list_equals_brute_force() {
        let pts = cloud(2000);
        let r = 0.11;
        let list = NeighbourList::build(&pts, &pts, r, true);
        for i in (0..pts.len()).step_by(37) {
            let mut brute: Vec<u32> = (0..pts.len())
                .filter(|&j| j != i && (pts[j] - pts[i]).norm() < r)
                .map(|j| j as u32)
                .collect();
            let mut got = list.of(i).to_vec();
            brute.sort_unstable();
            got.sort_unstable();
            assert_eq!(got, brute, "query {i}");
        }
    }

    #[test]
    fn serial_and_parallel_agree() {
        let pts = cloud(5000);
        let par = NeighbourList::build(&pts, &pts, 0.07, true);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("pool");
        let ser = pool.install(|| NeighbourList::build(&pts, &pts, 0.07, true));
        assert_eq!(par.offsets, ser.offsets);
        assert_eq!(par.indices, ser.indices);
    }
}
