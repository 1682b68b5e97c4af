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

use crate::eos::Tait;
use crate::kernel::GradTable;
use crate::neighbors::{Grid, Vect};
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
    /// the hydrostatic density gradient ρ0 g / c0² removed from the diffusion's density
    /// difference (Fourtakas et al. 2019); zero for the Molteni form
    pub hydrostatic: Vect<D>,
    /// particle shifting coefficient A (0: off); the loop then also computes ∇C
    pub shifting: f64,
    /// whether the scene has plates (the loop then applies their visibility test)
    pub plates: bool,
    pub eos: Tait,
    pub gravity: Vect<D>,
}

/// Lanes of the pair loop; the packed arrays carry this many padding slots.
pub const LANES: usize = 4;

mod marrone2011_plate_nodes;
mod neighborhood;
pub use neighborhood::{Derivs, Neighborhood, SyncPtr, reserve_with_headroom};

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
            hydrostatic::<D, A, L>(pp)
        } else {
            shifting::<D, A, L, false, false>(pp)
        }
    }
    fn hydrostatic<const D: usize, const A: bool, const L: bool>(pp: &PairParams<D>) -> ForceFn<D> {
        if pp.hydrostatic.iter().any(|&k| k != 0.0) {
            shifting::<D, A, L, true, true>(pp)
        } else {
            shifting::<D, A, L, true, false>(pp)
        }
    }
    fn shifting<const D: usize, const A: bool, const L: bool, const F: bool, const H: bool>(
        pp: &PairParams<D>,
    ) -> ForceFn<D> {
        if pp.shifting > 0.0 {
            plates::<D, A, L, F, true, H>(pp)
        } else {
            plates::<D, A, L, F, false, H>(pp)
        }
    }
    fn plates<
        const D: usize,
        const A: bool,
        const L: bool,
        const F: bool,
        const S: bool,
        const H: bool,
    >(
        pp: &PairParams<D>,
    ) -> ForceFn<D> {
        if pp.plates {
            vector::<D, pair::With<A, L, F, S, H, true>>()
        } else {
            vector::<D, pair::With<A, L, F, S, H, false>>()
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
mod tests;
