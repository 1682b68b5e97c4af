//! Periodic faces: an axis whose two faces are joined (`tank.periodic`).
//!
//! A particle that leaves through one face comes back through the other (`wrap`, at the
//! end of each step), and every source (fluid, halo, ghost) closer than `reach` to a
//! periodic face has an image shifted by the period across the other face, so that the
//! particles near one face see those near the other. The reach is one kernel support plus
//! h: within a step (the integrator's stages) a particle moves less than cfl · h ≤ h, so a
//! particle may stand up to h beyond a face before it is wrapped, and the image of each
//! particle it can see must exist — and the image of a pair's one particle exists exactly
//! when the other's does, so every pair across the seam is counted on both sides. The images of the first axis are
//! imaged again across the second (the corners of a doubly periodic box). An image's id is
//! its source's id with a bit of its own (the top ones of the ghost bits, which the walls
//! of a periodic axis leave free), so images are ordered like any other source and the
//! sums stay independent of the decomposition.

use super::{GHOST_BITS, Source};
use crate::neighbors::Vect;
use crate::scene::Scene;

/// Positions, velocities, densities and ids of a set of particles.
pub type Particles<'a, const D: usize> = (&'a [Vect<D>], &'a [Vect<D>], &'a [f64], &'a [u64]);

/// One periodic axis.
#[derive(Debug, Clone, Copy)]
struct Axis {
    axis: usize,
    min: f64,
    max: f64,
}

#[derive(Debug, Clone, Default)]
pub struct Periodic<const D: usize> {
    axes: Vec<Axis>,
    /// kernel support + h
    reach: f64,
}

impl<const D: usize> Periodic<D> {
    /// How far beyond a periodic face images reach (m): the neighbour grid must cover it.
    pub fn reach(scene: &Scene) -> f64 {
        scene.support() + scene.numerics.h_over_dx * scene.numerics.dx
    }

    pub fn from_scene(scene: &Scene) -> Self {
        Periodic {
            axes: scene
                .tank
                .periodic
                .iter()
                .map(|a| Axis {
                    axis: a.index(),
                    min: scene.tank.min[a.index()],
                    max: scene.tank.max[a.index()],
                })
                .collect(),
            reach: Self::reach(scene),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.axes.is_empty()
    }

    /// Brings x back into [min, max) along every periodic axis; whether it moved.
    #[inline]
    pub fn wrap(&self, x: &mut Vect<D>) -> bool {
        let mut moved = false;
        for a in &self.axes {
            let len = a.max - a.min;
            let c = &mut x[a.axis];
            if *c >= a.max {
                *c -= len;
                moved = true;
            } else if *c < a.min {
                *c += len;
                moved = true;
            }
            // a coordinate just below max may round to max after the shift: keep [min, max)
            if *c >= a.max {
                *c = a.min;
            }
        }
        moved
    }

    /// The shifts of a point at coordinate c of axis a: (+period, bit) when it is within
    /// `reach` of the min face, (−period, bit) within `reach` of the max face.
    #[inline]
    fn shifts(&self, p: usize, c: f64) -> [Option<(f64, u64)>; 2] {
        let a = &self.axes[p];
        let len = a.max - a.min;
        let bit = |dir: usize| 1u64 << (GHOST_BITS as usize - 1 - (2 * p + dir));
        [
            (c < a.min + self.reach).then(|| (len, bit(0))),
            (c > a.max - self.reach).then(|| (-len, bit(1))),
        ]
    }

    /// Calls f with the axis-0 coordinate of each image of x across a periodic axis 0 (for
    /// the halo exchange: where the images fall).
    #[inline]
    pub fn images_x(&self, x: &Vect<D>, mut f: impl FnMut(f64)) {
        if let Some(p) = self.axes.iter().position(|a| a.axis == 0) {
            for (shift, _) in self.shifts(p, x[0]).into_iter().flatten() {
                f(x[0] + shift);
            }
        }
    }

    /// Appends to (`sources`, `ids`) the images of every source: the particles of each
    /// `fluid` set (position, velocity, density, id), then the entries of `sources` already
    /// there, axis by axis (images of one axis imaged across the next). `vol_p` gives a
    /// fluid particle's (volume, pressure) from its density.
    pub fn add_images(
        &self,
        fluid: &[Particles<'_, D>],
        vol_p: impl Fn(f64) -> (f64, f64),
        sources: &mut Vec<Source<D>>,
        ids: &mut Vec<u64>,
    ) {
        for p in 0..self.axes.len() {
            let axis = self.axes[p].axis;
            let n_sources = sources.len();
            for &(x, v, rho, id) in fluid {
                for i in 0..x.len() {
                    for (shift, bit) in self.shifts(p, x[i][axis]).into_iter().flatten() {
                        let (vol, pr) = vol_p(rho[i]);
                        let mut xs = x[i];
                        xs[axis] += shift;
                        sources.push(Source {
                            x: xs,
                            v: v[i],
                            vol,
                            p: pr,
                            rho: rho[i],
                            vv: v[i],
                        });
                        ids.push(id[i] | bit);
                    }
                }
            }
            for s in 0..n_sources {
                for (shift, bit) in self.shifts(p, sources[s].x[axis]).into_iter().flatten() {
                    let mut img = sources[s];
                    img.x[axis] += shift;
                    sources.push(img);
                    ids.push(ids[s] | bit);
                }
            }
        }
    }
}
