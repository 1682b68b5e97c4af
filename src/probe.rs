//! Numerical probes: interpolated pressure, surge front, wave-gauge elevation, and the
//! pressure force on a plate. Near a plate a probe sees what a particle there would: the
//! slots on its side of the plate, and the ghosts of the faces it faces
//! (`boundary::plates`).

use crate::boundary::plates::PlateBox;
use crate::kernel::Kernel;
use crate::neighbors::Vect;
use crate::terms::Neighborhood;

/// The weight with which a probe at `point` sees slot s (1 away from plates).
fn sees<const D: usize>(nb: &Neighborhood<D>, point: &Vect<D>) -> impl Fn(usize, &Vect<D>) -> f64 {
    let (plates, tags) = nb.plates();
    let near = !tags.is_empty() && plates.tag(point, 0) != 0;
    // far from every plate a point sees everything but the plates' ghosts
    move |s, x| match (near, tags.get(s).copied().unwrap_or(0)) {
        (_, 0) => 1.0,
        (false, t) => (t < 2) as u32 as f64,
        (true, t) => plates.weight(point, 1, x, t),
    }
}

/// (Σ W vol, Σ W p vol) at `point` over fluid, halo and ghosts.
fn sums<const D: usize>(nb: &Neighborhood<D>, kernel: &Kernel, point: &Vect<D>) -> (f64, f64) {
    let s2 = kernel.support() * kernel.support();
    let mut sw = 0.0;
    let mut swp = 0.0;
    let sees = sees(nb, point);
    nb.grid.for_each_range(point, |a, b| {
        for slot in a..b {
            let src = nb.source(slot);
            let r2 = (point - src.x).norm_squared();
            if r2 < s2 {
                let w = kernel.w(r2.sqrt()) * sees(slot, &src.x);
                sw += w * src.vol;
                swp += w * (src.p * src.vol);
            }
        }
    });
    (sw, swp)
}

/// Shepard-normalised SPH velocity at `point` over fluid, halo and ghosts (whose normal
/// velocity is mirrored, so a point on a wall reads no flow through it); zero where no
/// fluid is within the support.
pub fn velocity<const D: usize>(nb: &Neighborhood<D>, kernel: &Kernel, point: &Vect<D>) -> Vect<D> {
    let s2 = kernel.support() * kernel.support();
    let mut sw = 0.0;
    let mut swu = Vect::<D>::zeros();
    let sees = sees(nb, point);
    nb.grid.for_each_range(point, |a, b| {
        for slot in a..b {
            let src = nb.source(slot);
            let r2 = (point - src.x).norm_squared();
            if r2 < s2 {
                let w = kernel.w(r2.sqrt()) * src.vol * sees(slot, &src.x);
                sw += w;
                swu += src.v * w;
            }
        }
    });
    if sw > 1e-3 {
        swu / sw
    } else {
        Vect::<D>::zeros()
    }
}

/// The vorticity at `point` (`crate::vorticity`: 1 component in 2D, 3 in 3D), from the
/// sources a particle there would see; zero where it is not defined.
pub fn vorticity<const D: usize>(
    nb: &Neighborhood<D>,
    kernel: &Kernel,
    point: &Vect<D>,
) -> Vec<f64> {
    crate::vorticity::at_point(nb, kernel, point, sees(nb, point))
}

/// Kernel sum Σ_j W(x - x_j) V_j: ~1 inside the fluid (and on a wall, thanks to the
/// ghosts), ~0.5 on the free surface, 0 in air.
pub fn kernel_sum<const D: usize>(nb: &Neighborhood<D>, kernel: &Kernel, point: &Vect<D>) -> f64 {
    sums(nb, kernel, point).0
}

/// Shepard-normalised SPH pressure at `point`; 0 where no fluid is within the support.
/// On a wall the mirror ghosts complete the support, so the value is the wall pressure.
pub fn pressure<const D: usize>(nb: &Neighborhood<D>, kernel: &Kernel, point: &Vect<D>) -> f64 {
    let (sw, swp) = sums(nb, kernel, point);
    if sw > 1e-3 { swp / sw } else { 0.0 }
}

/// Free-surface height above `bottom` along the vertical axis (the last one) at the
/// horizontal position of `point`: the highest point of the vertical line where the kernel
/// sum reaches 1/2, scanned downwards in steps of dx/4 from the highest particle nearby.
pub fn elevation<'a, const D: usize>(
    nb: &Neighborhood<D>,
    kernel: &Kernel,
    fluid_x: impl IntoIterator<Item = &'a Vect<D>>,
    point: &Vect<D>,
    bottom: f64,
    dx: f64,
) -> f64 {
    let up = D - 1;
    let s = kernel.support();
    let (mut top, mut low) = (f64::NEG_INFINITY, f64::INFINITY);
    for x in fluid_x {
        let mut d2 = 0.0;
        for k in 0..up {
            d2 += (x[k] - point[k]) * (x[k] - point[k]);
        }
        if d2 < s * s {
            top = top.max(x[up]);
            low = low.min(x[up]);
        }
    }
    if !top.is_finite() {
        return 0.0;
    }
    let step = 0.25 * dx;
    let mut p = *point;
    let mut y = top + s;
    let mut prev = 0.0;
    // below the lowest particle near the line minus one support the sum is 0: the scan
    // stops there, so its length follows the fluid, not the tank (a tank reaching far
    // below the water must not make a probe loop for long)
    let stop = bottom.max(low - s);
    while y >= stop {
        p[up] = y;
        let sum = kernel_sum(nb, kernel, &p);
        if sum >= 0.5 {
            // linear interpolation between this sample and the one above it
            let frac = if sum > prev {
                (sum - 0.5) / (sum - prev)
            } else {
                0.0
            };
            return (y + frac * step - bottom).max(0.0);
        }
        prev = sum;
        y -= step;
    }
    0.0
}

/// Largest x (axis 0) of the fluid particles.
pub fn front<const D: usize>(fluid_x: &[Vect<D>]) -> f64 {
    fluid_x
        .iter()
        .map(|x| x[0])
        .fold(f64::NEG_INFINITY, f64::max)
}

/// One quadrature point of a plate's faces: where the pressure is read (`at`, just off
/// the face), the point on the face, the outward normal's axis and sign, and the length
/// (area in 3D) it stands for.
#[derive(Debug, Clone, Copy)]
pub struct FacePoint<const D: usize> {
    pub at: Vect<D>,
    pub on: Vect<D>,
    pub axis: usize,
    pub sign: f64,
    pub area: f64,
}

/// The quadrature points of a 2D plate's four faces: the midpoints of segments no longer
/// than dx/2 along each face, in a fixed order (faces by axis, min side first).
pub fn face_points(b: &PlateBox<2>, dx: f64) -> Vec<FacePoint<2>> {
    let mut out = Vec::new();
    for face in 0..4 {
        let (a, max_side) = (face / 2, face % 2 == 1);
        let t = 1 - a;
        let (sign, c) = if max_side {
            (1.0, b.max[a])
        } else {
            (-1.0, b.min[a])
        };
        let len = b.max[t] - b.min[t];
        let n = (len / (0.5 * dx)).ceil().max(1.0) as usize;
        let ds = len / n as f64;
        // the pressure is read 1e-6 dx outside, where the visibility test is unambiguous
        let off = 1e-6 * dx;
        for k in 0..n {
            let mut on = Vect::<2>::zeros();
            on[a] = c;
            on[t] = b.min[t] + (k as f64 + 0.5) * ds;
            let mut at = on;
            at[a] += sign * off;
            out.push(FacePoint {
                at,
                on,
                axis: a,
                sign,
                area: ds,
            });
        }
    }
    out
}

/// The viscous traction μ (∇u + ∇uᵀ) n (x, y; N/m²) at face point `q` (n its outward
/// normal), ∇u by the finite particle method over what a particle there sees (zero where
/// it is not defined).
pub fn viscous_traction(
    nb: &Neighborhood<2>,
    kernel: &Kernel,
    q: &FacePoint<2>,
    mu: f64,
) -> [f64; 2] {
    let Some(g) = crate::vorticity::velocity_gradient(nb, kernel, &q.at, sees(nb, &q.at)) else {
        return [0.0; 2];
    };
    let b = q.axis;
    std::array::from_fn(|a| mu * q.sign * (g[a][b] + g[b][a]))
}

/// The force (x, y) and moment about `centre` of the tractions `t` read at the face
/// points `pts` (summed in their order): F = Σ t dA, M = Σ (x − c) × dF.
pub fn plate_traction_load(pts: &[FacePoint<2>], t: &[[f64; 2]], centre: &Vect<2>) -> [f64; 3] {
    let (mut fx, mut fy, mut m) = (0.0, 0.0, 0.0);
    for (q, t) in pts.iter().zip(t) {
        let df = [t[0] * q.area, t[1] * q.area];
        let r = q.on - centre;
        fx += df[0];
        fy += df[1];
        m += r[0] * df[1] - r[1] * df[0];
    }
    [fx, fy, m]
}

/// The pressure force (x, y) and moment about `centre` of the pressures `p` read at the
/// face points `pts` (summed in their order): F = −Σ p n dA, M = Σ (x − c) × dF.
pub fn plate_load(pts: &[FacePoint<2>], p: &[f64], centre: &Vect<2>) -> [f64; 3] {
    let (mut fx, mut fy, mut m) = (0.0, 0.0, 0.0);
    for (q, &p) in pts.iter().zip(p) {
        let mut df = [0.0; 2];
        df[q.axis] = -p * q.sign * q.area;
        let r = q.on - centre;
        fx += df[0];
        fy += df[1];
        m += r[0] * df[1] - r[1] * df[0];
    }
    [fx, fy, m]
}
