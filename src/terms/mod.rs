//! Pair interactions: the one fused loop over neighbours.
//!
//! Seed forms (Cherfils et al. 2010):
//!   du_i/dt = -(1/ρ_i) Σ_j (p_i + p_j) ∇W_ij V_j + g,
//!   dρ_i/dt = ρ_i Σ_j (u_i - u_j)·∇W_ij V_j,
//! plus the optional terms the scene asks for, computed once per pair (i, j) with the
//! common factor w = F V_i V_j (∇W_ij = F r_ij, V = m/ρ, one particle mass m):
//!   du_i/dt = g - (1/m) Σ_j w (p_i + p_j) r_ij,   dρ_i/dt = (ρ_i/V_i) Σ_j w u_ij·r_ij,
//! and j receives the same terms with r_ji = -r_ij (see `drive` for the order of the sums).
//! The loop is generic over the set of terms (`pair::Terms`), each term's formula written
//! once, over `lanes::Lanes`, for the portable loop and the AVX2 one; `select` picks the
//! compiled variant once, when the simulation is built: a scene without viscosity never
//! computes a viscous term.

#[cfg(target_arch = "x86_64")]
pub mod avx2_2d;
pub mod lanes;
pub mod lind2012_shifting;
pub mod molteni2009_diffusion;
pub mod monaghan1992_viscosity;
pub mod morris1997_laminar;
pub mod pair;
mod portable;

use crate::boundary::{Source, Walls};
use crate::eos::Tait;
use crate::kernel::GradTable;
use crate::neighbors::{Grid, Vect};
use crate::parallel::Halo;
use pair::Terms;
use rayon::prelude::*;

/// Constants of the pair loop.
#[derive(Debug, Clone)]
pub struct PairParams<const D: usize> {
    pub table: GradTable,
    /// support²
    pub s2: f64,
    pub h: f64,
    pub c0: f64,
    pub mass: f64,
    /// artificial viscosity α (0: off)
    pub alpha: f64,
    /// laminar kinematic viscosity ν, m²/s (0: off)
    pub nu: f64,
    /// density diffusion δ (0: off)
    pub delta: f64,
    /// particle shifting coefficient A (0: off); the loop then also computes ∇C
    pub shifting: f64,
    pub eos: Tait,
    pub gravity: Vect<D>,
}

/// Everything a particle can see: owned fluid, halo and ghosts, binned and packed in
/// canonical (cell, id) order, as a struct of arrays: component c of slot s is
/// `data[c * stride + s]`, with components x_0..x_D, v_0..v_D, vol (= m/ρ), p, ρ.
/// The pair loop writes its results into `out`, in slot order (see `derivs`).
#[derive(Debug, Clone)]
pub struct Neighborhood<const D: usize> {
    pub grid: Grid<D>,
    data: Vec<f64>,
    stride: usize,
    len: usize,
    ghosts: Vec<Source<D>>,
    ghost_id: Vec<u64>,
    /// whether the density component is packed (only the viscous and diffusive terms read it)
    with_rho: bool,
    /// whether the viscous velocity (`Source::vv`) is packed, at components vv_base..+D
    /// (only the laminar viscosity reads it)
    with_vv: bool,
    vv_base: usize,
    /// number of owned fluid particles (input indices 0..nf)
    nf: usize,
    /// slot of each owned particle
    slot_of: Vec<u32>,
    /// the pair loop's output: acceleration components 0..D, the density rate (D) and,
    /// with particle shifting, the concentration gradient (D + 1..2D + 1), of slot s at
    /// `out[c * stride + s]` (accumulators during the loop)
    out: Vec<f64>,
}

/// The derivatives of the last force evaluation, by owned particle.
#[derive(Clone, Copy)]
pub struct Derivs<'a, const D: usize> {
    out: &'a [f64],
    stride: usize,
    slot_of: &'a [u32],
}

impl<const D: usize> Derivs<'_, D> {
    /// Acceleration of owned particle i.
    #[inline(always)]
    pub fn acc(&self, i: usize) -> Vect<D> {
        let s = self.slot_of[i] as usize;
        Vect::<D>::from_fn(|k, _| self.out[k * self.stride + s])
    }

    /// Density rate of owned particle i.
    #[inline(always)]
    pub fn drho(&self, i: usize) -> f64 {
        self.out[D * self.stride + self.slot_of[i] as usize]
    }

    /// The gradient of the particle concentration ∇C_i = Σ_j V_j ∇W_ij at owned particle
    /// i (only after a pair loop with particle shifting, `PairParams::shifting` > 0).
    #[inline(always)]
    pub fn concentration_gradient(&self, i: usize) -> Vect<D> {
        let s = self.slot_of[i] as usize;
        Vect::<D>::from_fn(|k, _| self.out[(D + 1 + k) * self.stride + s])
    }

    /// Number of owned particles.
    pub fn len(&self) -> usize {
        self.slot_of.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slot_of.is_empty()
    }
}

/// Lanes of the pair loop; the packed arrays carry this many padding slots.
pub const LANES: usize = 4;

impl<const D: usize> Neighborhood<D> {
    /// `with_rho`: pack the density too (for the artificial viscosity and the diffusion);
    /// `with_vv`: the viscous velocity (for the laminar viscosity).
    pub fn new(grid: Grid<D>, with_rho: bool, with_vv: bool) -> Self {
        Neighborhood {
            grid,
            data: Vec::new(),
            stride: 0,
            len: 0,
            ghosts: Vec::new(),
            ghost_id: Vec::new(),
            with_rho,
            with_vv,
            vv_base: 2 * D + 2 + with_rho as usize,
            nf: 0,
            slot_of: Vec::new(),
            out: Vec::new(),
        }
    }

    /// The output buffer as scratch of at least `n` entries (its contents are lost until
    /// the next pair loop).
    pub fn scratch(&mut self, n: usize) -> &mut [f64] {
        if self.out.len() < n {
            reserve_with_headroom(&mut self.out, n);
            self.out.resize(n, 0.0);
        }
        &mut self.out[..]
    }

    /// The derivatives written by the last pair loop (valid until the next `build`).
    pub fn derivs(&self) -> Derivs<'_, D> {
        Derivs {
            out: &self.out,
            stride: self.stride,
            slot_of: &self.slot_of,
        }
    }

    pub fn ghost_count(&self) -> usize {
        self.ghosts.len()
    }

    /// Number of packed slots (fluid + halo + ghosts).
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Component c (0..D position, D..2D velocity, 2D volume, 2D+1 pressure, 2D+2 density), all slots
    /// plus LANES padding slots.
    #[inline(always)]
    pub fn comp(&self, c: usize) -> &[f64] {
        &self.data[c * self.stride..(c + 1) * self.stride]
    }

    /// Component k of the viscous velocity, all slots plus padding (only when packed).
    #[inline(always)]
    pub fn viscous_velocity(&self, k: usize) -> &[f64] {
        debug_assert!(self.with_vv);
        self.comp(self.vv_base + k)
    }

    /// The source in slot s.
    pub fn source(&self, s: usize) -> Source<D> {
        Source {
            x: Vect::<D>::from_fn(|k, _| self.data[k * self.stride + s]),
            v: Vect::<D>::from_fn(|k, _| self.data[(D + k) * self.stride + s]),
            vol: self.data[2 * D * self.stride + s],
            p: self.data[(2 * D + 1) * self.stride + s],
            // NaN when the density is not packed (no term of this scene reads it)
            rho: if self.with_rho {
                self.data[(2 * D + 2) * self.stride + s]
            } else {
                f64::NAN
            },
            vv: Vect::<D>::from_fn(|k, _| {
                let c = if self.with_vv {
                    self.vv_base + k
                } else {
                    D + k
                };
                self.data[c * self.stride + s]
            }),
        }
    }

    /// Rebuilds ghosts, bins and packs. `x, v, rho, id` are the owned fluid particles.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        &mut self,
        walls: &Walls<D>,
        mass: f64,
        eos: &Tait,
        x: &[Vect<D>],
        v: &[Vect<D>],
        rho: &[f64],
        id: &[u64],
        halo: &Halo<D>,
    ) {
        self.ghosts.clear();
        self.ghost_id.clear();
        // ghosts of the owned particles: counted, then written in parallel chunks into
        // their exact places (particle order), with no intermediate buffers
        const GCHUNK: usize = 2048;
        let nchunks = x.len().div_ceil(GCHUNK);
        let range = |c: usize| c * GCHUNK..((c + 1) * GCHUNK).min(x.len());
        // the particles with ghosts (near a wall), and their ghost counts, by chunk
        let near: Vec<(Vec<u32>, usize)> = (0..nchunks)
            .into_par_iter()
            .map(|c| {
                let mut idx = Vec::new();
                let mut count = 0;
                for i in range(c) {
                    let g = walls.ghost_count(&x[i]);
                    if g > 0 {
                        idx.push(i as u32);
                        count += g;
                    }
                }
                (idx, count)
            })
            .collect();
        let counts: Vec<usize> = near.iter().map(|n| n.1).collect();
        let total: usize = counts.iter().sum();
        let zero = Source {
            x: Vect::zeros(),
            v: Vect::zeros(),
            vol: 0.0,
            p: 0.0,
            rho: 0.0,
            vv: Vect::zeros(),
        };
        reserve_with_headroom(&mut self.ghosts, total);
        reserve_with_headroom(&mut self.ghost_id, total);
        self.ghosts.resize(total, zero);
        self.ghost_id.resize(total, 0);
        {
            let mut gs: Vec<(&mut [Source<D>], &mut [u64])> = Vec::with_capacity(nchunks);
            let (mut rest_g, mut rest_id) = (&mut self.ghosts[..], &mut self.ghost_id[..]);
            for &k in &counts {
                let (a, b) = std::mem::take(&mut rest_g).split_at_mut(k);
                let (c, d) = std::mem::take(&mut rest_id).split_at_mut(k);
                gs.push((a, c));
                rest_g = b;
                rest_id = d;
            }
            gs.into_par_iter().enumerate().for_each(|(c, (g, gid))| {
                let mut k = 0;
                for &i in &near[c].0 {
                    let i = i as usize;
                    walls.ghosts_of(&x[i], &v[i], rho[i], id[i], mass, eos, |s, sid| {
                        g[k] = s;
                        gid[k] = sid;
                        k += 1;
                    });
                }
            });
        }
        for i in 0..halo.len() {
            let (g, gid) = (&mut self.ghosts, &mut self.ghost_id);
            walls.ghosts_of(
                &halo.x[i],
                &halo.v[i],
                halo.rho[i],
                halo.id[i],
                mass,
                eos,
                |s, sid| {
                    g.push(s);
                    gid.push(sid);
                },
            );
        }
        if !walls.periodic.is_empty() {
            walls.periodic.add_images(
                &[(x, v, rho, id), (&halo.x, &halo.v, &halo.rho, &halo.id)],
                |r| (mass / r, eos.pressure(r)),
                &mut self.ghosts,
                &mut self.ghost_id,
            );
        }
        let nf = x.len();
        let nh = halo.len();
        let ng = self.ghosts.len();
        let ghosts = &self.ghosts;
        let ghost_id = &self.ghost_id;
        self.grid.build(
            nf + nh + ng,
            |k| {
                if k < nf {
                    x[k]
                } else if k < nf + nh {
                    halo.x[k - nf]
                } else {
                    ghosts[k - nf - nh].x
                }
            },
            |k| {
                if k < nf {
                    id[k]
                } else if k < nf + nh {
                    halo.id[k - nf]
                } else {
                    ghost_id[k - nf - nh]
                }
            },
        );
        let n = nf + nh + ng;
        let stride = n + LANES;
        self.len = n;
        self.stride = stride;
        let ncomp = self.vv_base + if self.with_vv { D } else { 0 };
        reserve_with_headroom(&mut self.data, stride * ncomp);
        self.data.resize(stride * ncomp, 0.0);
        self.nf = nf;
        self.slot_of.clear();
        reserve_with_headroom(&mut self.slot_of, nf);
        self.slot_of.resize(nf, 0);
        let order = self.grid.order();
        // one pass over the slots, in parallel blocks, writing every component of a slot
        // (and each owned particle's slot index)
        const PACK: usize = 2048;
        let dp = SyncPtr(self.data.as_mut_ptr());
        let so = SyncPtr(self.slot_of.as_mut_ptr());
        let (with_rho, with_vv, vv_base) = (self.with_rho, self.with_vv, self.vv_base);
        (0..n.div_ceil(PACK)).into_par_iter().for_each(|b| {
            let first = b * PACK;
            for (s, &k) in order[first..((b + 1) * PACK).min(n)].iter().enumerate() {
                let (s, k) = (first + s, k as usize);
                let (xs, vs, vol, p, r, vv) = if k < nf {
                    // SAFETY: `order` is a permutation, so each owned index is written once.
                    unsafe { so.write(k, s as u32) };
                    let r = rho[k];
                    (x[k], v[k], mass / r, eos.pressure(r), r, v[k])
                } else if k < nf + nh {
                    let r = halo.rho[k - nf];
                    let vh = halo.v[k - nf];
                    (halo.x[k - nf], vh, mass / r, eos.pressure(r), r, vh)
                } else {
                    let g = &ghosts[k - nf - nh];
                    (g.x, g.v, g.vol, g.p, g.rho, g.vv)
                };
                // SAFETY: slot s < n < stride, components < ncomp: inside `data`; each slot
                // is written by one block only.
                unsafe {
                    for c in 0..D {
                        dp.write(c * stride + s, xs[c]);
                        dp.write((D + c) * stride + s, vs[c]);
                    }
                    dp.write(2 * D * stride + s, vol);
                    dp.write((2 * D + 1) * stride + s, p);
                    if with_rho {
                        dp.write((2 * D + 2) * stride + s, r);
                    }
                    if with_vv {
                        for c in 0..D {
                            dp.write((vv_base + c) * stride + s, vv[c]);
                        }
                    }
                }
            }
        });
        // padding: finite, unit volume (masked lanes then contribute exact zeros)
        for c in 0..ncomp {
            let pad = if c == 2 * D { 1.0 } else { 0.0 };
            self.data[c * stride + n..(c + 1) * stride]
                .iter_mut()
                .for_each(|o| *o = pad);
        }
    }
}

/// A raw pointer that parallel tasks share to write disjoint entries of one buffer (the
/// packed data, the slot indices, the pair loop's accumulators).
pub struct SyncPtr<T>(pub *mut T);

impl<T> Clone for SyncPtr<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for SyncPtr<T> {}
// SAFETY: every user writes only entries that no other task touches (see each use).
unsafe impl<T> Send for SyncPtr<T> {}
unsafe impl<T> Sync for SyncPtr<T> {}

impl<T> SyncPtr<T> {
    /// # Safety
    /// k in bounds, and no other task touches entry k.
    #[inline(always)]
    unsafe fn write(self, k: usize, v: T) {
        unsafe { *self.0.add(k) = v };
    }
}

/// Makes room for `n` elements with 1/32 headroom, instead of Vec's doubling, so that the
/// buffers rebuilt at every evaluation stay close to their size. The sizes were planned at
/// creation (limits::check_memory); should the flow outgrow them (ghosts, halo) and the
/// allocation fail, this panics — a panic the C boundary catches — instead of aborting.
pub fn reserve_with_headroom<T>(v: &mut Vec<T>, n: usize) {
    if v.capacity() < n {
        let more = n + n / 32 - v.len();
        if let Err(e) = v.try_reserve_exact(more) {
            panic!(
                "out of memory: cannot grow a buffer to {n} elements of {} B ({e})",
                std::mem::size_of::<T>()
            );
        }
    }
}

/// Signature of a monomorphised pair loop: fills `nb`'s derivatives (see
/// `Neighborhood::derivs`) for the owned particles, whose densities are `rho` (input order),
/// and returns the number of pair interactions (neighbours inside the support, self
/// excluded).
pub type ForceFn<const D: usize> = fn(&PairParams<D>, &mut Neighborhood<D>, &[f64]) -> u64;

/// Whether this CPU runs the AVX2 build of the pair loop.
pub fn simd_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
            && std::is_x86_feature_detected!("fma")
            && std::is_x86_feature_detected!("popcnt")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Picks the pair loop compiled for the terms `pp` switches on (a coefficient above zero)
/// and the CPU's vector width: one level of choice per term (see `pair`).
pub fn select<const D: usize>(pp: &PairParams<D>) -> ForceFn<D> {
    fn artificial<const D: usize>(pp: &PairParams<D>) -> ForceFn<D> {
        if pp.alpha > 0.0 {
            laminar::<D, true>(pp)
        } else {
            laminar::<D, false>(pp)
        }
    }
    fn laminar<const D: usize, const A: bool>(pp: &PairParams<D>) -> ForceFn<D> {
        if pp.nu > 0.0 {
            diffusion::<D, A, true>(pp)
        } else {
            diffusion::<D, A, false>(pp)
        }
    }
    fn diffusion<const D: usize, const A: bool, const L: bool>(pp: &PairParams<D>) -> ForceFn<D> {
        if pp.delta > 0.0 {
            shifting::<D, A, L, true>(pp)
        } else {
            shifting::<D, A, L, false>(pp)
        }
    }
    fn shifting<const D: usize, const A: bool, const L: bool, const F: bool>(
        pp: &PairParams<D>,
    ) -> ForceFn<D> {
        if pp.shifting > 0.0 {
            vector::<D, pair::With<A, L, F, true>>()
        } else {
            vector::<D, pair::With<A, L, F, false>>()
        }
    }
    fn vector<const D: usize, T: Terms>() -> ForceFn<D> {
        if simd_available() {
            forces::<D, T, true>
        } else {
            forces::<D, T, false>
        }
    }
    artificial(pp)
}

/// One pass over the pairs of a chunk of columns, implemented by the portable loop and the
/// AVX2 one. For each pair (i, j), i < j in canonical order, the pair's terms are computed
/// once, by i's pass: added to i's partial sums (`own`: i is an owned particle of the
/// chunk) and scattered onto j's accumulator (`scatter`: j's column is in the chunk).
pub trait PairRows {
    type Pass;
    /// Zeros the accumulators of slots a..b.
    fn zero(&mut self, a: usize, b: usize);
    /// Starts i's pass.
    fn begin(&self, i: usize, own: bool) -> Self::Pass;
    /// The pairs of i with the slots a..b (all after i); returns the pair interactions
    /// counted (i's side when `own`, the owned j's side when `scatter`).
    fn row(&mut self, p: &mut Self::Pass, a: usize, b: usize, own: bool, scatter: bool) -> u64;
    /// Ends an owned i's pass: its accumulator (the scattered terms of every j before it)
    /// plus its partial sums give its acceleration and density rate, written in place.
    fn finish(&mut self, p: Self::Pass);
}

/// Raw, shareable view of the derivative buffer: every chunk of `forces` writes only the
/// slots of its own columns.
pub type OutPtr = SyncPtr<f64>;

/// The symmetric pair loop over the columns X0..X1 of the grid (axis 0), run by one task.
///
/// Each particle's sum runs in one fixed order, whatever the chunking, the thread count or
/// the MPI decomposition: first the terms of every neighbour j before it in canonical
/// order, one by one in that order (scattered by j's pass, which always runs before), then
/// its own partial sums over the neighbours after it (LANES interleaved sums combined in a
/// fixed order). The column X0 - 1 before the chunk (the last of the previous chunk, or halo)
/// is passed over again, scattering only onto the chunk.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn drive<const D: usize, K: PairRows>(
    k: &mut K,
    grid: &Grid<D>,
    nf: u32,
    x0: usize,
    x1: usize,
) -> u64 {
    let cs = grid.column_stride();
    let st = grid.starts();
    let order = grid.order_padded();
    let offs = grid.row_offsets();
    let slot = |c: usize| st[c] as usize;
    let mut pairs = 0u64;
    k.zero(slot(x0 * cs), slot(x1 * cs));
    if x0 > 0 {
        for c in (x0 - 1) * cs..x0 * cs {
            for i in slot(c)..slot(c + 1) {
                let mut p = k.begin(i, false);
                for &off in offs {
                    let r = (c as isize + off) as usize;
                    if off > 0 && r / cs == x0 {
                        pairs += k.row(&mut p, slot(r - 1), slot(r + 2), false, true);
                    }
                }
            }
        }
    }
    for c in x0 * cs..x1 * cs {
        for i in slot(c)..slot(c + 1) {
            let own = order[i] < nf;
            let mut p = k.begin(i, own);
            pairs += k.row(&mut p, i + 1, slot(c + 2), own, true);
            for &off in offs {
                if off <= 0 {
                    continue;
                }
                let r = (c as isize + off) as usize;
                let scatter = r / cs < x1;
                if own || scatter {
                    pairs += k.row(&mut p, slot(r - 1), slot(r + 2), own, scatter);
                }
            }
            if own {
                k.finish(p);
            }
        }
    }
    pairs
}

/// Splits the columns holding owned particles into about `n` chunks of similar slot counts.
fn chunks<const D: usize>(grid: &Grid<D>, lo: usize, hi: usize, n: usize) -> Vec<(usize, usize)> {
    let cs = grid.column_stride();
    let st = grid.starts();
    let slot = |x: usize| st[x * cs] as usize;
    let (s0, s1) = (slot(lo), slot(hi));
    let n = n.clamp(1, (hi - lo).max(1));
    let mut out = Vec::with_capacity(n);
    let mut a = lo;
    for q in 1..=n {
        let target = s0 + (s1 - s0) * q / n;
        let mut b = a + 1;
        while b < hi && slot(b) < target {
            b += 1;
        }
        if q == n {
            b = hi;
        }
        if b > a {
            out.push((a, b));
            a = b;
        }
        if a >= hi {
            break;
        }
    }
    out
}

/// Accelerations and density rates of the owned particles, by the symmetric pair loop over
/// chunks of columns in parallel (see `drive`).
fn forces<const D: usize, T: Terms, const AVX: bool>(
    pp: &PairParams<D>,
    nb: &mut Neighborhood<D>,
    rho: &[f64],
) -> u64 {
    let nf = nb.nf;
    let ncomp = if T::SHIFTING { 2 * D + 1 } else { D + 1 };
    let stride = nb.stride;
    let mut out = std::mem::take(&mut nb.out);
    reserve_with_headroom(&mut out, ncomp * stride);
    out.resize(ncomp * stride, 0.0);
    if nf == 0 {
        nb.out = out;
        return 0;
    }
    let pairs = {
        let nb = &*nb;
        // the columns holding owned particles
        let (lo, hi) = nb
            .slot_of
            .par_iter()
            .with_min_len(4096)
            .map(|&s| {
                let x = nb.comp(0)[s as usize];
                let c = nb.grid.axis_cell(0, x);
                (c, c)
            })
            .reduce(|| (usize::MAX, 0), |a, b| (a.0.min(b.0), a.1.max(b.1)));
        // one chunk per thread (one chunk: no column passed twice)
        let plan = chunks(&nb.grid, lo, hi + 1, rayon::current_num_threads());
        let ptr: OutPtr = SyncPtr(out.as_mut_ptr());
        plan.par_iter()
            .map(|&(x0, x1)| {
                #[cfg(target_arch = "x86_64")]
                if AVX {
                    if D == 2 {
                        // SAFETY: AVX is true only when `simd_available()` found avx2 and fma;
                        // D == 2, so the cast is an identity; chunks write disjoint slots.
                        return unsafe {
                            avx2_2d::run::<T>(
                                &*(pp as *const PairParams<D> as *const PairParams<2>),
                                &*(nb as *const Neighborhood<D> as *const Neighborhood<2>),
                                rho,
                                ptr,
                                x0,
                                x1,
                            )
                        };
                    }
                    // SAFETY: as above.
                    return unsafe { portable::run_avx2::<D, T>(pp, nb, rho, ptr, x0, x1) };
                }
                portable::run::<D, T>(pp, nb, rho, ptr, x0, x1)
            })
            .sum()
    };
    nb.out = out;
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Kernel;
    use crate::scene::{KernelKind, Scene};

    /// xorshift, so tests need no extra crate
    fn rng(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The symmetric loop (portable and, where the CPU has it, AVX2) against a brute-force
    /// gather of the seed's forms over every slot, on a perturbed cloud filling a tank with
    /// walls on every side (ghosts along walls and in corners), random velocities and
    /// densities, with every combination of the artificial viscosity, the laminar viscosity,
    /// the density diffusion and the shifting's concentration gradient.
    fn check<const D: usize>(seed0: u64) {
        let walls = if D == 2 {
            r#"["left", "right", "bottom", "top"]"#
        } else {
            r#"["left", "right", "bottom", "top", "front", "back"]"#
        };
        let vec = |v: f64| vec![v; D];
        let text = format!(
            "dim = {D}\nend_time = 1.0\n[fluid]\ngravity = {:?}\nreference_depth = 0.3\n\
             [numerics]\ndx = 0.02\nviscosity = {{ artificial = 0.05 }}\n\
             density_diffusion = {{ delta = 0.1 }}\n[tank]\nmin = {:?}\nmax = {:?}\n\
             walls = {walls}\nwall_condition = {{ bottom = \"no_slip\", top = \"no_slip\" }}\n\
             wall_velocity = {{ top = {:?} }}\n[[fluid_box]]\nmin = {:?}\nmax = {:?}\n",
            {
                let mut g = vec(0.0);
                g[D - 1] = -9.81;
                g
            },
            vec(0.0),
            vec(0.3),
            {
                let mut u = vec(0.0);
                u[0] = 0.7;
                u
            },
            vec(0.0),
            vec(0.3)
        );
        let scene = Scene::from_toml_str(&text).unwrap();
        let dx = 0.02;
        let h = 1.33 * dx;
        let kernel = Kernel::new(KernelKind::Gaussian, h, D);
        let support = kernel.support();
        let c0 = scene.sound_speed();
        let eos = Tait::new(1000.0, c0, scene.fluid.eos_exponent);
        let walls = Walls::<D>::from_scene(&scene, support);
        let mass = 1000.0 * dx.powi(D as i32);
        let mut seed = seed0;
        let n_side = (0.3 / dx) as usize;
        let mut x = Vec::new();
        let mut v = Vec::new();
        let mut rho = Vec::new();
        let mut id = Vec::new();
        let total = n_side.pow(D as u32);
        for c in 0..total {
            let mut p = Vect::<D>::zeros();
            let mut rem = c;
            for k in 0..D {
                let ik = rem % n_side;
                rem /= n_side;
                p[k] = (ik as f64 + 0.5 + 0.3 * (rng(&mut seed) - 0.5)) * dx;
            }
            x.push(p);
            v.push(Vect::<D>::from_fn(|_, _| rng(&mut seed) - 0.5));
            rho.push(1000.0 * (1.0 + 0.01 * (rng(&mut seed) - 0.5)));
            // storage order unrelated to the id order
            id.push(((c * 7919) % total) as u64 * 64);
        }
        let mut lo = [0.0; D];
        let mut hi = [0.0; D];
        for k in 0..D {
            lo[k] = -support;
            hi[k] = 0.3 + support;
        }
        const NU: f64 = 0.05;
        for combo in 0..16u32 {
            let (visc, lam, diff) = (combo & 1 != 0, combo & 2 != 0, combo & 4 != 0);
            let shift = combo & 8 != 0;
            let pp = PairParams::<D> {
                table: GradTable::new(&kernel),
                s2: support * support,
                h,
                c0,
                mass,
                alpha: if visc { 0.05 } else { 0.0 },
                nu: if lam { NU } else { 0.0 },
                delta: if diff { 0.1 } else { 0.0 },
                shifting: if shift { 2.0 } else { 0.0 },
                eos,
                gravity: Vect::<D>::from_fn(|k, _| if k == D - 1 { -9.81 } else { 0.0 }),
            };
            let mut nb = Neighborhood::new(Grid::<D>::new(lo, hi, support), visc || diff, lam);
            nb.build(&walls, mass, &eos, &x, &v, &rho, &id, &Halo::default());
            assert!(nb.ghost_count() > 0);
            // brute force: every slot, the seed's forms written plainly
            let vs = monaghan1992_viscosity::scale(mass, pp.alpha, c0);
            let ds = molteni2009_diffusion::scale(pp.delta, h, c0);
            let mut want = Vec::new();
            let mut scale = Vec::new();
            let mut pairs = 0u64;
            for i in 0..x.len() {
                let pi = eos.pressure(rho[i]);
                let mut a = Vect::<D>::zeros();
                let mut a_abs = 0.0;
                let mut d = 0.0;
                let mut d_abs = 0.0;
                let mut gc = Vect::<D>::zeros();
                let mut gc_abs = 0.0;
                for s in 0..nb.len() {
                    if s == nb.slot_of[i] as usize {
                        continue;
                    }
                    let src = nb.source(s);
                    let r = x[i] - src.x;
                    let r2 = r.norm_squared();
                    if r2 >= pp.s2 {
                        continue;
                    }
                    pairs += 1;
                    let f = pp.table.eval(r2);
                    let dv = v[i] - src.v;
                    let mut ta = -(pi + src.p) * src.vol * f / rho[i] * r;
                    if visc {
                        let rho_j = src.rho;
                        let mu = monaghan1992_viscosity::pair(
                            h,
                            &dv,
                            &r,
                            r2,
                            0.01 * h * h,
                            rho[i],
                            rho_j,
                        );
                        ta += vs * f * mu * r;
                    }
                    if lam {
                        // Morris et al. (1997): m_j (μ_i + μ_j) F r² u_ij / (ρ_i ρ_j (r² + η²))
                        // with m_j = ρ_j V_j and μ = ρ0 ν
                        let two_mu = 2.0 * 1000.0 * NU;
                        let eta2 = 0.01 * h * h;
                        // the viscous velocity: a no-slip ghost's 2 U - u
                        let dvv = v[i] - src.vv;
                        ta += (src.vol * two_mu * f * r2 / (rho[i] * (r2 + eta2))) * dvv;
                    }
                    let mut td = rho[i] * src.vol * f * dv.dot(&r);
                    if diff {
                        td += ds * molteni2009_diffusion::pair(rho[i], src.rho, f, src.vol);
                    }
                    gc += src.vol * f * r;
                    gc_abs += (src.vol * f * r).norm();
                    a += ta;
                    a_abs += ta.norm();
                    d += td;
                    d_abs += td.abs();
                }
                want.push((a + pp.gravity, d, gc));
                scale.push((a_abs + 9.81, d_abs + 1e-300, gc_abs + 1e-300));
            }
            let mut variants: Vec<ForceFn<D>> = vec![if shift {
                match (visc, lam, diff) {
                    (false, false, false) => {
                        forces::<D, pair::With<false, false, false, true>, false>
                    }
                    (true, false, false) => {
                        forces::<D, pair::With<true, false, false, true>, false>
                    }
                    (false, true, false) => {
                        forces::<D, pair::With<false, true, false, true>, false>
                    }
                    (true, true, false) => forces::<D, pair::With<true, true, false, true>, false>,
                    (false, false, true) => {
                        forces::<D, pair::With<false, false, true, true>, false>
                    }
                    (true, false, true) => forces::<D, pair::With<true, false, true, true>, false>,
                    (false, true, true) => forces::<D, pair::With<false, true, true, true>, false>,
                    (true, true, true) => forces::<D, pair::With<true, true, true, true>, false>,
                }
            } else {
                match (visc, lam, diff) {
                    (false, false, false) => forces::<D, pair::With<false, false, false>, false>,
                    (true, false, false) => forces::<D, pair::With<true, false, false>, false>,
                    (false, true, false) => forces::<D, pair::With<false, true, false>, false>,
                    (true, true, false) => forces::<D, pair::With<true, true, false>, false>,
                    (false, false, true) => forces::<D, pair::With<false, false, true>, false>,
                    (true, false, true) => forces::<D, pair::With<true, false, true>, false>,
                    (false, true, true) => forces::<D, pair::With<false, true, true>, false>,
                    (true, true, true) => forces::<D, pair::With<true, true, true>, false>,
                }
            }];
            if simd_available() {
                variants.push(select::<D>(&pp));
            }
            for (vi, force) in variants.into_iter().enumerate() {
                for threads in [1, 3] {
                    let pool = rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .unwrap();
                    let got_pairs = pool.install(|| force(&pp, &mut nb, &rho));
                    assert_eq!(
                        got_pairs, pairs,
                        "D = {D} visc {visc} lam {lam} diff {diff} variant {vi}"
                    );
                    let dr = nb.derivs();
                    for i in 0..x.len() {
                        let (a, d, gc) = want[i];
                        let (sa, sd, sg) = scale[i];
                        let ea = (dr.acc(i) - a).norm() / sa;
                        let ed = (dr.drho(i) - d).abs() / sd;
                        if shift {
                            let eg = (dr.concentration_gradient(i) - gc).norm() / sg;
                            assert!(eg < 1e-12, "D = {D} combo {combo} particle {i}: grad C");
                        }
                        assert!(
                            ea < 1e-12 && ed < 1e-12,
                            "D = {D} visc {visc} lam {lam} diff {diff} variant {vi} threads {threads} \
                             particle {i}: acc {:?} vs {:?}, drho {} vs {d}",
                            dr.acc(i),
                            a,
                            dr.drho(i)
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn symmetric_loop_equals_brute_force_2d() {
        check::<2>(0x2545_F491_4F6C_DD1D);
    }

    #[test]
    fn symmetric_loop_equals_brute_force_3d() {
        check::<3>(0x9E37_79B9_7F4A_7C15);
    }
}
