//! Pair interactions: the one fused loop over neighbours.
//!
//! Seed forms (Cherfils et al. 2010):
//!   du_i/dt = -(1/ρ_i) Σ_j (p_i + p_j) ∇W_ij V_j + g,
//!   dρ_i/dt = ρ_i Σ_j (u_i - u_j)·∇W_ij V_j,
//! plus the optional terms the scene asks for. The loop is generic over const flags, and
//! `select` picks the monomorphised variant once, when the simulation is built: a scene
//! without viscosity never computes a viscous term.

#[cfg(target_arch = "x86_64")]
pub mod avx2_2d;
pub mod molteni2009_diffusion;
pub mod monaghan1992_viscosity;

use crate::boundary::{Source, Walls};
use crate::eos::Tait;
use crate::kernel::GradTable;
use crate::neighbors::{Grid, Vect};
use crate::parallel::Halo;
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
    pub alpha: f64,
    pub delta: f64,
    pub eos: Tait,
    pub gravity: Vect<D>,
}

/// Everything a particle can see: owned fluid, halo and ghosts, binned and packed in
/// canonical (cell, id) order, as a struct of arrays: component c of slot s is
/// `data[c * stride + s]`, with components x_0..x_D, v_0..v_D, vol (= m/ρ), pv (= p vol), ρ.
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
}

/// Lanes of the pair loop; the packed arrays carry this many padding slots.
pub const LANES: usize = 4;

impl<const D: usize> Neighborhood<D> {
    /// `with_rho`: pack the density too (for the viscous and diffusive terms).
    pub fn new(grid: Grid<D>, with_rho: bool) -> Self {
        Neighborhood {
            grid,
            data: Vec::new(),
            stride: 0,
            len: 0,
            ghosts: Vec::new(),
            ghost_id: Vec::new(),
            with_rho,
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

    /// Component c (0..D position, D..2D velocity, 2D volume, 2D+1 p*volume, 2D+2 density), all slots
    /// plus LANES padding slots.
    #[inline(always)]
    pub fn comp(&self, c: usize) -> &[f64] {
        &self.data[c * self.stride..(c + 1) * self.stride]
    }

    /// The source in slot s.
    pub fn source(&self, s: usize) -> Source<D> {
        Source {
            x: Vect::<D>::from_fn(|k, _| self.data[k * self.stride + s]),
            v: Vect::<D>::from_fn(|k, _| self.data[(D + k) * self.stride + s]),
            vol: self.data[2 * D * self.stride + s],
            pv: self.data[(2 * D + 1) * self.stride + s],
            // NaN when the density is not packed (no term of this scene reads it)
            rho: if self.with_rho {
                self.data[(2 * D + 2) * self.stride + s]
            } else {
                f64::NAN
            },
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
        let counts: Vec<usize> = (0..nchunks)
            .into_par_iter()
            .map(|c| range(c).map(|i| walls.ghost_count(&x[i])).sum())
            .collect();
        let total: usize = counts.iter().sum();
        let zero = Source {
            x: Vect::zeros(),
            v: Vect::zeros(),
            vol: 0.0,
            pv: 0.0,
            rho: 0.0,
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
                for i in range(c) {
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
        let ncomp = if self.with_rho { 2 * D + 3 } else { 2 * D + 2 };
        reserve_with_headroom(&mut self.data, stride * ncomp);
        self.data.resize(stride * ncomp, 0.0);
        let order = self.grid.order();
        self.data
            .par_chunks_mut(stride)
            .enumerate()
            .for_each(|(c, out)| {
                for (s, &k) in order.iter().enumerate() {
                    let k = k as usize;
                    out[s] = if k < nf {
                        match c {
                            c if c < D => x[k][c],
                            c if c < 2 * D => v[k][c - D],
                            c if c == 2 * D => mass / rho[k],
                            c if c == 2 * D + 1 => eos.pressure(rho[k]) * mass / rho[k],
                            _ => rho[k],
                        }
                    } else if k < nf + nh {
                        let r = halo.rho[k - nf];
                        match c {
                            c if c < D => halo.x[k - nf][c],
                            c if c < 2 * D => halo.v[k - nf][c - D],
                            c if c == 2 * D => mass / r,
                            c if c == 2 * D + 1 => eos.pressure(r) * mass / r,
                            _ => r,
                        }
                    } else {
                        let g = &ghosts[k - nf - nh];
                        match c {
                            c if c < D => g.x[c],
                            c if c < 2 * D => g.v[c - D],
                            c if c == 2 * D => g.vol,
                            c if c == 2 * D + 1 => g.pv,
                            _ => g.rho,
                        }
                    };
                }
                // padding: finite, unit volume (masked lanes then contribute exact zeros)
                let pad = if c == 2 * D { 1.0 } else { 0.0 };
                out[n..].iter_mut().for_each(|o| *o = pad);
            });
    }
}

/// Makes room for `n` elements with 1/32 headroom, instead of Vec's doubling, so that the
/// buffers rebuilt at every evaluation stay close to their size.
pub fn reserve_with_headroom<T>(v: &mut Vec<T>, n: usize) {
    if v.capacity() < n {
        v.reserve_exact(n + n / 32 - v.len());
    }
}

/// Signature of a monomorphised pair loop; returns the number of pair interactions
/// (neighbours inside the support, self excluded).
pub type ForceFn<const D: usize> = fn(
    &PairParams<D>,
    &Neighborhood<D>,
    &[Vect<D>],
    &[Vect<D>],
    &[f64],
    &mut [Vect<D>],
    &mut [f64],
) -> u64;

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

/// Picks the pair loop for the terms the scene uses (and the CPU's vector width).
pub fn select<const D: usize>(viscous: bool, diffusive: bool) -> ForceFn<D> {
    let avx = simd_available();
    match (viscous, diffusive, avx) {
        (false, false, false) => forces::<D, false, false, false>,
        (true, false, false) => forces::<D, true, false, false>,
        (false, true, false) => forces::<D, false, true, false>,
        (true, true, false) => forces::<D, true, true, false>,
        (false, false, true) => forces::<D, false, false, true>,
        (true, false, true) => forces::<D, true, false, true>,
        (false, true, true) => forces::<D, false, true, true>,
        (true, true, true) => forces::<D, true, true, true>,
    }
}

const CHUNK: usize = 128;

/// Accelerations and density rates of the owned particles (gather form: each particle
/// sums over its neighbours in canonical order, in LANES interleaved partial sums that are
/// combined in a fixed order; no write conflicts, so the result does not depend on the
/// thread count).
fn forces<const D: usize, const VISC: bool, const DIFF: bool, const AVX: bool>(
    pp: &PairParams<D>,
    nb: &Neighborhood<D>,
    x: &[Vect<D>],
    v: &[Vect<D>],
    rho: &[f64],
    acc: &mut [Vect<D>],
    drho: &mut [f64],
) -> u64 {
    acc.par_chunks_mut(CHUNK)
        .zip(drho.par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(c, (ac, dr))| {
            let first = c * CHUNK;
            #[cfg(target_arch = "x86_64")]
            if AVX {
                if D == 2 {
                    // SAFETY: AVX is true only when `simd_available()` found avx2 and fma;
                    // D == 2, so the casts are identities.
                    return unsafe {
                        avx2_2d::chunk::<VISC, DIFF>(
                            &*(pp as *const PairParams<D> as *const PairParams<2>),
                            &*(nb as *const Neighborhood<D> as *const Neighborhood<2>),
                            &*(x as *const [Vect<D>] as *const [Vect<2>]),
                            &*(v as *const [Vect<D>] as *const [Vect<2>]),
                            rho,
                            first,
                            &mut *(ac as *mut [Vect<D>] as *mut [Vect<2>]),
                            dr,
                        )
                    };
                }
                // SAFETY: as above.
                return unsafe { chunk_avx2::<D, VISC, DIFF>(pp, nb, x, v, rho, first, ac, dr) };
            }
            chunk::<D, VISC, DIFF>(pp, nb, x, v, rho, first, ac, dr)
        })
        .sum()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
unsafe fn chunk_avx2<const D: usize, const VISC: bool, const DIFF: bool>(
    pp: &PairParams<D>,
    nb: &Neighborhood<D>,
    x: &[Vect<D>],
    v: &[Vect<D>],
    rho: &[f64],
    first: usize,
    ac: &mut [Vect<D>],
    dr: &mut [f64],
) -> u64 {
    chunk::<D, VISC, DIFF>(pp, nb, x, v, rho, first, ac, dr)
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn chunk<const D: usize, const VISC: bool, const DIFF: bool>(
    pp: &PairParams<D>,
    nb: &Neighborhood<D>,
    x: &[Vect<D>],
    v: &[Vect<D>],
    rho: &[f64],
    first: usize,
    ac: &mut [Vect<D>],
    dr: &mut [f64],
) -> u64 {
    let table = &pp.table;
    let s2 = pp.s2;
    let h = pp.h;
    let eta2 = 0.01 * h * h;
    let mass = pp.mass;
    let visc_scale = monaghan1992_viscosity::scale(mass, pp.alpha, pp.c0);
    let diff_scale = molteni2009_diffusion::scale(pp.delta, h, pp.c0);
    let px: [&[f64]; D] = std::array::from_fn(|k| nb.comp(k));
    let pvel: [&[f64]; D] = std::array::from_fn(|k| nb.comp(D + k));
    let pvol = nb.comp(2 * D);
    let ppv = nb.comp(2 * D + 1);
    let prho = if VISC || DIFF {
        nb.comp(2 * D + 2)
    } else {
        &[]
    };
    let mut pairs = 0u64;
    for (k, (a, d)) in ac.iter_mut().zip(dr.iter_mut()).enumerate() {
        let i = first + k;
        let xi = x[i];
        let vi = v[i];
        let rhoi = rho[i];
        let pi = pp.eos.pressure(rhoi);
        let mut sa = [[0.0f64; LANES]; D];
        let mut sd = [0.0f64; LANES];
        let mut sv = [[0.0f64; LANES]; D];
        let mut sdiff = [0.0f64; LANES];
        let mut cnt = [0u64; LANES];
        let (ranges, nr) = nb.grid.ranges(&xi);
        for &(a, b) in &ranges[..nr] {
            let mut j = a;
            while j < b {
                let mut dx = [[0.0f64; LANES]; D];
                let mut r2 = [0.0f64; LANES];
                for kk in 0..D {
                    let xs = &px[kk][j..j + LANES];
                    for l in 0..LANES {
                        dx[kk][l] = xi[kk] - xs[l];
                        r2[l] += dx[kk][l] * dx[kk][l];
                    }
                }
                let mut f = [0.0f64; LANES];
                for l in 0..LANES {
                    let valid = j + l < b;
                    let fl = table.eval(r2[l]);
                    f[l] = if valid { fl } else { 0.0 };
                    cnt[l] += (valid & (r2[l] < s2)) as u64;
                }
                let vol = &pvol[j..j + LANES];
                let pv = &ppv[j..j + LANES];
                let mut dvdx = [0.0f64; LANES];
                let mut dv = [[0.0f64; LANES]; D];
                for kk in 0..D {
                    let vs = &pvel[kk][j..j + LANES];
                    for l in 0..LANES {
                        dv[kk][l] = vi[kk] - vs[l];
                        dvdx[l] += dv[kk][l] * dx[kk][l];
                    }
                }
                let mut coef = [0.0f64; LANES];
                for l in 0..LANES {
                    coef[l] = f[l] * (pi * vol[l] + pv[l]);
                    sd[l] += dvdx[l] * f[l] * vol[l];
                }
                if VISC {
                    for l in 0..LANES {
                        let rhoj = prho[j + l];
                        let mu = h * dvdx[l].min(0.0) / ((r2[l] + eta2) * (rhoi + rhoj));
                        let cv = f[l] * mu;
                        for kk in 0..D {
                            sv[kk][l] += cv * dx[kk][l];
                        }
                    }
                }
                if DIFF {
                    for l in 0..LANES {
                        let rhoj = mass / vol[l];
                        sdiff[l] += molteni2009_diffusion::pair(rhoi, rhoj, f[l], vol[l]);
                    }
                }
                for kk in 0..D {
                    for l in 0..LANES {
                        sa[kk][l] += coef[l] * dx[kk][l];
                    }
                }
                j += LANES;
            }
        }
        let hsum = |s: &[f64; LANES]| (s[0] + s[1]) + (s[2] + s[3]);
        let mut ai = pp.gravity;
        for kk in 0..D {
            ai[kk] -= hsum(&sa[kk]) / rhoi;
            if VISC {
                ai[kk] += hsum(&sv[kk]) * visc_scale;
            }
        }
        let mut di = rhoi * hsum(&sd);
        if DIFF {
            di += diff_scale * hsum(&sdiff);
        }
        *a = ai;
        *d = di;
        pairs += (cnt.iter().sum::<u64>()).saturating_sub(1);
    }
    pairs
}
