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

    /// What the segment p→q meets of the box shifted by `off`: nothing, the face it
    /// enters through, or (p inside) the box itself. Touching counts as nothing.
    #[inline(always)]
    fn sight(&self, p: &Vect<D>, q: &Vect<D>, off: &Vect<D>) -> Sight {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut face = None;
        for k in 0..D {
            let (lo, hi) = (self.min[k] + off[k], self.max[k] + off[k]);
            let d = q[k] - p[k];
            if d == 0.0 {
                if p[k] <= lo || p[k] >= hi {
                    return Sight::Clear;
                }
            } else {
                let a = (lo - p[k]) / d;
                let b = (hi - p[k]) / d;
                // entering through the min face when moving up the axis
                let (tn, tf, f) = if a < b {
                    (a, b, 2 * k)
                } else {
                    (b, a, 2 * k + 1)
                };
                if tn > t0 {
                    t0 = tn;
                    face = Some(f);
                }
                t1 = t1.min(tf);
                if t0 >= t1 {
                    return Sight::Clear;
                }
            }
        }
        face.map_or(Sight::Inside, Sight::Face)
    }
}

/// What a line of sight meets of a plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Sight {
    Clear,
    /// enters through this face (axis · 2 + max side)
    Face(usize),
    /// starts inside
    Inside,
}

/// C1 step from 0 at x = −1 to 1 at x = 1, with S(−x) = 1 − S(x).
#[inline(always)]
fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(-1.0, 1.0);
    0.5 + x * (0.75 - 0.25 * x * x)
}

/// The scene's plates.
#[derive(Debug, Clone)]
pub struct Plates<const D: usize> {
    pub boxes: Vec<PlateBox<D>>,
    pub support: f64,
    /// Half the width of the band around a line of sight through a plate's corner over
    /// which what is seen passes smoothly from one side to the other (0.1 dx): see
    /// `weight`.
    pub band: f64,
}

impl<const D: usize> Default for Plates<D> {
    fn default() -> Self {
        Plates {
            boxes: Vec::new(),
            support: 0.0,
            band: 0.0,
        }
    }
}

impl<const D: usize> Plates<D> {
    pub fn from_scene(scene: &Scene, support: f64) -> Plates<D> {
        let band = 0.1 * scene.numerics.dx;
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
            band,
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

    /// What is seen along p→q of plate k, smoothed across its corners: (weight, what)
    /// pairs whose weights sum to 1. On a lattice many lines of sight pass through a
    /// plate's corners, where a real particle beyond and the mirror images of two faces
    /// meet, and the particles' motion sweeps lines of sight across corners all the time:
    /// a hard cut would switch neighbours on and off (a force of the order of g on the
    /// particles at a corner, measured). Within `band` of a corner the outcome is blended
    /// between the two sides with a C1 step of the corner's distance from the line, in the
    /// spirit of the "transparency" smoothing of Organ et al. (1996).
    #[inline]
    fn seen(&self, k: usize, p: &Vect<D>, q: &Vect<D>) -> [(f64, Sight); 2] {
        let b = &self.boxes[k];
        let zero = Vect::<D>::zeros();
        let d = q - p;
        let l2 = d.norm_squared();
        // the corner nearest the line, between p and q (2D: the four corners)
        let mut near: Option<(f64, Vect<D>)> = None;
        if D == 2 && l2 > 0.0 {
            let n = Vect::<D>::from_fn(|k, _| if k == 0 { -d[1] } else { d[0] }) / l2.sqrt();
            for c in 0..4 {
                let corner = Vect::<D>::from_fn(|k, _| {
                    if c & (1 << k) != 0 {
                        b.max[k]
                    } else {
                        b.min[k]
                    }
                });
                let t = (corner - p).dot(&d) / l2;
                let dist = (corner - p).dot(&n);
                if t > 0.0
                    && t < 1.0
                    && dist.abs() < self.band
                    && near.is_none_or(|(e, _)| dist.abs() < e.abs())
                {
                    near = Some((dist, n));
                }
            }
        }
        match near {
            None => [(1.0, b.sight(p, q, &zero)), (0.0, Sight::Clear)],
            Some((dist, n)) => {
                // the box moved by ±band across the line puts the corner clearly on
                // one side or the other
                let plus = b.sight(p, q, &(n * self.band));
                let minus = b.sight(p, q, &(n * -self.band));
                let w = smoothstep(dist / self.band);
                [(w, plus), (1.0 - w, minus)]
            }
        }
    }

    /// The weight (0..1) with which a point at p sees what is at q: a real particle
    /// (`face` None) or a ghost of that face (plate · 2D + face); the product over the
    /// plates of the weight each lets through.
    #[inline]
    fn weight_of(&self, p: &Vect<D>, q: &Vect<D>, face: Option<usize>) -> f64 {
        let mut w = 1.0;
        for k in 0..self.boxes.len() {
            let want = match face {
                Some(f) if f / (2 * D) == k => Sight::Face(f % (2 * D)),
                _ => Sight::Clear,
            };
            let seen = self.seen(k, p, q);
            let wk: f64 = seen
                .iter()
                .filter(|(_, s)| *s == want)
                .map(|(w, _)| w)
                .sum();
            if wk == 0.0 {
                return 0.0;
            }
            w *= wk;
        }
        w
    }

    /// The weight (0..1) of the pair of slots at a and b (tags ta, tb, both non-zero):
    /// 0 when a plate cuts it, or when both are ghosts.
    #[inline]
    pub fn weight(&self, a: &Vect<D>, ta: u32, b: &Vect<D>, tb: u32) -> f64 {
        match (ta >= 2, tb >= 2) {
            (true, true) => 0.0,
            (true, false) => self.weight_of(b, a, Some((ta - 2) as usize)),
            (false, true) => self.weight_of(a, b, Some((tb - 2) as usize)),
            (false, false) => self.weight_of(a, b, None),
        }
    }

    /// Whether the pair of slots at a and b is seen at all (`weight` > 0).
    #[inline]
    pub fn visible(&self, a: &Vect<D>, ta: u32, b: &Vect<D>, tb: u32) -> bool {
        self.weight(a, ta, b, tb) > 0.0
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
            band: 0.002,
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
        // faces' ghosts at the same place share it, and the shares sum to 1 as the line
        // sweeps across the corner
        for dy in [-0.003, -0.001, -0.0003, 0.0, 0.0004, 0.0015, 0.003] {
            for (a, b) in [
                (v(2.05, 0.15), v(1.95, 0.05 + dy)),
                (v(2.05, 0.05), v(1.95, 0.15 + dy)),
            ] {
                let seen = [1, 2 + 3, 2 + 2, 2 + 1].map(|t| p.weight(&a, 1, &b, t));
                let sum: f64 = seen.iter().sum();
                assert!((sum - 1.0).abs() < 1e-12, "{seen:?}");
            }
        }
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
        // from the corner region, the point behind the corner is shared by the two faces
        let (c, g) = (v(2.03, 0.13), v(1.97, 0.07));
        let (wt, wr) = (p.weight(&c, 1, &g, top), p.weight(&c, 1, &g, right));
        assert!(
            (wt + wr - 1.0).abs() < 1e-12 && (wt - 0.5).abs() < 1e-12,
            "{wt} {wr}"
        );
        // off the corner's band, one face only
        let g = v(1.97, 0.08);
        assert!(p.weight(&c, 1, &g, top) == 1.0 && p.weight(&c, 1, &g, right) == 0.0);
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
