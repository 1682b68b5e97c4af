//! A plate's box: its faces, and what a segment between two points meets of it (the
//! clip, the face it enters through, the smoothed crossing of its corners). The geometry
//! `Plates` (plates.rs) builds its visibility cut, its nodes and its reflection guard on.

use crate::neighbors::Vect;

/// One plate: the box min..max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateBox<const D: usize> {
    pub min: [f64; D],
    pub max: [f64; D],
}

impl<const D: usize> PlateBox<D> {
    /// The plane of face f (axis f / 2, the max side when f is odd).
    #[inline(always)]
    pub(super) fn plane(&self, f: usize) -> (usize, bool, f64) {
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

    /// Squared distance from x to the box (0 inside).
    #[inline(always)]
    pub(crate) fn distance2(&self, x: &Vect<D>) -> f64 {
        let mut d2 = 0.0;
        for k in 0..D {
            let e = (self.min[k] - x[k]).max(x[k] - self.max[k]).max(0.0);
            d2 += e * e;
        }
        d2
    }

    /// The segment p→q clipped by the box shifted by `off`: None when it misses (touching
    /// counts as a miss), else the parameter t0 in [0, 1) where it enters and the face it
    /// enters through (axis · 2 + max side; None when p is inside).
    #[inline(always)]
    pub(super) fn clip(
        &self,
        p: &Vect<D>,
        q: &Vect<D>,
        off: &Vect<D>,
    ) -> Option<(f64, Option<usize>)> {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut face = None;
        for k in 0..D {
            let (lo, hi) = (self.min[k] + off[k], self.max[k] + off[k]);
            let d = q[k] - p[k];
            if d == 0.0 {
                if p[k] <= lo || p[k] >= hi {
                    return None;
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
                    return None;
                }
            }
        }
        Some((t0, face))
    }

    /// What the segment p→q meets of the box shifted by `off`: nothing, the face it
    /// enters through, or (p inside) the box itself. Touching counts as nothing.
    #[inline(always)]
    pub(super) fn sight(&self, p: &Vect<D>, q: &Vect<D>, off: &Vect<D>) -> Sight {
        match self.clip(p, q, off) {
            None => Sight::Clear,
            Some((_, face)) => face.map_or(Sight::Inside, Sight::Face),
        }
    }

    /// Where the segment p→q (2D) enters the box: the face (axis · 2 + max side), the
    /// distance of the entry point from that face's nearer end, and the face across that
    /// end. On a miss, the same for the box's point nearest the segment; with p inside,
    /// p's nearest face. Continuous in p and q except where the face changes, at a
    /// corner, where the distance is 0.
    pub(super) fn entry(&self, p: &Vect<D>, q: &Vect<D>) -> (usize, f64, usize) {
        let d = q - p;
        let (f, at) = if let Some((t0, face)) = self.clip(p, q, &Vect::<D>::zeros()) {
            match face {
                Some(f) => (f, p + d * t0),
                None => {
                    // p inside: its nearest face
                    let gap = |f: usize| {
                        let (a, _, c) = self.plane(f);
                        (p[a] - c).abs()
                    };
                    let f = (0..2 * D)
                        .min_by(|&a, &b| gap(a).total_cmp(&gap(b)))
                        .unwrap_or(0);
                    (f, *p)
                }
            }
        } else {
            // a miss: the closest approach is at an end of the segment or at a corner
            let mut best = (self.distance2(p), self.nearest(p));
            let dq = self.distance2(q);
            if dq < best.0 {
                best = (dq, self.nearest(q));
            }
            let l2 = d.norm_squared();
            if l2 > 0.0 {
                for c in 0..4 {
                    let corner = self.corner(c);
                    let t = ((corner - p).dot(&d) / l2).clamp(0.0, 1.0);
                    let e2 = (p + d * t - corner).norm_squared();
                    if e2 < best.0 {
                        best = (e2, corner);
                    }
                }
            }
            (self.face_of(&best.1, p), best.1)
        };
        let (end, across) = self.face_end(f, &at);
        (f, end, across)
    }

    /// Corner c of the box (2D; bit k of c: the max side along axis k).
    #[inline(always)]
    pub(super) fn corner(&self, c: usize) -> Vect<D> {
        Vect::<D>::from_fn(|k, _| {
            if c & (1 << k) != 0 {
                self.max[k]
            } else {
                self.min[k]
            }
        })
    }

    /// How much the segment p→q (2D) passes *across* the box, in through a face and out
    /// through the opposite one (0..1): the line through p and q leaves two of the box's
    /// corners on each side, and the box lies between p and q. A segment that cuts a
    /// corner (in through a face, out through the next) does not cross: fluid sees fluid
    /// around a plate's end, as around the corner of a solid body. Smoothed with the
    /// corners' signed distances from the line, d1 ≤ d2 ≤ d3 ≤ d4:
    /// S(−d2 / band) S(d3 / band) E(−d1) E(d4), continuous in p and q: a corner passing
    /// the line moves the split between 2|2 and 1|3 smoothly, and E(d) = S(2d / band − 1),
    /// zero at d = 0, takes the crossing to zero as the line leaves the box's silhouette
    /// (without it a line sliding off a thin plate's end, its two end corners within the
    /// band of each other, dropped from about 1/2 to 0: `a_line_of_sight_leaving_the_plate_fades_out`).
    pub(super) fn crossing(&self, p: &Vect<D>, q: &Vect<D>, band: f64) -> f64 {
        // a segment beside the box along an axis does not reach it (the clip below says
        // the same, at more cost: most pairs near a plate are of this kind)
        for k in 0..D {
            if p[k].max(q[k]) <= self.min[k] || p[k].min(q[k]) >= self.max[k] {
                return 0.0;
            }
        }
        let d = q - p;
        let l2 = d.norm_squared();
        if l2 == 0.0 {
            return 0.0;
        }
        // the whole line's clip: the box between p and q (0 < T0 < T1 < 1)
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        for k in 0..D {
            if d[k] == 0.0 {
                if p[k] <= self.min[k] || p[k] >= self.max[k] {
                    return 0.0;
                }
            } else {
                let a = (self.min[k] - p[k]) / d[k];
                let b = (self.max[k] - p[k]) / d[k];
                t0 = t0.max(a.min(b));
                t1 = t1.min(a.max(b));
            }
        }
        if !(t0 < t1 && t0 > 0.0 && t1 < 1.0) {
            return 0.0;
        }
        let n = Vect::<D>::from_fn(|k, _| if k == 0 { -d[1] } else { d[0] }) / l2.sqrt();
        let mut c: [f64; 4] = std::array::from_fn(|c| (self.corner(c) - p).dot(&n));
        c.sort_by(f64::total_cmp);
        // E: to zero as the line leaves the silhouette (c0 or c3 -> 0), where the clip
        // above stops seeing it
        let edge = |d: f64| smoothstep(2.0 * d / band - 1.0);
        smoothstep(-c[1] / band) * smoothstep(c[2] / band) * edge(-c[0]) * edge(c[3])
    }

    /// The point of the box nearest x.
    #[inline(always)]
    pub(super) fn nearest(&self, x: &Vect<D>) -> Vect<D> {
        Vect::<D>::from_fn(|k, _| x[k].clamp(self.min[k], self.max[k]))
    }

    /// A face through the boundary point b, the one facing `from` when b is a corner.
    pub(super) fn face_of(&self, b: &Vect<D>, from: &Vect<D>) -> usize {
        let mut best = (f64::NEG_INFINITY, 0);
        for f in 0..2 * D {
            let (a, max_side, c) = self.plane(f);
            if b[a] == c {
                // how far out from is along the face's normal
                let out = if max_side { from[a] - c } else { c - from[a] };
                if out > best.0 {
                    best = (out, f);
                }
            }
        }
        best.1
    }

    /// The distance of the point b of face f (2D) from the face's nearer end, and the
    /// face across that end.
    pub(super) fn face_end(&self, f: usize, b: &Vect<D>) -> (f64, usize) {
        let o = 1 - f / 2;
        let (lo, hi) = (b[o] - self.min[o], self.max[o] - b[o]);
        if lo <= hi {
            (lo.max(0.0), 2 * o)
        } else {
            (hi.max(0.0), 2 * o + 1)
        }
    }
}

/// What a line of sight meets of a plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Sight {
    Clear,
    /// enters through this face (axis · 2 + max side)
    Face(usize),
    /// starts inside
    Inside,
}

/// C1 step from 0 at x = −1 to 1 at x = 1, with S(−x) = 1 − S(x).
#[inline(always)]
pub(super) fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(-1.0, 1.0);
    0.5 + x * (0.75 - 0.25 * x * x)
}
