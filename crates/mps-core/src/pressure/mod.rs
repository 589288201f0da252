//! The pressure Poisson equation with the mixed source term, eq. (9) of Wen,
//! Zhao & Wan (2021) after Tanaka & Masunaga (2010) and Lee et al. (2011):
//! assembled from the Laplacian model eq. (6) as a sparse matrix and solved
//! by preconditioned conjugate gradients, warm started from the previous
//! pressure.
//!
//! Unknowns are the fluid particles and the wall particles of the first type
//! that are not on the free surface; free-surface particles carry a
//! Dirichlet condition (the paper's p = 0, or the head of the half spacing of
//! liquid above the particle's centre, see [`PpeParams::free_surface_depth`];
//! under [`SurfaceHead::Uniform`] that head is added to every pressure after
//! a solve at p = 0), and wall particles of the second type do not take part
//! (their pressure is interpolated afterwards).

pub mod linalg;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::kernel::weight;
use crate::motion::frame::BodyForce;
use crate::operators::ReferenceValues;
use crate::particles::{ParticleKind, Particles};
use crate::pressure::linalg::cg::{self as cg, CgError, CgParams, CgWork, Jacobi};
use crate::pressure::linalg::multigrid::Hierarchy;
use crate::pressure::linalg::reuse::HierarchyReuse;
use crate::pressure::linalg::sparse::Csr;

/// The preconditioner of the conjugate gradients.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PpePreconditioner {
    /// Multiplication by the inverse diagonal. Cheapest per iteration, but
    /// the iterations grow as the square root of the unknowns.
    Jacobi,
    /// A V-cycle of smoothed-aggregation algebraic multigrid (Vanek, Mandel
    /// & Brezina 1996), see [`crate::pressure::linalg::multigrid`], rebuilt when the rule of
    /// [`crate::pressure::linalg::reuse`] says the last one has gone stale.
    /// Iterations grow only with the number of levels, about one more per
    /// doubling of the particles per side. Its smoother works on one block
    /// of rows per thread, so the pressure is reproducible for a given
    /// thread count, not across thread counts.
    #[default]
    #[serde(rename = "multigrid")]
    SmoothedAggregation,
}

/// How the density enters the pressure Poisson equation and the pressure
/// gradient of the correction step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityWeighting {
    /// Eq. (9) as the paper writes it: the constant-coefficient Laplacian
    /// with the particle's own density on the source, lap(p) = rho_i / dt
    /// div(u*), and u = u* - dt grad(p) / rho_i. Where the density jumps
    /// this projection is not divergence free: the pressure's normal
    /// gradient is continuous across the interface, so the normal
    /// acceleration grad(p) / rho is not, and each step leaves the interface
    /// compressed or stretched in proportion to the pressure gradient there
    /// (a still two-layer column keeps its kink in p only through that
    /// divergence).
    #[default]
    Particle,
    /// The variable-coefficient projection div(grad(p) / rho) = div(u*) / dt:
    /// eq. (6) with each pair weighted by 1 / rho_ij, rho_ij = (rho_i +
    /// rho_j) / 2 (the matrix stays symmetric), and the gradient of the
    /// correction with the same 1 / rho_ij per pair. A pressure that is
    /// hydrostatic in each layer, with its kink at the interface, then gives
    /// grad(p) / rho = g on both sides; with one density it is `Particle`.
    /// The per-unit-time scheme's choice; the per-step scheme's confining
    /// contact repulsion keeps `Particle` (figures: docs/stabilisation.md).
    Pair,
}

impl DensityWeighting {
    /// The pair's weight relative to particle i's own density, rho_i /
    /// rho_ij: 1 for `Particle`, 2 rho_i / (rho_i + rho_j) for `Pair`.
    #[inline]
    pub fn relative(self, rho_i: f64, rho_j: f64) -> f64 {
        match self {
            DensityWeighting::Particle => 1.0,
            DensityWeighting::Pair => 2.0 * rho_i / (rho_i + rho_j),
        }
    }

    /// The pair's coefficient in the PPE matrix: 1 for `Particle`, 1 /
    /// rho_ij for `Pair` (symmetric in i and j).
    #[inline]
    fn coefficient(self, rho_i: f64, rho_j: f64) -> f64 {
        match self {
            DensityWeighting::Particle => 1.0,
            DensityWeighting::Pair => 2.0 / (rho_i + rho_j),
        }
    }
}

/// The gradient along which a free-surface particle's Dirichlet head is
/// taken over the depth of its centre below the liquid's edge.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceHead {
    /// The hydrostatic gradient rho |f| of the body force: exact in a still
    /// or uniformly accelerated tank and close to it under sloshing, but
    /// where the flow itself sets the pressure gradient at the edge (the
    /// face of a collapsing column, a jet) it gives the wrong head, and the
    /// surface particle's gradient, fitted through that head, the wrong
    /// strength.
    #[default]
    BodyForce,
    /// The magnitude of the particle's pressure gradient, taken from the
    /// pressure of the previous step at the current positions (the body
    /// force's on the first step, when the liquid is at rest): in a still
    /// tank the same head as `BodyForce`, and in a flow the head the flow
    /// gives. It halves a dam break's energy gain but damps the free-surface
    /// mode, so it is not the default (docs/stabilisation.md, "The surface
    /// head along the flow's own gradient").
    PressureGradient,
    /// One head for the whole surface, the body force's over the mean
    /// density and body force of the free-surface fluid particles, added to
    /// every pressure after a solve that holds those particles at p = 0, the
    /// paper's condition. The dynamics are then the paper's (no part of the
    /// step reads the absolute pressure: the gradient takes differences and
    /// the dummies a weighted mean), and every reading carries the head of
    /// the liquid above the surface particles' centres. A head in the
    /// Dirichlet set itself is uniform only over the surface fluid: the dry
    /// wall particles at the waterline hold 0 and the clamp at zero bites
    /// at another level, and that unevenness feeds the waves' energy on
    /// short steps (docs/stabilisation.md).
    Uniform,
}

/// How the divergence error a step starts with is projected: the divergence
/// of u* less the divergence the density relaxation asks for (its target,
/// `(n - n0) / (n0 tau)`). Eq. (9) projects all of it every step. The MPS
/// operators are not an exact projection (the divergence of the corrected
/// gradient is not the Laplacian of eq. 6), so the part of that error at the
/// lattice's scale, the error less its average over the Laplacian's radius
/// ([`crate::operators::lattice_scale_part`]), survives the projection
/// (measured: its RMS after a solve equals its RMS before) while each solve
/// kicks the particles in answer to it, a friction that acts once per step
/// and so grows as the step shrinks (docs/stabilisation.md, "The lattice's
/// divergence error projected per unit time"). Where a relaxation time
/// theta is set, a step of length dt < theta projects the share dt / theta
/// of that lattice-scale part wherever its average is two-sided (no free
/// surface within the radius), and all of the rest (with gamma, of the
/// error (1 - gamma) div(u*) less the target; gamma's own push of the
/// number density stays whole). On approximate
/// projections, whose discrete divergence of the discrete gradient is not
/// the discrete Laplacian, see Almgren, Bell & Crutchfield (2000, SIAM J.
/// Sci. Comput. 22, 1139). Off by default, the per-step scheme's choice; the
/// per-unit-time scheme sets `Lattice`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum DivergenceRelaxation {
    /// All of the error every step, as eq. (9).
    #[default]
    Off,
    /// theta, s.
    Time(f64),
    /// theta = the lattice's response time of the present state
    /// ([`crate::timestep::lattice_time`]): a step shorter than it then
    /// projects the lattice-scale error as often per second as a step of it.
    Lattice,
}

/// Parameters of the pressure solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PpeParams {
    /// gamma of eq. (9): weight of the number-density error against the
    /// velocity divergence in the source term. 0.01 keeps the volume from
    /// drifting while the divergence term keeps the pressure smooth; Lee et
    /// al. (2011) found 0.01-0.05 stable.
    pub gamma: f64,
    /// tau, s: where set, the number-density error relaxes at the rate 1 /
    /// tau whatever the step ([`relaxation_source`]), in place of (or beside)
    /// gamma's share per step; `None` for off. gamma / dt^2 in eq. (9) pushes
    /// the density back by the share gamma every step, a rate gamma / dt
    /// that grows as the step shrinks (20 1/s at dt = 0.5 ms). Its number
    /// density is the smooth kernel's over the Laplacian's radius
    /// ([`crate::operators::smooth_number_density`]): with eq. (3)'s kernel
    /// the relaxation's pressure shakes still water at a speed that grows as
    /// the step shrinks (docs/stabilisation.md).
    pub density_relaxation_time: Option<f64>,
    /// How much of the lattice-scale divergence error a step projects.
    pub divergence_relaxation: DivergenceRelaxation,
    /// Relative residual |b - A p| / |b| at which conjugate gradients stop.
    /// 1e-7: the pressure is then accurate far below the particle noise.
    pub rel_tolerance: f64,
    /// Iteration cap; exceeding it fails the step rather than returning an
    /// unconverged pressure.
    pub max_iterations: usize,
    /// Preconditioner. Multigrid by default: it solves faster on every
    /// benchmark tank (13k to 181k particles) and its cost grows about
    /// linearly with the particles, Jacobi's as N^1.5 (docs/benchmarks.md).
    pub preconditioner: PpePreconditioner,
    /// Depth of a free-surface particle's centre below the liquid's edge,
    /// ratio of the spacing: the particle stands for the cell of side l0
    /// around it, so the liquid ends half a spacing above it. Its pressure is
    /// the head of that depth ([`surface_pressure`]), in its Dirichlet value
    /// or after the solve ([`SurfaceHead::Uniform`]); 0 gives the paper's
    /// p = 0 at the particle, which leaves every pressure below short by
    /// rho g l0 / 2.
    pub free_surface_depth: f64,
    /// Which pressure gradient the head of that depth is taken along.
    pub free_surface_head: SurfaceHead,
    /// How the density enters the equation and the gradient.
    pub density_weighting: DensityWeighting,
}

impl Default for PpeParams {
    fn default() -> Self {
        Self {
            gamma: 0.01,
            density_relaxation_time: None,
            divergence_relaxation: DivergenceRelaxation::Off,
            rel_tolerance: 1e-7,
            max_iterations: 2000,
            preconditioner: PpePreconditioner::default(),
            free_surface_depth: 0.5,
            free_surface_head: SurfaceHead::default(),
            density_weighting: DensityWeighting::default(),
        }
    }
}

/// Outcome of one pressure solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PpeInfo {
    /// Number of unknowns.
    pub unknowns: usize,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// Final relative residual.
    pub residual: f64,
}

/// Failure of the pressure solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PpeFailure {
    /// Iterations taken.
    pub iterations: usize,
    /// Relative residual reached (infinite where the operator was not
    /// positive definite).
    pub residual: f64,
}

/// Right-hand side of eq. (9) at one particle, Pa/m^2:
/// `(1 - gamma) rho / dt div(u*) - gamma rho / dt^2 (n* - n0) / n0`.
#[inline]
pub fn mixed_source(gamma: f64, density: f64, dt: f64, divergence: f64, number_density: f64, n0: f64) -> f64 {
    (1.0 - gamma) * density / dt * divergence - gamma * density / (dt * dt) * (number_density - n0) / n0
}

/// The source of a number-density error relaxing at the rate 1 / `tau` (s),
/// Pa/m^2: `-rho / (dt tau) (n* - n0) / n0`. The pressure it adds corrects
/// the velocity by dt grad(p) / rho, so the divergence it leaves is (n* - n0)
/// / (n0 tau) and the error decays as exp(-t / tau) at any step, where
/// eq. (9)'s gamma / dt^2 takes the share gamma of it per step.
#[inline]
pub fn relaxation_source(tau: f64, density: f64, dt: f64, number_density: f64, n0: f64) -> f64 {
    -density / (dt * tau) * (number_density - n0) / n0
}

/// The divergence that the relaxation of [`relaxation_source`] asks of the
/// correction, 1/s: `(n* - n0) / (n0 tau)`.
#[inline]
pub fn relaxation_target(tau: f64, number_density: f64, n0: f64) -> f64 {
    (number_density - n0) / (n0 * tau)
}

/// The share of the lattice-scale divergence error that a step of length
/// `dt` projects under relaxation time `theta` (s): dt / theta, at most 1.
#[inline]
pub fn projected_share(dt: f64, theta: f64) -> f64 {
    (dt / theta).min(1.0)
}

/// Storage of the assembled system, kept between steps so that no buffer is
/// reallocated once it has reached its working size.
#[derive(Debug, Default)]
pub struct PressureSystem {
    row_of: Vec<u32>,
    /// Per particle, the Dirichlet pressure of a free-surface fluid particle
    /// (see [`surface_pressure`]); zero for every other particle.
    dirichlet: Vec<f64>,
    /// The head [`SurfaceHead::Uniform`] adds to every pressure after the
    /// solve, Pa; zero under the other heads.
    uniform_head: f64,
    particle_of_row: Vec<u32>,
    matrix: Csr,
    inv_diag: Vec<f64>,
    rhs: Vec<f64>,
    solution: Vec<f64>,
    multigrid: Hierarchy,
    reuse: HierarchyReuse,
    work: CgWork,
}

const NOT_A_ROW: u32 = u32::MAX;

/// Rows of the matrix that one parallel task of the assembly fills.
const ROWS_PER_TASK: usize = 512;

/// Dirichlet pressure of a free-surface fluid particle of density `density`
/// under the body force `f`: the hydrostatic head rho |f| d of the liquid
/// between its centre and the liquid's edge, `depth` (m) above it.
#[inline]
pub fn surface_pressure(density: f64, f: [f64; 2], depth: f64) -> f64 {
    density * f[0].hypot(f[1]) * depth
}

/// The surface head of one assembly: [`SurfaceHead`] with the data it reads.
#[derive(Clone, Copy, Debug)]
pub enum Head<'a> {
    /// [`SurfaceHead::BodyForce`].
    BodyForce,
    /// [`SurfaceHead::PressureGradient`]: each particle's pressure-gradient
    /// magnitude, Pa/m (zero but at free-surface fluid particles).
    Gradient(&'a [f64]),
    /// [`SurfaceHead::Uniform`].
    Uniform,
}

/// What the right-hand side of one assembly reads beside the particle state.
#[derive(Clone, Copy, Debug)]
pub struct RightHandSide<'a> {
    /// Eq. (9)'s right-hand side per particle (only read for unknowns).
    pub source: &'a [f64],
    /// Where tension at the free surface is on, the Young-Laplace pressure
    /// (Pa) each free-surface fluid particle adds to its surface head.
    pub capillary: Option<&'a [f64]>,
    /// The surface head of [`PpeParams::free_surface_head`] (for
    /// [`SurfaceHead::PressureGradient`], with the magnitude of each
    /// particle's pressure gradient, Pa/m, the head is taken along).
    pub head: Head<'a>,
}

/// The head of [`SurfaceHead::Uniform`], Pa: [`surface_pressure`] of the
/// mean density and the mean body force's magnitude over the free-surface
/// fluid particles, `depth` (m) deep; zero where there are none. Summed in
/// particle order, so that it is the same at any thread count.
pub fn uniform_surface_head(
    position: &[[f64; 2]],
    kind: &[ParticleKind],
    free_surface: &[bool],
    density: &[f64],
    body: &BodyForce,
    depth: f64,
) -> f64 {
    let (mut rho, mut f, mut count) = (0.0, 0.0, 0usize);
    for i in (0..kind.len()).filter(|&i| kind[i] == ParticleKind::Fluid && free_surface[i]) {
        rho += density[i];
        let a = body.at(position[i]);
        f += a[0].hypot(a[1]);
        count += 1;
    }
    if count == 0 {
        return 0.0;
    }
    let n = count as f64;
    surface_pressure(rho / n, [f / n, 0.0], depth)
}

/// Splits `buf` into the consecutive segments given by the offsets `row_ptr`.
fn split_rows<'a, T>(mut buf: &'a mut [T], row_ptr: &[u32]) -> Vec<&'a mut [T]> {
    let mut rows = Vec::with_capacity(row_ptr.len().saturating_sub(1));
    for w in row_ptr.windows(2) {
        let (head, tail) = std::mem::take(&mut buf).split_at_mut((w[1] - w[0]) as usize);
        rows.push(head);
        buf = tail;
    }
    rows
}

impl PressureSystem {
    /// Makes the next multigrid-preconditioned solve build its hierarchy
    /// afresh rather than reuse that of an earlier solve.
    pub fn invalidate_preconditioner(&mut self) {
        self.reuse.invalidate();
    }

    /// Number of unknowns of the last assembly.
    pub fn unknowns(&self) -> usize {
        self.particle_of_row.len()
    }

    /// The assembled matrix: A_ii = sum_j c_ij W_ij over PPE particles within
    /// the Laplacian radius, A_ij = -c_ij W_ij for unknown j, c_ij the pair
    /// coefficient of the [`DensityWeighting`] (1, or 1 / rho_ij). It is
    /// -(n0 lambda / 2D) times the Laplacian of eq. (6) (of div(grad(p) /
    /// rho) with `Pair`) restricted to the unknowns, so it is symmetric with
    /// a positive diagonal.
    pub fn matrix(&self) -> &Csr {
        &self.matrix
    }

    /// Right-hand side of the last assembly.
    pub fn rhs(&self) -> &[f64] {
        &self.rhs
    }

    /// Assembles the system for the particle state: the positions, kinds,
    /// free-surface flags and densities of `particles`, with eq. (9)'s
    /// source, the Young-Laplace pressures and the surface head of `rhs`
    /// ([`RightHandSide`]). Of `params` it reads the depth of the free
    /// surface, [`PpeParams::free_surface_depth`], and the
    /// [`PpeParams::density_weighting`]; the head to take is `rhs.head`.
    ///
    /// A wall particle of the second type j inside the Laplacian radius of
    /// row i enters with the hydrostatic difference p_j - p_i =
    /// rho_i f_i . (r_j - r_i) moved to the right-hand side, f_i the body
    /// force at i: the Neumann condition dp/dn = rho f . n of the projection at a wall at rest, the
    /// same extrapolation that gives the dummies their pressure (Adami, Hu &
    /// Adams 2012). It is consistent only with a source whose divergence
    /// leaves out the jump of dt g between fluid and walls (see
    /// `Simulation::assemble_pressure`): with both, the walls carry the weight
    /// of the water twice. Leaving such pairs out instead imposes dp/dn = 0
    /// and the divergence of u* must then supply the wall's support, which
    /// it does only in part: the pairs between fluid and the second wall
    /// layer have no row on the wall side, and more of them are missing at
    /// the corners, so the pressure sags towards the side walls and drives a
    /// circulation in a still tank.
    pub fn assemble(
        &mut self,
        particles: &Particles,
        neighbours: &crate::neighbours::NeighbourList,
        body: &BodyForce,
        refv: &ReferenceValues,
        params: &PpeParams,
        rhs: RightHandSide,
    ) {
        let Particles { position, kind, free_surface, density, .. } = particles;
        let (free_surface_depth, weighting) = (params.free_surface_depth, params.density_weighting);
        let RightHandSide { source, capillary, head } = rhs;
        let n = position.len();
        let depth = free_surface_depth * refv.spacing;
        let uniform = matches!(head, Head::Uniform);
        self.uniform_head = if uniform { uniform_surface_head(position, kind, free_surface, density, body, depth) } else { 0.0 };
        let depth = if uniform { 0.0 } else { depth };
        self.dirichlet.clear();
        self.dirichlet.resize(n, 0.0);
        self.dirichlet.par_iter_mut().enumerate().for_each(|(i, pressure)| {
            if kind[i] == ParticleKind::Fluid && free_surface[i] {
                let head = match head {
                    Head::Gradient(g) => g[i] * depth,
                    Head::BodyForce | Head::Uniform => surface_pressure(density[i], body.at(position[i]), depth),
                };
                *pressure = head + capillary.map_or(0.0, |c| c[i]);
            }
        });
        self.row_of.clear();
        self.row_of.resize(n, NOT_A_ROW);
        self.particle_of_row.clear();
        for i in 0..n {
            if kind[i].in_pressure_solve() && !free_surface[i] {
                self.row_of[i] = self.particle_of_row.len() as u32;
                self.particle_of_row.push(i as u32);
            }
        }
        let rows = self.particle_of_row.len();
        let re = refv.re_laplacian;
        let row_of = &self.row_of;
        // The squared distance of a pair inside the Laplacian radius; both
        // passes below test pairs by it, so that they agree on every pair.
        let within = |i: usize, j: usize| {
            let (xi, xj) = (position[i], position[j]);
            let r2 = (xj[0] - xi[0]).powi(2) + (xj[1] - xi[1]).powi(2);
            (r2 < re * re).then_some(r2)
        };
        let m = &mut self.matrix;
        m.ncols = rows;
        // Row lengths first, then their prefix sums in place: row_ptr.
        m.row_ptr.clear();
        m.row_ptr.resize(rows + 1, 0);
        m.row_ptr[1..].par_iter_mut().zip(self.particle_of_row.par_iter()).for_each(|(c, &i)| {
            let i = i as usize;
            *c =
                1 + neighbours.of(i).iter().filter(|&&j| row_of[j as usize] != NOT_A_ROW && within(i, j as usize).is_some()).count() as u32;
        });
        for k in 0..rows {
            m.row_ptr[k + 1] += m.row_ptr[k];
        }
        let total = m.row_ptr[rows] as usize;
        m.col.resize(total, 0);
        m.val.resize(total, 0.0);
        self.inv_diag.resize(rows, 0.0);
        self.rhs.resize(rows, 0.0);
        let scale = -1.0 / refv.laplacian_coefficient();
        let particle_of_row = &self.particle_of_row;
        let dirichlet = &self.dirichlet;
        // Fills row `row` into its entries `cols` and `vals`; returns the
        // inverse diagonal and the right-hand side.
        let fill_row = |row: usize, cols: &mut [u32], vals: &mut [f64]| {
            let i = particle_of_row[row] as usize;
            // Neighbours are sorted by index and rows follow particle
            // order, so the diagonal goes before the first j > i.
            let mut diag_slot = None;
            let mut diag = 0.0;
            let mut k = 0;
            let mut wall_closure = 0.0;
            let mut known = 0.0;
            let f = body.at(position[i]);
            let rho_i = density[i];
            for &j in neighbours.of(i) {
                let j = j as usize;
                let Some(r2) = within(i, j) else { continue };
                let w = weighting.coefficient(rho_i, density[j]) * weight(r2.sqrt(), re);
                if !kind[j].in_pressure_solve() {
                    let (dx, dy) = (position[j][0] - position[i][0], position[j][1] - position[i][1]);
                    wall_closure += w * rho_i * (f[0] * dx + f[1] * dy);
                    continue;
                }
                diag += w;
                if row_of[j] != NOT_A_ROW {
                    if diag_slot.is_none() && j > i {
                        diag_slot = Some(k);
                        k += 1;
                    }
                    cols[k] = row_of[j];
                    vals[k] = -w;
                    k += 1;
                } else {
                    known += w * dirichlet[j];
                }
            }
            let slot = diag_slot.unwrap_or(k);
            cols[slot] = row as u32;
            vals[slot] = diag;
            let own_source = weighting.coefficient(rho_i, rho_i) * source[i];
            (if diag > 0.0 { 1.0 / diag } else { 0.0 }, scale * own_source + wall_closure + known)
        };
        // One task per ROWS_PER_TASK rows, each filling its own contiguous
        // stretch of the column and value arrays.
        let last = (!rows.is_multiple_of(ROWS_PER_TASK)).then_some(m.row_ptr[rows]);
        let task_ptr: Vec<u32> = m.row_ptr.iter().step_by(ROWS_PER_TASK).copied().chain(last).collect();
        let row_ptr = &m.row_ptr;
        split_rows(&mut m.col, &task_ptr)
            .into_par_iter()
            .zip(split_rows(&mut m.val, &task_ptr))
            .zip(self.inv_diag.par_chunks_mut(ROWS_PER_TASK).zip(self.rhs.par_chunks_mut(ROWS_PER_TASK)))
            .enumerate()
            .for_each(|(task, ((cols, vals), (inv_diag, rhs)))| {
                let first = task * ROWS_PER_TASK;
                let offset = row_ptr[first];
                for (row, (inv_diag, rhs)) in (first..).zip(inv_diag.iter_mut().zip(rhs)) {
                    let span = (row_ptr[row] - offset) as usize..(row_ptr[row + 1] - offset) as usize;
                    (*inv_diag, *rhs) = fill_row(row, &mut cols[span.clone()], &mut vals[span]);
                }
            });
    }

    /// Solves the assembled system, warm started from `pressure` (per
    /// particle), and writes the result back into `pressure` for every
    /// unknown and its Dirichlet pressure for every other particle (zero but
    /// for free-surface fluid). Dummy-wall entries are
    /// left untouched.
    ///
    /// Negative pressures are set to zero, as MPS-Basic does after its solve
    /// (Koshizuka, Shibata & Murozono, "Moving Particle Semi-implicit
    /// Method", 2018): a liquid without dissolved gas cannot hold tension at
    /// this resolution, and a particle just under the surface that the
    /// detection (10)-(12) misses sees a number density below n0 and would
    /// otherwise be sucked towards the bulk at metres per second.
    pub fn solve(&mut self, pressure: &mut [f64], kind: &[ParticleKind], params: &PpeParams) -> Result<PpeInfo, PpeFailure> {
        let rows = self.unknowns();
        self.solution.resize(rows, 0.0);
        // The warm start in the frame of the solve, whose surface holds p = 0
        // under the uniform head.
        for (x, &i) in self.solution.iter_mut().zip(&self.particle_of_row) {
            *x = pressure[i as usize] - self.uniform_head;
        }
        let mut info = PpeInfo { unknowns: rows, ..Default::default() };
        if rows > 0 {
            let cg_params = CgParams { rel_tolerance: params.rel_tolerance, max_iterations: params.max_iterations };
            let not_positive_definite = PpeFailure { iterations: 0, residual: f64::INFINITY };
            let (a, b, x, work) = (&self.matrix, &self.rhs, &mut self.solution, &mut self.work);
            let result = match params.preconditioner {
                PpePreconditioner::Jacobi => cg::solve(a, b, x, &mut Jacobi { inv_diag: &self.inv_diag }, &cg_params, work),
                PpePreconditioner::SmoothedAggregation => {
                    self.reuse
                        .prepare(&mut self.multigrid, a, &self.row_of, &self.particle_of_row, NOT_A_ROW)
                        .map_err(|_| not_positive_definite)?;
                    let result = cg::solve(a, b, x, &mut self.multigrid.preconditioner(a), &cg_params, work);
                    if let Ok(out) = &result {
                        self.reuse.record(out.iterations);
                    }
                    result
                }
            };
            match result {
                Ok(out) => {
                    info.iterations = out.iterations;
                    info.residual = out.rel_residual;
                }
                Err(CgError::NoConvergence { rel_residual }) => {
                    return Err(PpeFailure { iterations: params.max_iterations, residual: rel_residual })
                }
                Err(CgError::NotPositiveDefinite { iterations }) => return Err(PpeFailure { iterations, ..not_positive_definite }),
            }
        }
        for i in 0..pressure.len() {
            if kind[i].in_pressure_solve() {
                let row = self.row_of[i];
                let solved = if row == NOT_A_ROW { self.dirichlet[i] } else { self.solution[row as usize].max(0.0) };
                pressure[i] = solved + self.uniform_head;
            }
        }
        Ok(info)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::neighbours::NeighbourList;
    use crate::operators::Radii;

    /// An n x n lattice of fluid whose outer ring is free surface.
    pub(crate) fn lattice_system(n: usize, source: f64) -> (PressureSystem, Vec<[f64; 2]>, Vec<ParticleKind>) {
        lattice_system_with_head(n, source, 0.0, Head::BodyForce)
    }

    /// An n x n lattice of water whose edge rows and columns are free surface,
    /// assembled with the surface head `head` of `depth` (m).
    fn lattice_system_with_head(n: usize, source: f64, depth: f64, head: Head) -> (PressureSystem, Vec<[f64; 2]>, Vec<ParticleKind>) {
        let l0 = 0.01;
        let pos: Vec<[f64; 2]> = (0..n * n).map(|k| [(k % n) as f64 * l0, (k / n) as f64 * l0]).collect();
        let mut particles = Particles::at_rest(pos, vec![ParticleKind::Fluid; n * n], vec![0; n * n]);
        particles.free_surface = (0..n * n).map(|k| k / n == n - 1 || k % n == 0 || k % n == n - 1 || k / n == 0).collect();
        let refv = ReferenceValues::from_lattice(l0, &Radii::default());
        let mut list = NeighbourList::default();
        list.build(&particles.position, refv.re_laplacian);
        let mut sys = PressureSystem::default();
        let params = PpeParams { free_surface_depth: depth / l0, density_weighting: DensityWeighting::default(), ..Default::default() };
        let rhs = RightHandSide { source: &vec![source; n * n], capillary: None, head };
        sys.assemble(&particles, &list, &BodyForce::still([0.0, -9.81]), &refv, &params, rhs);
        (sys, particles.position, particles.kind)
    }

    #[test]
    fn the_uniform_head_is_the_p_zero_solve_plus_the_head() {
        // The surface at p = 0, then rho g d added to every pressure: the same solve as the
        // paper's p = 0 (the warm start less the head), every reading raised by the head.
        let (depth, source) = (0.005, -1.0e4);
        let (mut zero, _, kind) = lattice_system_with_head(16, source, 0.0, Head::BodyForce);
        let (mut uniform, _, _) = lattice_system_with_head(16, source, depth, Head::Uniform);
        let params = PpeParams { rel_tolerance: 1e-12, ..Default::default() };
        let (mut p0, mut pu) = (vec![0.0; kind.len()], vec![0.0; kind.len()]);
        zero.solve(&mut p0, &kind, &params).expect("converges");
        uniform.solve(&mut pu, &kind, &params).expect("converges");
        let head = surface_pressure(1000.0, [0.0, -9.81], depth);
        assert!((head - 49.05).abs() < 1e-9);
        for (a, b) in p0.iter().zip(&pu) {
            assert!((b - a - head).abs() < 1e-6 * head, "{b} against {a} + {head}");
        }
    }

    #[test]
    fn a_step_shorter_than_the_relaxation_time_projects_its_share_of_the_lattice_scale_error() {
        // Per second a step of dt projects dt / theta / dt = 1 / theta of it, whatever dt.
        let theta = 6e-3;
        for dt in [6e-4, 1.5e-3, 3e-3] {
            assert!((projected_share(dt, theta) / dt - 1.0 / theta).abs() < 1e-9);
        }
        assert_eq!(projected_share(theta, theta), 1.0);
        assert_eq!(projected_share(2.0 * theta, theta), 1.0);
        // The relaxation's target is the divergence its source leaves.
        let (tau, rho, n0, n, dt) = (0.05, 1000.0, 4.9, 4.9 * 1.01, 1e-3);
        assert!((relaxation_target(tau, n, n0) + dt * relaxation_source(tau, rho, dt, n, n0) / rho).abs() < 1e-12);
    }

    #[test]
    fn a_relaxing_density_error_leaves_the_same_divergence_at_any_step() {
        // lap p = s and u = u* - dt grad(p) / rho: the divergence the source leaves is
        // -dt s / rho, which must be (n - n0) / (n0 tau) whatever dt, so that the error
        // decays at the rate 1 / tau; gamma / dt^2's leaves gamma / dt times the error.
        let (tau, rho, n0, n) = (0.05, 1000.0, 4.9, 4.9 * 1.01);
        for dt in [1e-4, 5e-4, 5e-3] {
            let divergence = -dt * relaxation_source(tau, rho, dt, n, n0) / rho;
            assert!((divergence - 0.01 / tau).abs() < 1e-12, "dt {dt}: {divergence}");
            let per_step = -dt * mixed_source(0.01, rho, dt, 0.0, n, n0) / rho;
            assert!((per_step - 0.01 * 0.01 / dt).abs() < 1e-9);
        }
        assert_eq!(relaxation_source(tau, rho, 1e-3, n0, n0), 0.0);
    }

    #[test]
    fn matrix_is_symmetric_with_positive_diagonal() {
        let (sys, _, _) = lattice_system(16, -1.0e4);
        let a = sys.matrix();
        let entry = |i: usize, j: usize| {
            let (cols, vals) = a.row(i);
            cols.binary_search(&(j as u32)).map_or(0.0, |k| vals[k])
        };
        for i in 0..a.nrows() {
            assert!(entry(i, i) > 0.0);
            let (cols, vals) = a.row(i);
            for (&j, &v) in cols.iter().zip(vals) {
                assert_eq!(v, entry(j as usize, i));
            }
        }
    }

    #[test]
    fn conjugate_gradients_reach_the_requested_tolerance() {
        for preconditioner in [PpePreconditioner::Jacobi, PpePreconditioner::SmoothedAggregation] {
            reaches_tolerance(preconditioner);
        }
    }

    fn reaches_tolerance(preconditioner: PpePreconditioner) {
        let (mut sys, _, kind) = lattice_system(24, -1.0e4);
        let params = PpeParams { rel_tolerance: 1e-10, preconditioner, ..Default::default() };
        let mut pressure = vec![0.0; kind.len()];
        let info = sys.solve(&mut pressure, &kind, &params).expect("converges");
        assert!(info.residual <= 1e-10 && info.iterations > 0);
        // Check the true residual |b - A x| / |b| independently.
        let a = sys.matrix();
        let x: Vec<f64> = sys.particle_of_row.iter().map(|&i| pressure[i as usize]).collect();
        let mut r2 = 0.0;
        let mut b2 = 0.0;
        for i in 0..x.len() {
            let (cols, vals) = a.row(i);
            let ax: f64 = cols.iter().zip(vals).map(|(&j, &v)| v * x[j as usize]).sum();
            r2 += (sys.rhs[i] - ax).powi(2);
            b2 += sys.rhs[i].powi(2);
        }
        assert!((r2 / b2).sqrt() < 1e-9, "{preconditioner:?}: true residual {}", (r2 / b2).sqrt());
        // The Poisson solution with a negative source is a positive bump.
        assert!(pressure.iter().all(|&v| v >= 0.0));
    }

    #[test]
    fn iteration_cap_fails_instead_of_returning_garbage() {
        let (mut sys, _, kind) = lattice_system(24, -1.0e4);
        let params = PpeParams { rel_tolerance: 1e-14, max_iterations: 3, ..Default::default() };
        let mut pressure = vec![0.0; kind.len()];
        assert!(sys.solve(&mut pressure, &kind, &params).is_err());
    }
}
