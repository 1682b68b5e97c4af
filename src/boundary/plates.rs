//! Thin rigid plates in the flow: fixed ghost nodes behind each face, and a visibility cut.
//!
//! A plate is an axis-aligned box, as thin as one particle spacing. What makes a thin
//! plate work is the **visibility criterion** of meshless methods for cracks and
//! non-convex bodies (Belytschko, Lu & Gu 1994, Int. J. Numer. Meth. Eng. 37, 229–256;
//! Organ, Fleming, Terry & Belytschko 1996, Comput. Mech. 18, 225–235): two points
//! interact only when the segment between them does not pass through a plate. So fluid
//! above the plate never sees fluid below it (no pressure leaks through, whatever the
//! thickness).
//!
//! What a particle sees behind a face is a lattice of **fixed ghost nodes** (Marrone,
//! Antuono, Colagrossi, Colicchio, Le Touzé & Graziani 2011, Comput. Methods Appl. Mech.
//! Engrg. 200, 1526–1542): each face has its own nodes, on the lattice of spacing dx
//! aligned with the plate's corner, on the face's inner side and within one support of
//! the face. A node's state is read at its mirror point across the face's plane
//! (Shepard-interpolated over the fluid the mirror point sees), with the normal velocity
//! reversed (slip) and, with `ghost_pressure = "hydrostatic"`, the pressure of each fluid
//! neighbour carried to the node's depth, p_j + ρ_j g·(x_node − x_j), as in the wall
//! particles of Adami, Hu & Adams (2012, J. Comput. Phys. 231, 7057–7075): a still tank
//! then gives every node its hydrostatic pressure exactly. A face's node is seen only
//! *through that face*: a point sees node g of face f when the segment to g enters the
//! plate through f. Seen from a point, every place behind the plate is then covered once,
//! by a node of the face the line of sight enters, including around a plate's convex
//! corners, where the faces' nodes sit on the same lattice (they differ only in the state
//! they read), so a line of sight sweeping across a corner changes which face's values a
//! node carries, not where particles are. (Ghosts mirrored from the moving particles, this
//! module's first design, gave two disordered mirror worlds that did not mesh along the
//! line through a corner: a still tank drifted at the plate's ends.)
//!
//! Pairs need the test only when both points are within one support of a plate (a
//! segment shorter than the support that crosses a plate has both ends that close): each
//! packed slot carries a tag (0: far from every plate; 1: a point near one; 2 + face: a
//! node of that face, numbered plate · 2D + face), and the pair loops test the pairs
//! whose two tags are non-zero.
//!
//! What this leaves out: a node is not mirrored across a tank wall, so where a plate meets
//! a wall (a vertical plate standing on the bed) the concave corner reads what the wall's
//! ghosts give it.

use super::GHOST_BITS;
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

/// A fixed ghost node of a plate face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateNode<const D: usize> {
    pub x: Vect<D>,
    /// where its state is read: x mirrored across the face's plane
    pub mirror: Vect<D>,
    /// the face: plate · 2D + face (axis · 2 + max side)
    pub face: usize,
    /// the face's normal axis
    pub axis: usize,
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
    /// the faces' fixed ghost nodes (`nodes`)
    nodes: Vec<PlateNode<D>>,
}

impl<const D: usize> Default for Plates<D> {
    fn default() -> Self {
        Plates {
            boxes: Vec::new(),
            support: 0.0,
            band: 0.0,
            nodes: Vec::new(),
        }
    }
}

impl<const D: usize> Plates<D> {
    pub fn from_scene(scene: &Scene, support: f64) -> Plates<D> {
        let dx = scene.numerics.dx;
        let boxes = scene
            .plate
            .iter()
            .map(|p| PlateBox {
                min: std::array::from_fn(|k| p.min[k]),
                max: std::array::from_fn(|k| p.max[k]),
            })
            .collect();
        Self::new(boxes, support, dx)
    }

    /// The plates `boxes` for a kernel support and a particle spacing dx: the corner band
    /// 0.1 dx, the nodes on the lattice of spacing dx.
    pub fn new(boxes: Vec<PlateBox<D>>, support: f64, dx: f64) -> Plates<D> {
        let mut p = Plates {
            boxes,
            support,
            band: 0.1 * dx,
            nodes: Vec::new(),
        };
        p.nodes = p.lattice_nodes(dx);
        p
    }

    /// The nodes of every face (see the module's notes): the points of the lattice
    /// min + (i + 1/2) dx on the face's inner side and closer than one support to it.
    fn lattice_nodes(&self, dx: f64) -> Vec<PlateNode<D>> {
        let s = self.support;
        let reach = (s / dx).ceil() as i64 + 1;
        let mut nodes = Vec::new();
        for (k, b) in self.boxes.iter().enumerate() {
            let count: [i64; D] =
                std::array::from_fn(|a| ((b.max[a] - b.min[a]) / dx).ceil() as i64 + 2 * reach);
            let total: i64 = count.iter().product();
            for face in 0..2 * D {
                let (a, max_side, c) = b.plane(face);
                for lin in 0..total {
                    let mut rem = lin;
                    let mut x = Vect::<D>::zeros();
                    for o in (0..D).rev() {
                        let i = rem % count[o] - reach;
                        rem /= count[o];
                        x[o] = b.min[o] + (i as f64 + 0.5) * dx;
                    }
                    let behind = if max_side { x[a] < c } else { x[a] > c };
                    // distance to the face (the rectangle of the box in the plane)
                    let mut d2 = (x[a] - c) * (x[a] - c);
                    for o in (0..D).filter(|&o| o != a) {
                        let e = (b.min[o] - x[o]).max(x[o] - b.max[o]).max(0.0);
                        d2 += e * e;
                    }
                    if behind && d2 < s * s {
                        let mut mirror = x;
                        mirror[a] = 2.0 * c - x[a];
                        nodes.push(PlateNode {
                            x,
                            mirror,
                            face: k * 2 * D + face,
                            axis: a,
                        });
                    }
                }
            }
        }
        nodes
    }

    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }

    /// The fixed ghost nodes of every plate face, in a fixed order (plate, face, lattice).
    pub fn nodes(&self) -> &[PlateNode<D>] {
        &self.nodes
    }

    /// The id of node n: its index above the ghost bits, its face (+1) in the face field.
    #[inline]
    pub fn node_id(&self, n: usize) -> u64 {
        ((n as u64) << GHOST_BITS) | ((self.nodes[n].face as u64 + 1) << PLATE_SHIFT)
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
        let boxes = vec![PlateBox {
            min: [1.0, 0.0],
            max: [2.0, 0.1],
        }];
        let p = Plates::new(boxes, 0.3, 0.02);
        assert!((p.band - 0.002).abs() < 1e-15);
        p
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
    fn nodes_lie_behind_each_face_on_one_lattice() {
        let p = plates();
        let b = p.boxes[0];
        let mut per_face = [0usize; 4];
        for (n, g) in p.nodes().iter().enumerate() {
            let (a, max_side, c) = b.plane(g.face);
            assert_eq!(a, g.axis);
            // behind the face, mirrored across its plane, within one support of it
            assert!(if max_side { g.x[a] < c } else { g.x[a] > c });
            assert!((g.mirror[a] + g.x[a] - 2.0 * c).abs() < 1e-12);
            assert!((g.x[a] - c).abs() < p.support);
            // on the lattice min + (i + 1/2) dx
            for k in 0..2 {
                let i = (g.x[k] - b.min[k]) / 0.02 - 0.5;
                assert!((i - i.round()).abs() < 1e-9, "{:?}", g.x);
            }
            assert_eq!(p.tag(&g.x, p.node_id(n)), 2 + g.face as u32);
            per_face[g.face] += 1;
        }
        // the top face: 15 rows below it, 50 nodes under the face and up to 15 beyond
        // each end (fewer in the rows far from the face: the support's round ends)
        assert!(
            per_face[3] > 15 * 50 && per_face[3] < 15 * 80,
            "{per_face:?}"
        );
        assert_eq!(per_face[3], per_face[2]);
        assert_eq!(per_face[0], per_face[1]);
        // the faces share the lattice: the top face's node beyond the right end is also
        // one of the right face's
        let at = |f: usize, x: Vect<2>| {
            p.nodes()
                .iter()
                .any(|g| g.face == f && (g.x - x).norm() < 1e-12)
        };
        assert!(at(3, v(2.01, 0.09)) && at(1, v(1.99, 0.09)) && !at(1, v(2.01, 0.09)));
        assert_eq!(p.tag(&v(1.5, 0.15), 64 << 20), 1);
        assert_eq!(p.tag(&v(5.0, 0.15), 64 << 20), 0);
        let (mut x, mut u) = (v(1.5, 0.09), v(0.0, -1.0));
        assert!(p.push_out(&mut x, &mut u, &v(1.5, 0.11)));
        assert!((x[1] - 0.11).abs() < 1e-12 && u[1] == 1.0);
    }
}
