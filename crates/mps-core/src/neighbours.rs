//! Neighbour search on a uniform cell grid filled by counting sort.
//!
//! The list is built for the largest interaction radius plus a skin, and
//! every phase reuses it, filtering by its own radius, for as long as it
//! still holds every pair within that radius (a Verlet list): until some
//! particle has moved half the skin from where the list was built, which at
//! the slow speeds of sloshing takes several steps.

use rayon::prelude::*;

/// Cells per radius along each axis. With cells of half the radius the
/// candidates of a particle fill 5 x 5 cells, 2.5 radii on a side, against
/// 3 radii with cells of one radius: about 30% fewer distance tests, for a
/// grid four times as fine (still a fraction of the particle count).
const CELLS_PER_RADIUS: usize = 2;

/// Room left above the largest neighbour count when the stride grows, so
/// that a count creeping up by one or two does not force another gather
/// pass; about a tenth of the 34 neighbours of a particle in the bulk at
/// the default radius, which is what the list's memory grows by.
const STRIDE_SLACK: usize = 4;

/// Neighbours of every particle within `radius`, in a fixed stride per
/// particle (grown on demand). Each particle's neighbours are sorted by
/// index: the list is the same whatever the thread count, gathers walk memory
/// forwards, and PPE rows come out with their columns sorted.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    radius: f64,
    stride: usize,
    count: Vec<u32>,
    index: Vec<u32>,
    cell_of: Vec<u32>,
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
    /// Positions in `sorted` order, so that the candidates of a cell row are
    /// read from contiguous memory.
    sorted_position: Vec<[f64; 2]>,
}

/// The cell grid covering a particle set.
#[derive(Clone, Copy, Debug)]
struct Grid {
    origin: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
}

impl Grid {
    /// The grid over the particles of `position` that are `present`.
    fn covering(position: &[[f64; 2]], cell: f64, present: &(impl Fn(usize) -> bool + Sync)) -> Self {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for x in (0..position.len()).filter(|&i| present(i)).map(|i| position[i]) {
            for d in 0..2 {
                lo[d] = lo[d].min(x[d]);
                hi[d] = hi[d].max(x[d]);
            }
        }
        if lo[0] > hi[0] {
            lo = [0.0; 2];
            hi = [0.0; 2];
        }
        let nx = (((hi[0] - lo[0]) / cell).floor() as usize) + 1;
        let ny = (((hi[1] - lo[1]) / cell).floor() as usize) + 1;
        Self { origin: lo, cell, nx, ny }
    }

    /// Number of cells; the index one past the last is the bin of the
    /// particles left out of the list.
    fn cells(&self) -> usize {
        self.nx * self.ny
    }

    #[inline]
    fn coords(&self, x: &[f64; 2]) -> (usize, usize) {
        let cx = ((x[0] - self.origin[0]) / self.cell) as usize;
        let cy = ((x[1] - self.origin[1]) / self.cell) as usize;
        (cx.min(self.nx - 1), cy.min(self.ny - 1))
    }
}

impl NeighbourList {
    /// Radius the list was built for.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Neighbours of particle `i` (never `i` itself).
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        let start = i * self.stride;
        &self.index[start..start + self.count[i] as usize]
    }

    /// Largest distance, m, that any particle of `position` has moved from
    /// the position the list was built from; infinite for a list built for
    /// another number of particles (or never built).
    pub fn largest_displacement(&self, position: &[[f64; 2]]) -> f64 {
        if position.len() != self.sorted.len() {
            return f64::INFINITY;
        }
        self.sorted
            .par_iter()
            .zip(self.sorted_position.par_iter())
            .map(|(&i, built)| {
                let xi = position[i as usize];
                (xi[0] - built[0]).powi(2) + (xi[1] - built[1]).powi(2)
            })
            .reduce(|| 0.0, f64::max)
            .sqrt()
    }

    /// Whether the list holds every pair closer than `radius` at `position`.
    /// True while no particle has moved more than half the skin (the list's
    /// radius less `radius`) since the build: a pair closer than `radius` now
    /// was then closer than `radius` plus twice that, within the list.
    pub fn covers(&self, position: &[[f64; 2]], radius: f64) -> bool {
        2.0 * self.largest_displacement(position) <= self.radius - radius
    }

    /// Total number of stored pairs (each pair counted from both sides).
    pub fn pair_count(&self) -> usize {
        self.count.iter().map(|&c| c as usize).sum()
    }

    /// Makes the list cover nothing, so that the next test of it rebuilds it:
    /// for a change the positions do not show (a particle left out).
    pub fn invalidate(&mut self) {
        self.sorted.clear();
    }

    /// Rebuilds the list for `position` and `radius`. Positions must be finite.
    pub fn build(&mut self, position: &[[f64; 2]], radius: f64) {
        self.build_for(position, radius, |_| true);
    }

    /// Rebuilds the list for the particles of `position` that are `present`
    /// and `radius`: one not present has no neighbours and is no particle's
    /// neighbour. The positions of those present must be finite.
    pub fn build_for(&mut self, position: &[[f64; 2]], radius: f64, present: impl Fn(usize) -> bool + Sync) {
        let n = position.len();
        self.radius = radius;
        let grid = Grid::covering(position, radius / CELLS_PER_RADIUS as f64, &present);
        self.sort_into_cells(position, &grid, &present);
        if self.stride == 0 {
            self.stride = 16;
        }
        loop {
            self.count.resize(n, 0);
            self.index.resize(n * self.stride, 0);
            let max_count = self.gather(position, &grid);
            if max_count <= self.stride {
                break;
            }
            self.stride = max_count + STRIDE_SLACK;
        }
    }

    /// Counting sort of particle indices by cell (stable in index order),
    /// those not `present` into the bin after the last cell, which no cell
    /// row reaches.
    fn sort_into_cells(&mut self, position: &[[f64; 2]], grid: &Grid, present: &(impl Fn(usize) -> bool + Sync)) {
        let ncells = grid.cells();
        self.cell_of.resize(position.len(), 0);
        self.cell_of.par_iter_mut().zip(position.par_iter()).enumerate().for_each(|(i, (c, x))| {
            *c = if present(i) {
                let (cx, cy) = grid.coords(x);
                (cy * grid.nx + cx) as u32
            } else {
                ncells as u32
            };
        });
        self.cell_start.clear();
        self.cell_start.resize(ncells + 2, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..=ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.resize(position.len(), 0);
        let mut fill = self.cell_start[..=ncells].to_vec();
        for (i, &c) in self.cell_of.iter().enumerate() {
            self.sorted[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        self.sorted_position.clear();
        self.sorted_position.extend(self.sorted.iter().map(|&i| position[i as usize]));
    }

    /// Fills the fixed-stride lists; returns the largest neighbour count
    /// found, which exceeds the stride when the lists must be rebuilt wider.
    fn gather(&mut self, position: &[[f64; 2]], grid: &Grid) -> usize {
        let r2 = self.radius * self.radius;
        let stride = self.stride;
        let (cell_start, cell_of, absent) = (&self.cell_start, &self.cell_of, grid.cells() as u32);
        let sorted = &self.sorted;
        let sorted_position = &self.sorted_position;
        self.index
            .par_chunks_mut(stride)
            .zip(self.count.par_iter_mut())
            .enumerate()
            .map(|(i, (slots, count))| {
                if cell_of[i] == absent {
                    *count = 0;
                    return 0;
                }
                let xi = position[i];
                let (cx, cy) = grid.coords(&xi);
                let mut found = 0usize;
                let reach = CELLS_PER_RADIUS;
                let (x_lo, x_hi) = (cx.saturating_sub(reach), (cx + reach).min(grid.nx - 1));
                for ny in cy.saturating_sub(reach)..=(cy + reach).min(grid.ny - 1) {
                    // The cells of a grid row are contiguous in `sorted`.
                    let range = cell_start[ny * grid.nx + x_lo] as usize..cell_start[ny * grid.nx + x_hi + 1] as usize;
                    for (&j, xj) in sorted[range.clone()].iter().zip(&sorted_position[range]) {
                        let (dx, dy) = (xj[0] - xi[0], xj[1] - xi[1]);
                        if dx * dx + dy * dy < r2 && j as usize != i {
                            if found < stride {
                                slots[found] = j;
                            }
                            found += 1;
                        }
                    }
                }
                let kept = found.min(stride);
                slots[..kept].sort_unstable();
                *count = kept as u32;
                found
            })
            .max()
            .unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_force(position: &[[f64; 2]], radius: f64, i: usize) -> Vec<u32> {
        let xi = position[i];
        (0..position.len())
            .filter(|&j| {
                let xj = position[j];
                j != i && (xj[0] - xi[0]).powi(2) + (xj[1] - xi[1]).powi(2) < radius * radius
            })
            .map(|j| j as u32)
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn equals_brute_force(
            points in prop::collection::vec((-1.0f64..1.0, -0.5f64..2.0), 1..300),
            radius in 0.01f64..0.6,
        ) {
            let position: Vec<[f64; 2]> = points.iter().map(|&(x, y)| [x, y]).collect();
            let mut list = NeighbourList::default();
            list.build(&position, radius);
            for i in 0..position.len() {
                let mut got = list.of(i).to_vec();
                got.sort_unstable();
                prop_assert_eq!(got, brute_force(&position, radius, i));
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// After the particles move, a list that still `covers` the radius
        /// holds every pair within it, in index order.
        #[test]
        fn a_covering_list_holds_every_pair_after_a_move(
            points in prop::collection::vec((-1.0f64..1.0, -0.5f64..2.0, -1.0f64..1.0, -1.0f64..1.0), 1..200),
            radius in 0.05f64..0.4,
            skin in 0.0f64..0.1,
            step in 0.0f64..0.1,
        ) {
            let position: Vec<[f64; 2]> = points.iter().map(|&(x, y, _, _)| [x, y]).collect();
            let moved: Vec<[f64; 2]> = points.iter().map(|&(x, y, dx, dy)| [x + step * dx, y + step * dy]).collect();
            let mut list = NeighbourList::default();
            list.build(&position, radius + skin);
            let largest = position.iter().zip(&moved).map(|(from, to)| (to[0] - from[0]).hypot(to[1] - from[1])).fold(0.0, f64::max);
            prop_assert!((list.largest_displacement(&moved) - largest).abs() <= 1e-12);
            if list.covers(&moved, radius) {
                for i in 0..moved.len() {
                    let near: Vec<u32> = list.of(i).iter().copied().filter(|&j| {
                        let (xi, xj) = (moved[i], moved[j as usize]);
                        (xj[0] - xi[0]).powi(2) + (xj[1] - xi[1]).powi(2) < radius * radius
                    }).collect();
                    prop_assert_eq!(near, brute_force(&moved, radius, i));
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// A particle left out has no neighbours and is no particle's
        /// neighbour; the others find each other as in a list of them alone.
        #[test]
        fn a_particle_left_out_is_in_no_list(
            points in prop::collection::vec((-1.0f64..1.0, -0.5f64..2.0, prop::bool::weighted(0.2)), 1..300),
            radius in 0.01f64..0.6,
        ) {
            let position: Vec<[f64; 2]> = points.iter().map(|&(x, y, _)| [x, y]).collect();
            let absent: Vec<bool> = points.iter().map(|&(_, _, out)| out).collect();
            let mut list = NeighbourList::default();
            list.build_for(&position, radius, |i| !absent[i]);
            for i in 0..position.len() {
                let expected: Vec<u32> = if absent[i] {
                    vec![]
                } else {
                    brute_force(&position, radius, i).into_iter().filter(|&j| !absent[j as usize]).collect()
                };
                prop_assert_eq!(list.of(i).to_vec(), expected);
            }
        }
    }

    #[test]
    fn an_invalidated_list_covers_nothing() {
        let position = [[0.0, 0.0], [0.5, 0.0]];
        let mut list = NeighbourList::default();
        list.build(&position, 1.0);
        assert!(list.covers(&position, 0.5));
        list.invalidate();
        assert!(!list.covers(&position, 0.5));
    }

    #[test]
    fn an_unbuilt_list_covers_nothing() {
        let list = NeighbourList::default();
        assert!(!list.covers(&[[0.0, 0.0]], 0.1));
    }

    #[test]
    fn grows_stride_for_dense_clusters() {
        let position: Vec<[f64; 2]> = (0..200).map(|k| [k as f64 * 1e-4, 0.0]).collect();
        let mut list = NeighbourList::default();
        list.build(&position, 1.0);
        assert!((0..200).all(|i| list.of(i).len() == 199));
    }
}
