//! The neighbour data of one force evaluation: owned fluid, halo, ghosts and periodic
//! images, binned and packed for the pair loop (`Neighborhood`), and the derivatives the
//! loop writes (`Derivs`).

use super::LANES;
use crate::boundary::{Plates, Source, Walls};
use crate::eos::Tait;
use crate::neighbors::{Grid, Vect};
use crate::parallel::Halo;
use rayon::prelude::*;

/// Everything a particle can see: owned fluid, halo and ghosts, binned and packed in
/// canonical (cell, id) order, as a struct of arrays: component c of slot s is
/// `data[c * stride + s]`, with components x_0..x_D, v_0..v_D, vol (= m/ρ), p, ρ.
/// The pair loop writes its results into `out`, in slot order (see `derivs`).
#[derive(Debug, Clone)]
pub struct Neighborhood<const D: usize> {
    pub grid: Grid<D>,
    pub(super) data: Vec<f64>,
    pub(super) stride: usize,
    pub(super) len: usize,
    pub(super) ghosts: Vec<Source<D>>,
    pub(super) ghost_id: Vec<u64>,
    /// whether the density component is packed (only the viscous and diffusive terms read it)
    pub(super) with_rho: bool,
    /// whether the viscous velocity (`Source::vv`) is packed, at components vv_base..+D
    /// (only the laminar viscosity reads it)
    pub(super) with_vv: bool,
    pub(super) vv_base: usize,
    /// number of owned fluid particles (input indices 0..nf)
    pub(super) nf: usize,
    /// slot of each owned particle
    pub(super) slot_of: Vec<u32>,
    /// the pair loop's output: acceleration components 0..D, the density rate (D) and,
    /// with particle shifting, the concentration gradient (D + 1..2D + 1), of slot s at
    /// `out[c * stride + s]` (accumulators during the loop)
    pub(super) out: Vec<f64>,
    /// The plates (empty without any) and, with plates, each slot's visibility tag
    /// (`boundary::plates`; padding slots 0).
    pub(super) plates: Plates<D>,
    pub(super) tags: Vec<u32>,
    /// the slot of each plate node (`Plates::nodes`), whose state `set_plate_nodes` writes
    pub(super) node_slot: Vec<u32>,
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
            plates: Plates::default(),
            tags: Vec::new(),
            node_slot: Vec::new(),
        }
    }

    /// The plates this neighbourhood was built with, and the slots' visibility tags
    /// (empty without plates).
    pub fn plates(&self) -> (&Plates<D>, &[u32]) {
        (&self.plates, &self.tags)
    }

    /// The weight (0..1) of the pair of slots a and b (always 1 without plates; see
    /// `Plates::weight`).
    #[inline(always)]
    pub fn weight(&self, a: usize, b: usize) -> f64 {
        if self.tags.is_empty() {
            return 1.0;
        }
        let (ta, tb) = (self.tags[a], self.tags[b]);
        match (ta, tb) {
            (0, 0) => 1.0,
            // a plate's ghost is seen only through its face, from within one support of
            // the plate
            (0, t) | (t, 0) => (t < 2) as u32 as f64,
            _ => {
                let x = |s: usize| Vect::<D>::from_fn(|k, _| self.data[k * self.stride + s]);
                self.plates.weight(&x(a), ta, &x(b), tb)
            }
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

    /// The slot of owned particle i.
    #[inline(always)]
    pub fn slot_of(&self, i: usize) -> usize {
        self.slot_of[i] as usize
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

    /// Rebuilds ghosts, bins and packs. `x, v, rho, id` are the owned fluid particles. The
    /// plates' nodes are packed at their places with the state of still water at rest;
    /// `set_plate_nodes` gives them theirs.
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
        // the plates' nodes, last
        let node_base = self.ghosts.len();
        let nodes = walls.plates.nodes();
        for (n, g) in nodes.iter().enumerate() {
            self.ghosts.push(Source {
                x: g.x,
                v: Vect::zeros(),
                vol: mass / eos.rho0,
                p: eos.pressure(eos.rho0),
                rho: eos.rho0,
                vv: Vect::zeros(),
            });
            self.ghost_id.push(walls.plates.node_id(n));
        }
        self.node_slot.clear();
        self.node_slot.resize(nodes.len(), 0);
        let nsp = SyncPtr(self.node_slot.as_mut_ptr());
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
        if walls.plates.is_empty() {
            self.tags.clear();
        } else {
            if self.plates.boxes != walls.plates.boxes
                || self.plates.support != walls.plates.support
                || self.plates.no_slip != walls.plates.no_slip
            {
                self.plates = walls.plates.clone();
            }
            reserve_with_headroom(&mut self.tags, stride);
            self.tags.clear();
            self.tags.resize(stride, 0);
        }
        let tp = SyncPtr(self.tags.as_mut_ptr());
        let with_tags = !self.tags.is_empty();
        let plates = &walls.plates;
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
                    if k - nf - nh >= node_base {
                        // SAFETY: each node's index appears once in the permutation.
                        unsafe { nsp.write(k - nf - nh - node_base, s as u32) };
                    }
                    let g = &ghosts[k - nf - nh];
                    (g.x, g.v, g.vol, g.p, g.rho, g.vv)
                };
                if with_tags {
                    let gid = if k < nf {
                        id[k]
                    } else if k < nf + nh {
                        halo.id[k - nf]
                    } else {
                        ghost_id[k - nf - nh]
                    };
                    // SAFETY: slot s < stride = tags.len(), written by this block only.
                    unsafe { tp.write(s, plates.tag(&xs, gid)) };
                }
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
