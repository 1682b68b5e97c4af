//! Thin rigid plates in the flow: fixed ghost nodes behind each face, and a visibility cut.
//!
//! A plate is an axis-aligned box, as thin as one particle spacing. What makes a thin
//! plate work is a **visibility criterion**, as in meshless methods for cracks (Belytschko,
//! Lu & Gu 1994, Int. J. Numer. Meth. Eng. 37, 229–256; Organ, Fleming, Terry & Belytschko
//! 1996, Comput. Mech. 18, 225–235): two fluid points do not interact when the segment
//! between them passes *across* a plate, in through one face and out through the
//! opposite one. So fluid above the plate never sees fluid below it (no pressure leaks
//! through, whatever the thickness). A segment that only cuts a corner (in through a face,
//! out through the next) is not cut: around a plate's end, fluid sees fluid as it does
//! around the corner of a solid body with fixed ghost nodes, where no visibility test is
//! made at all.
//!
//! What a particle sees inside and behind a plate is a lattice of **fixed ghost nodes**
//! (Marrone, Antuono, Colagrossi, Colicchio, Le Touzé & Graziani 2011, Comput. Methods
//! Appl. Mech. Engrg. 200, 1526–1542): each face has its own nodes, on the lattice of
//! spacing dx aligned with the plate's corner, on the face's inner side and within one
//! support of the face. A node's state is read at its mirror point across the face's plane
//! (Shepard-interpolated over the fluid the mirror point sees), with the normal velocity
//! reversed (slip) and, with `ghost_pressure = "hydrostatic"`, the pressure of each fluid
//! neighbour carried to the node's depth, p_j + ρ_j g·(x_node − x_j), as in the wall
//! particles of Adami, Hu & Adams (2012, J. Comput. Phys. 231, 7057–7075): a still tank
//! then gives every node its hydrostatic pressure exactly. A point sees a node inside the
//! plate always, and one beyond it when the segment to it passes across the plate, in
//! both cases a node of the face the segment enters through (the faces' nodes share one
//! lattice and differ only in the state they read). Seen from a point, every lattice site
//! around and inside a plate is then covered exactly once (`every_site_is_seen_once`).
//!
//! Both cuts are smoothed over `band` (0.4 dx): the crossing by the distances of the
//! plate's corners from the line of sight, the face a node is read from by the distance of
//! the entry point from the face's end. A particle moving past a corner sees its
//! neighbours and the nodes fade in and out, never switch. (What this replaced, measured
//! on tests/data/plate_still_tank.toml, docs/VALIDATION.md "Plates": a cut of every
//! segment through a plate, corners included, with a nearest-corner blend 0.1 dx wide,
//! stirred the still tank at the plate's ends to 0.25 m/s in 2 s; ghosts mirrored from
//! the moving particles, this module's first design, blew up.)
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
pub use super::plate_box::PlateBox;
use super::plate_box::{Sight, smoothstep};
use crate::neighbors::Vect;
use crate::scene::Scene;

/// Where a plate ghost's face number sits in its id: id = source_id | (face + 1) << this,
/// in the top 10 bits (a simulation indexes at most 2^30 particles, so source ids,
/// index << GHOST_BITS, stay below them; the ids of walls' ghosts and periodic images are
/// unchanged by plates, and so is every result without one).
pub const PLATE_SHIFT: u32 = 54;
/// Half the width of the corner blends, in particle spacings (at most 1/2: a plate is at
/// least dx thick, and the blends at the two ends of its end face must not overlap).
/// Measured on the still tank with a plate (docs/VALIDATION.md "Plates"): its largest
/// speed in the first 2 s is 0.074 m/s with 0.15, 0.022 with 0.4 and 0.023 with 0.5.
pub const BAND: f64 = 0.4;
/// The bits of the face number (+1) in a ghost id.
pub const PLATE_FIELD: u64 = ((1u64 << 20) - 1) << PLATE_SHIFT;
/// Most plate faces in a scene (the face field's capacity).
pub const MAX_PLATE_FACES: usize = (PLATE_FIELD >> PLATE_SHIFT) as usize;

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

/// The scene's plates.
#[derive(Debug, Clone)]
pub struct Plates<const D: usize> {
    pub boxes: Vec<PlateBox<D>>,
    pub support: f64,
    /// Half the width of the band over which what is seen passes smoothly from one side
    /// of a plate's corner to the other (`BAND` dx): see `weight_of`.
    pub band: f64,
    /// the faces' fixed ghost nodes (`nodes`)
    nodes: Vec<PlateNode<D>>,
    /// per plate, None for a slip plate, or the surface velocity of a no-slip one (its
    /// nodes then give the laminar viscosity 2 U − u, `node_viscous_velocity`)
    pub no_slip: Vec<Option<Vect<D>>>,
}

impl<const D: usize> Default for Plates<D> {
    fn default() -> Self {
        Plates {
            boxes: Vec::new(),
            support: 0.0,
            band: 0.0,
            nodes: Vec::new(),
            no_slip: Vec::new(),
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
        let mut p = Self::new(boxes, support, dx);
        p.no_slip = scene
            .plate
            .iter()
            .map(|q| {
                q.no_slip().then(|| {
                    q.velocity
                        .as_ref()
                        .map_or(Vect::zeros(), |u| Vect::from_fn(|k, _| u[k]))
                })
            })
            .collect();
        p
    }

    /// The plates `boxes` for a kernel support and a particle spacing dx: the corner band
    /// `BAND` dx, the nodes on the lattice of spacing dx.
    pub fn new(boxes: Vec<PlateBox<D>>, support: f64, dx: f64) -> Plates<D> {
        let mut p = Plates {
            boxes,
            support,
            band: BAND * dx,
            nodes: Vec::new(),
            no_slip: Vec::new(),
        };
        p.no_slip = vec![None; p.boxes.len()];
        p.nodes = p.lattice_nodes(dx);
        p
    }

    /// Whether any plate is no-slip.
    pub fn any_no_slip(&self) -> bool {
        self.no_slip.iter().any(Option::is_some)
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

    /// The weight (0..1) with which a point at p sees what is at q: a real particle
    /// (`face` None) or a node of that face (plate · 2D + face); the product over the
    /// plates of the weight each lets through.
    ///
    /// A plate lets a real particle through with 1 − C, C its `crossing` of the segment;
    /// a node of the face the segment enters through is seen with 1 inside the plate and
    /// C beyond it, its share passed to the face across the corner by 1 − S(a / band) when
    /// the entry point is a < band from it (S the C1 step of `smoothstep`), and only
    /// where that face has a node too (q behind it).
    #[inline]
    fn weight_of(&self, p: &Vect<D>, q: &Vect<D>, face: Option<usize>) -> f64 {
        let mut w = 1.0;
        for (k, b) in self.boxes.iter().enumerate() {
            let wk = if D == 2 {
                match face {
                    Some(g) if g / (2 * D) == k => {
                        // the two faces' shares, between those that have a node at q
                        // (q behind them; the face entered always has)
                        let g = g % (2 * D);
                        // a node inside the plate is always seen; one beyond it, through
                        // the plate only
                        let o = if b.contains(q) {
                            1.0
                        } else {
                            b.crossing(p, q, self.band)
                        };
                        if o == 0.0 {
                            return 0.0;
                        }
                        let (f, end, across) = b.entry(p, q);
                        let e = smoothstep(end / self.band);
                        let behind = |f: usize| {
                            let (a, max_side, c) = b.plane(f);
                            if max_side { q[a] < c } else { q[a] > c }
                        };
                        let (ef, ea) = if behind(across) {
                            (e, 1.0 - e)
                        } else {
                            (1.0, 0.0)
                        };
                        o * if g == f {
                            ef
                        } else if g == across {
                            ea
                        } else {
                            0.0
                        }
                    }
                    _ => 1.0 - b.crossing(p, q, self.band),
                }
            } else {
                let want = match face {
                    Some(f) if f / (2 * D) == k => Sight::Face(f % (2 * D)),
                    _ => Sight::Clear,
                };
                (b.sight(p, q, &Vect::<D>::zeros()) == want) as u32 as f64
            };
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
    /// face it came through (the face where the segment from `x_old`, the step's start,
    /// enters the plate; else the one whose outer side holds `x_old`; the nearest face if
    /// none does), with its normal velocity reversed. Returns whether it moved.
    #[inline]
    pub fn push_out(&self, x: &mut Vect<D>, v: &mut Vect<D>, x_old: &Vect<D>) -> bool {
        let Some(b) = self.boxes.iter().find(|b| b.contains(x)) else {
            return false;
        };
        // from beyond a corner (outside two faces) the entry face, not the first of them
        if let Some((_, Some(f))) = b.clip(x_old, x, &Vect::<D>::zeros()) {
            let (a, _, c) = b.plane(f);
            x[a] = 2.0 * c - x[a];
            v[a] = -v[a];
            return true;
        }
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
        assert!((p.band - 0.008).abs() < 1e-15);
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
        // cutting a corner is not crossing: fluid sees fluid around the plate's end
        assert_eq!(p.weight(&v(2.05, 0.05), 1, &v(1.95, 0.15), 1), 1.0);
        assert_eq!(p.weight(&v(1.98, 0.12), 1, &v(2.03, 0.07), 1), 1.0);
        // across the plate's end face, left to right, is a crossing (a plate shorter
        // than the support)
        let short = Plates::new(
            vec![PlateBox {
                min: [1.0, 0.0],
                max: [1.04, 0.1],
            }],
            0.3,
            0.02,
        );
        assert!(!short.visible(&v(0.95, 0.05), 1, &v(1.1, 0.05), 1));
        // from above, the line through (2 + e, 0) beside the bottom right corner: across
        // the plate (out through the bottom) for e < 0, a corner cut (out through the end)
        // for e > 0, and a smooth passage between over the band
        let seen = |e: f64| {
            let a = v(1.98, 0.15);
            let q = v(1.98 + (0.02 + e) * 0.2 / 0.15, -0.05);
            p.weight(&a, 1, &q, 1)
        };
        assert_eq!(seen(-0.02), 0.0);
        assert_eq!(seen(0.02), 1.0);
        assert!((seen(0.0) - 0.5).abs() < 1e-12, "{}", seen(0.0));
        let mut last = 0.0;
        for k in -20..=20 {
            let w = seen(0.001 * k as f64);
            assert!(w >= last, "{k}: {w} < {last}");
            last = w;
        }
    }

    /// A line of sight sliding off a plate's end never jumps: steep pairs beside the end
    /// face of a plate one dx thick, whose two end corners pass the line within the band
    /// of each other (the crossing once fell from about 0.5 to 0 where the line left the
    /// plate's silhouette: an impulse on the pair, proportional to the pressure, each time
    /// it happened, and particle-scale noise at the plate's ends in still water).
    #[test]
    fn a_line_of_sight_leaving_the_plate_fades_out() {
        let dx = 0.02;
        let p = Plates::new(
            vec![PlateBox {
                min: [1.0, 0.0],
                max: [2.0, dx],
            }],
            0.3,
            dx,
        );
        for tilt in [0.0, 0.002, -0.003, 0.006] {
            let seen = |e: f64| p.weight(&v(1.0 + e, 0.05), 1, &v(1.0 + e + tilt, -0.03), 1);
            assert_eq!(seen(-0.03), 1.0);
            assert_eq!(seen(0.03), 0.0);
            let step = 1e-5;
            let mut last = seen(-0.03);
            for k in 1..=6000 {
                let w = seen(-0.03 + step * k as f64);
                assert!(
                    (w - last).abs() < 0.01,
                    "tilt {tilt}, e = {}: {last} -> {w}",
                    step * k as f64 - 0.03
                );
                last = w;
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
        let g = v(1.95, 0.08);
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
        // from beyond the top-left corner (outside the left and the top face) through the
        // top face: back across the top (it went across the left face, the first of the
        // two, until 2026-12-24)
        let (mut x, mut u) = (v(1.02, 0.095), v(1.0, -0.6));
        assert!(p.push_out(&mut x, &mut u, &v(0.995, 0.11)));
        assert!((x[0] - 1.02).abs() < 1e-12 && (x[1] - 0.105).abs() < 1e-12);
        assert!(u[0] == 1.0 && u[1] == 0.6);
    }
}

#[cfg(test)]
mod coverage {
    use super::*;

    /// Seen from any point near a plate (on the particles' lattice or off it), every
    /// lattice site within the support is covered exactly once: by the fluid particle
    /// there (outside the plate) and the nodes there together. Sites within `band` of the
    /// support's edge are left out (there the face across a corner may have no node).
    #[test]
    fn every_site_is_seen_once() {
        let dx = 0.01;
        let b = PlateBox {
            min: [0.3, 0.14],
            max: [0.55, 0.15],
        };
        let p = Plates::new(vec![b], 0.03, dx);
        let mut checked = 0;
        for (ox, oy) in [
            (0.0, 0.0),
            (0.0013, -0.0021),
            (-0.0031, 0.0017),
            (0.0042, 0.0044),
        ] {
            for i in 25..34 {
                for j in 10..20 {
                    let x = Vect::<2>::new((i as f64 + 0.5) * dx + ox, (j as f64 + 0.5) * dx + oy);
                    if b.contains(&x) || b.distance2(&x) < (0.2 * dx) * (0.2 * dx) {
                        continue;
                    }
                    for si in 20..40 {
                        for sj in 5..25 {
                            let q = Vect::<2>::new((si as f64 + 0.5) * dx, (sj as f64 + 0.5) * dx);
                            let r = (q - x).norm();
                            if r >= 0.03 - p.band || r < 1e-9 {
                                continue;
                            }
                            let mut c = if b.contains(&q) {
                                0.0
                            } else {
                                p.weight(&x, 1, &q, 1)
                            };
                            for (n, g) in p.nodes().iter().enumerate() {
                                if (g.x - q).norm() < 1e-9 {
                                    c += p.weight(&x, 1, &q, p.tag(&g.x, p.node_id(n)));
                                }
                            }
                            assert!((c - 1.0).abs() < 1e-12, "from {x:?}, site {q:?}: {c}");
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert!(checked > 5000, "{checked}");
    }
}
