//! The terms of one pair, composed at compile time from the terms a scene uses. Both pair
//! loops (portable and AVX2) call these functions, on one candidate (`f64`) or four
//! (`V4`); each term's formula lives in the file named after it. A term the scene does not
//! use is a `false` constant here: its code is not in the compiled loop.
//!
//! Adding a term: a constant in `Terms`, a parameter of `With`, one level in
//! `super::select`, and its contribution below.

use super::PairParams;
use super::lanes::Lanes;
use super::lind2012_shifting as shifting;
use super::morris1997_laminar as laminar;
use super::{molteni2009_diffusion as diffusion, monaghan1992_viscosity as artificial};

/// The set of pair terms of a compiled loop.
pub trait Terms: Send + Sync + 'static {
    /// Monaghan (1992) artificial viscosity.
    const ARTIFICIAL: bool;
    /// Morris et al. (1997) laminar viscosity.
    const LAMINAR: bool;
    /// Molteni & Colagrossi (2009) density diffusion.
    const DIFFUSION: bool;
    /// The diffusion's density difference without its hydrostatic part (Fourtakas et
    /// al. 2019); only with `DIFFUSION`.
    const HYDROSTATIC: bool;
    /// The concentration gradient of particle shifting (Lind et al. 2012): the loop
    /// also sums Σ_j V_j ∇W_ij (`lind2012_shifting`).
    const SHIFTING: bool;
    /// Plates in the flow: pairs whose two slots are near a plate pass the visibility
    /// test (`boundary::plates`).
    const PLATES: bool = false;
    /// Whether the loop reads the neighbours' densities.
    const RHO: bool = Self::ARTIFICIAL || Self::DIFFUSION;
}

/// The terms given as constants.
pub struct With<
    const ARTIFICIAL: bool,
    const LAMINAR: bool,
    const DIFFUSION: bool,
    const SHIFTING: bool = false,
    const HYDROSTATIC: bool = false,
    const PLATES: bool = false,
>;

impl<const A: bool, const L: bool, const F: bool, const S: bool, const H: bool, const P: bool> Terms
    for With<A, L, F, S, H, P>
{
    const ARTIFICIAL: bool = A;
    const LAMINAR: bool = L;
    const DIFFUSION: bool = F;
    const SHIFTING: bool = S;
    const HYDROSTATIC: bool = F && H;
    const PLATES: bool = P;
}

/// Every term's constants in lane form, made once per loop.
#[derive(Clone, Copy)]
pub struct Consts<L> {
    artificial: artificial::Consts<L>,
    laminar: laminar::Consts<L>,
    diffusion: L,
}

impl<L: Lanes> Consts<L> {
    pub fn new<const D: usize>(pp: &PairParams<D>) -> Self {
        Consts {
            artificial: artificial::Consts::new(pp.h, pp.mass, pp.alpha, pp.c0),
            laminar: laminar::Consts::new(pp.nu, pp.eos.rho0, pp.h),
            diffusion: L::splat(diffusion::scale(pp.delta, pp.h, pp.c0)),
        }
    }
}

/// What the terms read of a pair (i, j).
#[derive(Clone, Copy)]
pub struct Pair<L> {
    /// ∇W_ij = f r_ij
    pub f: L,
    /// f V_i V_j
    pub w: L,
    pub r2: L,
    /// p_i + p_j
    pub psum: L,
    /// u_ij · r_ij
    pub dvdx: L,
    /// NaN or zero unless `Terms::RHO`
    pub rho_i: L,
    pub rho_j: L,
    /// the hydrostatic density difference ρ^H_i − ρ^H_j = (ρ0 g / c0²)·r_ij; zero unless
    /// `Terms::HYDROSTATIC`
    pub dh: L,
}

/// What a pair adds: to i's momentum sum q r_ij - λ u_ij (j: the opposite), and to the
/// continuity sums through `own_continuity` / `neighbour_continuity` (with d).
#[derive(Clone, Copy)]
pub struct PairTerms<L> {
    pub q: L,
    /// λ: zero unless `Terms::LAMINAR`
    pub lam: L,
    /// the diffusion's density difference term: zero unless `Terms::DIFFUSION`
    pub d: L,
}

/// The pair's terms.
#[inline(always)]
pub fn terms<T: Terms, L: Lanes>(k: &Consts<L>, p: &Pair<L>) -> PairTerms<L> {
    let mut q = p.w.mul(p.psum);
    if T::ARTIFICIAL {
        q = artificial::radial(&k.artificial, p.f, p.r2, p.dvdx, p.rho_i, p.rho_j, q);
    }
    let lam = if T::LAMINAR {
        laminar::coefficient(&k.laminar, p.w, p.r2)
    } else {
        L::splat(0.0)
    };
    let d = if T::HYDROSTATIC {
        diffusion::difference_hydrostatic(k.diffusion, p.rho_i, p.rho_j, p.dh)
    } else if T::DIFFUSION {
        diffusion::difference(k.diffusion, p.rho_i, p.rho_j)
    } else {
        L::splat(0.0)
    };
    PairTerms { q, lam, d }
}

/// i's continuity sum plus the pair's term.
#[inline(always)]
pub fn own_continuity<T: Terms, L: Lanes>(p: &Pair<L>, t: &PairTerms<L>, sum: L) -> L {
    if T::DIFFUSION {
        diffusion::own(p.w, p.dvdx, p.rho_i, t.d, sum)
    } else {
        p.w.mul_add(p.dvdx, sum)
    }
}

/// The pair's term in j's continuity sum.
#[inline(always)]
pub fn neighbour_continuity<T: Terms, L: Lanes>(p: &Pair<L>, t: &PairTerms<L>) -> L {
    if T::DIFFUSION {
        diffusion::neighbour(p.w, p.dvdx, p.rho_j, t.d)
    } else {
        p.w.mul(p.dvdx)
    }
}

/// i's concentration-gradient sum with the pair's term (`lind2012_shifting`).
#[inline(always)]
pub fn shift_own<L: Lanes>(p: &Pair<L>, dx: L, sum: L) -> L {
    shifting::own(p.w, dx, sum)
}

/// j's concentration-gradient sum with the pair's term (`lind2012_shifting`).
#[inline(always)]
pub fn shift_neighbour<L: Lanes>(p: &Pair<L>, dx: L, sum: L) -> L {
    shifting::neighbour(p.w, dx, sum)
}

/// dρ_i/dt from i's complete continuity sum c (i's density ρ_i, volume V_i).
#[inline(always)]
pub fn density_rate<T: Terms>(c: f64, rho_i: f64, vol_i: f64) -> f64 {
    if T::DIFFUSION {
        c / vol_i
    } else {
        c * rho_i / vol_i
    }
}
