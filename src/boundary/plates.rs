//! Thin rigid plates in the flow: mirror ghosts per face, and a visibility cut.
//!
//! A plate is an axis-aligned box, as thin as one particle spacing. Each face is a slip
//! mirror, like a tank wall: a fluid particle outside a face, within one support of it,
//! has a ghost mirrored across the face's plane (normal velocity reversed). What makes a
//! thin plate work is the **visibility criterion** of meshless methods for cracks and
//! non-convex bodies (Belytschko, Lu & Gu 1994, Int. J. Numer. Meth. Eng. 37, 229–256;
//! Organ, Fleming, Terry & Belytschko 1996, Comput. Mech. 18, 225–235): two points
//! interact only when the segment between them does not pass through a plate. So fluid
//! above the plate never sees fluid below it (no pressure leaks through, whatever the
//! thickness), and a face's ghost is seen only *through that face*: a point sees the ghost
//! g of face f when it is on f's outer side and the segment to g crosses f's plane inside
//! the face. Seen from a point, every place behind the plate is then covered once — by a
//! real particle (line of sight free), or by the mirror image in the face the line of
//! sight enters — including around a plate's convex corners, where the two faces' mirror
//! worlds meet along the line through the corner.
//!
//! Pairs need the test only when both points are within one support of a plate (a
//! segment shorter than the support that crosses a plate has both ends that close): each
//! packed slot carries a tag (0: far from every plate; 1: a point near one; 2 + face: a
//! ghost of that face, numbered plate · 2D + face), and the pair loops test the pairs
//! whose two tags are non-zero.
//!
//! What this leaves out: a plate ghost is not mirrored again across a tank wall, so where
//! a plate meets a wall (a vertical plate standing on the bed) the concave corner has no
//! corner ghost.

use super::Source;
use crate::neighbors::Vect;
use crate::scene::Scene;

/// Where a plate ghost's face number sits in its id: id = source_id | (face + 1) << this,
/// in the top 10 bits (a simulation indexes at most 2^30 particles, so source ids,
/// index << GHOST_BITS, stay below them; the ids of walls' ghosts and periodic images are
/// unchanged by plates, and so is every result without one).
pub const PLATE_SHIFT: u32 = 54;
/// The bits of the face number (+1) in a ghost id.
pub const PLATE_FIELD: u64 = ((1u64 << 20) - 1) << PLATE_SHIFT;
/// Most plate faces in a scene (the face field's capacity).
pub const MAX_PLATE_FACES: usize = (PLATE_FIELD >> PLATE_SHIFT) as usize;

/// One plate: the box min..max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateBox<const D: usize> {
    pub min: [f64; D],
    pub max: [f64; D],
}

impl<const D: usize> PlateBox<D> {
    /// The plane of face f (axis f / 2, the max side when f is odd).
    #[inline(always)]
    fn plane(&self, f: usize) -> (usize, bool, f64) {
        let a = f / 2;
        let max_side = f % 2 == 1;
        (
            a,
            max_side,
            if max_side { self.max[a] } else { self.min[a] },
        )
    }

    /// Whether x is strictly inside the box.
    #[inline(always)]
    pub fn contains(&self, x: &Vect<D>) -> bool {
        (0..D).all(|k| x[k] > self.min[k] && x[k] < self.max[k])
    }

    /// Distance from x to the box (0 inside).
    #[inline(always)]
    fn distance2(&self, x: &Vect<D>) -> f64 {
        let mut d2 = 0.0;
        for k in 0..D {
            let e = (self.min[k] - x[k]).max(x[k] - self.max[k]).max(0.0);
            d2 += e * e;
        }
        d2
    }

    /// Whether the segment p→q touches the box (slab test).
    #[inline(always)]
    fn cut_by(&self, p: &Vect<D>, q: &Vect<D>) -> bool {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for k in 0..D {
            let (lo, hi) = (self.min[k], self.max[k]);
            let d = q[k] - p[k];
            if d == 0.0 {
                if p[k] < lo || p[k] > hi {
                    return false;
                }
            } else {
                let a = (lo - p[k]) / d;
                let b = (hi - p[k]) / d;
                t0 = t0.max(a.min(b));
                t1 = t1.min(a.max(b));
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// The visibility tests' shift of the plates (`Plates::sight`): 1e-7 support times
/// fractional parts of the plastic number's powers, so that no two components are in a
/// rational ratio a lattice could share.
fn sight_shift<const D: usize>(support: f64) -> [f64; D] {
    let r = [0.754_877_666_2, 0.569_840_290_9, 0.430_159_709_0];
    std::array::from_fn(|k| 1e-7 * support * r[k % 3])
}

/// The scene's plates.
#[derive(Debug, Clone)]
pub struct Plates<const D: usize> {
    pub boxes: Vec<PlateBox<D>>,
    pub support: f64,
    /// The visibility tests see every plate shifted by this (about 1e-7 support, along
    /// no lattice direction): see `sight`.
    pub shift: [f64; D],
}

impl<const D: usize> Default for Plates<D> {
    fn default() -> Self {
        Plates {
            boxes: Vec::new(),
            support: 0.0,
            shift: [0.0; D],
        }
    }
}

impl<const D: usize> Plates<D> {
    pub fn from_scene(scene: &Scene, support: f64) -> Plates<D> {
        Plates {
            boxes: scene
                .plate
                .iter()
                .map(|p| PlateBox {
                    min: std::array::from_fn(|k| p.min[k]),
                    max: std::array::from_fn(|k| p.max[k]),
                })
                .collect(),
            support,
            shift: sight_shift(support),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }

    /// The faces of every plate whose mirror ghost of a point at x may be seen: x on the
    /// face's outer side, closer than one support to its plane and within one support of
    /// the face along it. Calls f(face number, axis, plane).
    #[inline]
    fn mirror_faces(&self, x: &Vect<D>, mut f: impl FnMut(usize, usize, f64)) {
        let s = self.support;
        for (k, b) in self.boxes.iter().enumerate() {
            if b.distance2(x) >= s * s {
                continue;
            }
            for face in 0..2 * D {
                let (a, max_side, c) = b.plane(face);
                let d = if max_side { x[a] - c } else { c - x[a] };
                if d > 0.0
                    && d < s
                    && (0..D).all(|o| o == a || (x[o] > b.min[o] - s && x[o] < b.max[o] + s))
                {
                    f(k * 2 * D + face, a, c);
                }
            }
        }
    }

    /// Number of plate ghosts of a point at x.
    #[inline]
    pub fn ghost_count(&self, x: &Vect<D>) -> usize {
        let mut n = 0;
        self.mirror_faces(x, |_, _, _| n += 1);
        n
    }

    /// Calls f with the axis-0 coordinate of each plate ghost of x mirrored across a face
    /// normal to axis 0 (for the halo exchange).
    #[inline]
    pub fn mirrored_x(&self, x: &Vect<D>, mut f: impl FnMut(f64)) {
        self.mirror_faces(x, |_, a, c| {
            if a == 0 {
                f(2.0 * c - x[0]);
            }
        });
    }

    /// Emits the plate ghosts of source `src` (a fluid particle, its pressure and density
    /// as the walls' `ghost` closure completes them) with their ids, in a fixed order.
    #[inline]
    pub fn ghosts_of(
        &self,
        src: &Source<D>,
        id: u64,
        complete: impl Fn(&mut Source<D>),
        mut emit: impl FnMut(Source<D>, u64),
    ) {
        self.mirror_faces(&src.x, |face, a, c| {
            let mut g = *src;
            g.x[a] = 2.0 * c - g.x[a];
            g.v[a] = -g.v[a];
            g.vv[a] = -g.vv[a];
            complete(&mut g);
            emit(g, id | ((face as u64 + 1) << PLATE_SHIFT));
        });
    }

    /// The visibility tag of a packed slot (see the module's notes).
    #[inline]
    pub fn tag(&self, x: &Vect<D>, id: u64) -> u32 {
        let field = (id & PLATE_FIELD) >> PLATE_SHIFT;
        if field != 0 {
            return 1 + field as u32;
        }
        let s2 = self.support * self.support;
        self.boxes.iter().any(|b| b.distance2(x) < s2) as u32
    }

    /// Plate k as the visibility tests see it: shifted by `shift`. On a lattice many
    /// lines of sight pass exactly through a plate's corners, where a real particle
    /// beyond and the mirror images of two faces meet; whichever way rounding tipped
    /// each test, a place would be seen twice or not at all. Shifted by a tiny offset
    /// along no lattice direction, no line of sight between particles hits a corner, and
    /// every place behind a plate is seen exactly once (a symbolic perturbation). Ghosts
    /// stay mirrored about the true faces.
    #[inline(always)]
    fn sight(&self, k: usize) -> PlateBox<D> {
        let b = &self.boxes[k];
        PlateBox {
            min: std::array::from_fn(|o| b.min[o] + self.shift[o]),
            max: std::array::from_fn(|o| b.max[o] + self.shift[o]),
        }
    }

    /// Whether a point at p sees the ghost at g of face `face` (see the module's notes):
    /// p outside the face's plane, g inside it, and the segment crossing the plane
    /// within the face.
    #[inline]
    fn through_face(&self, face: usize, p: &Vect<D>, g: &Vect<D>) -> bool {
        let b = self.sight(face / (2 * D));
        let (a, max_side, c) = b.plane(face % (2 * D));
        let (dp, dg) = (p[a] - c, g[a] - c);
        let outside = if max_side {
            dp > 0.0 && dg < 0.0
        } else {
            dp < 0.0 && dg > 0.0
        };
        if !outside {
            return false;
        }
        let t = dp / (dp - dg);
        (0..D).all(|o| {
            o == a || {
                let y = p[o] + t * (g[o] - p[o]);
                y >= b.min[o] && y <= b.max[o]
            }
        })
    }

    /// Whether the segment p→q passes through a plate other than `except`.
    #[inline]
    fn cut(&self, p: &Vect<D>, q: &Vect<D>, except: usize) -> bool {
        (0..self.boxes.len()).any(|k| k != except && self.sight(k).cut_by(p, q))
    }

    /// Whether the slots at a and b (tags ta, tb, both non-zero) interact.
    #[inline]
    pub fn visible(&self, a: &Vect<D>, ta: u32, b: &Vect<D>, tb: u32) -> bool {
        match (ta >= 2, tb >= 2) {
            // two ghosts: neither is a fluid particle
            (true, true) => false,
            (true, false) => {
                let f = (ta - 2) as usize;
                self.through_face(f, b, a) && !self.cut(b, a, f / (2 * D))
            }
            (false, true) => {
                let f = (tb - 2) as usize;
                self.through_face(f, a, b) && !self.cut(a, b, f / (2 * D))
            }
            (false, false) => !self.cut(a, b, usize::MAX),
        }
    }

    /// Puts a particle that ended a step inside a plate back out, reflected across the
    /// face it came through (the one whose outer side holds `x_old`, the step's start; the
    /// nearest face if none does), with its normal velocity reversed. Returns whether it
    /// moved.
    #[inline]
    pub fn push_out(&self, x: &mut Vect<D>, v: &mut Vect<D>, x_old: &Vect<D>) -> bool {
        let Some(b) = self.boxes.iter().find(|b| b.contains(x)) else {
            return false;
        };
        let mut best = (f64::INFINITY, 0usize, 0.0f64);
        for face in 0..2 * D {
            let (a, max_side, c) = b.plane(face);
            let came = if max_side {
                x_old[a] >= c
            } else {
                x_old[a] <= c
            };
            let depth = (x[a] - c).abs() - if came { f64::INFINITY } else { 0.0 };
            if depth < best.0 {
                best = (depth, a, c);
            }
        }
        let (_, a, c) = best;
        x[a] = 2.0 * c - x[a];
        v[a] = -v[a];
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plates() -> Plates<2> {
        Plates {
            boxes: vec![PlateBox {
                min: [1.0, 0.0],
                max: [2.0, 0.1],
            }],
            support: 0.3,
            shift: sight_shift(0.3),
        }
    }

    fn v(x: f64, y: f64) -> Vect<2> {
        Vect::<2>::new(x, y)
    }

    #[test]
    fn fluid_does_not_see_across_a_plate() {
        let p = plates();
        assert!(!p.visible(&v(1.5, 0.15), 1, &v(1.5, -0.05), 1));
        assert!(p.visible(&v(1.5, 0.15), 1, &v(1.6, 0.2), 1));
        // around the corner, the line of sight clear of the plate
        assert!(p.visible(&v(2.05, 0.15), 1, &v(2.1, 0.05), 1));
        // exactly through the corner: one of the real particle beyond it and the two
        // faces' ghosts at the same place
        let (a, b) = (v(2.05, 0.15), v(1.95, 0.05));
        let seen = [1, 2 + 3, 2 + 1].map(|t| p.visible(&a, 1, &b, t) as u32);
        assert_eq!(seen.iter().sum::<u32>(), 1, "{seen:?}");
        let (a, b) = (v(2.05, 0.05), v(1.95, 0.15));
        let seen = [1, 2 + 3, 2 + 1].map(|t| p.visible(&a, 1, &b, t) as u32);
        assert_eq!(seen.iter().sum::<u32>(), 1, "{seen:?}");
    }

    #[test]
    fn a_face_ghost_is_seen_through_its_face_only() {
        let p = plates();
        let top = 2 + 3; // plate 0, axis 1, max side
        let right = 2 + 1; // axis 0, max side
        // a ghost of the top face below it, seen from above
        assert!(p.visible(&v(1.5, 0.15), 1, &v(1.55, 0.02), top));
        assert!(p.visible(&v(1.55, 0.02), top, &v(1.5, 0.15), 1));
        // not from below
        assert!(!p.visible(&v(1.5, -0.05), 1, &v(1.55, 0.02), top));
        // from the corner region, the point behind the corner belongs to one face only
        let (c, g) = (v(2.03, 0.13), v(1.97, 0.07));
        assert!(p.visible(&c, 1, &g, top) != p.visible(&c, 1, &g, right));
        // two ghosts never interact
        assert!(!p.visible(&v(1.5, 0.05), top, &v(1.5, 0.06), top));
    }

    #[test]
    fn ghosts_mirror_the_faces_a_point_faces() {
        let p = plates();
        let src = Source {
            x: v(1.98, 0.15),
            v: v(0.1, -0.2),
            vol: 1.0,
            p: 0.0,
            rho: 1.0,
            vv: v(0.1, -0.2),
        };
        let mut out = Vec::new();
        p.ghosts_of(&src, 64 << 20, |_| {}, |g, id| out.push((g, id)));
        // above the top face only (it is not outside the right face)
        assert_eq!(out.len(), 1);
        let (g, id) = out[0];
        assert!((g.x[1] - 0.05).abs() < 1e-15 && g.v[1] == 0.2 && g.v[0] == 0.1);
        assert_eq!(p.tag(&g.x, id), 2 + 3);
        assert_eq!(p.tag(&src.x, 64 << 20), 1);
        assert_eq!(p.tag(&v(5.0, 0.15), 64 << 20), 0);
        let (mut x, mut u) = (v(1.5, 0.09), v(0.0, -1.0));
        assert!(p.push_out(&mut x, &mut u, &v(1.5, 0.11)));
        assert!((x[1] - 0.11).abs() < 1e-12 && u[1] == 1.0);
    }
}
