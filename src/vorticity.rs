//! Vorticity ω = ∇ × u from the particles' velocities, by the finite particle method (FPM;
//! Liu & Liu 2006, "Restoring particle consistency in smoothed particle hydrodynamics",
//! Appl. Numer. Math. 56, 19–36). At a point x the velocity and its gradient are solved
//! together from the kernel's moments over the neighbours j:
//!
//!   [ Σ V_j W_j      Σ V_j W_j (x_j − x)ᵀ  ] [ u(x)ᵀ  ]   [ Σ V_j W_j u_jᵀ  ]
//!   [ Σ V_j ∇W_j     Σ V_j ∇W_j (x_j − x)ᵀ ] [ (∇u)ᵀ ] = [ Σ V_j ∇W_j u_jᵀ ]
//!
//! (W_j = W(x − x_j), ∇W_j its gradient in x), so that a linear velocity field is recovered
//! exactly whatever the particles' arrangement: at the free surface and next to a wall too,
//! where the plain SPH gradient Σ V_j (u_j − u_i) ⊗ ∇W_j loses up to half its value.
//! The sources are those a particle at x sees (`Neighborhood::weight` across plates): owned
//! fluid, halo, plate nodes, and the walls' ghosts with the velocity the viscous term sees
//! (`Source::vv`: a free-slip mirror, whose vorticity at the wall is zero, or a no-slip
//! wall's 2 U − u, whose vorticity is the wall's shear).

use crate::kernel::Kernel;
use crate::neighbors::Vect;
use crate::terms::Neighborhood;
use nalgebra::{Matrix4, Matrix4x3};
use rayon::prelude::*;

/// Below this determinant of the moment matrix (lengths in units of h) the gradient is not
/// defined: fewer than D + 1 neighbours off one line (a lone droplet, a jet one particle
/// thick). A particle inside the fluid has about 1, on a flat free surface about 0.1.
pub const SINGULAR: f64 = 1e-3;

/// Components of ω per point: 1 in 2D (ω_z, counter-clockwise positive), 3 in 3D.
pub const fn components(dim: usize) -> usize {
    if dim == 2 { 1 } else { 3 }
}

/// ∂u_a/∂x_b at `point`, as [a][b], from the slots that `seen(slot, x_slot)` weights
/// (0..1); None where the moments are singular (`SINGULAR`).
pub fn velocity_gradient<const D: usize>(
    nb: &Neighborhood<D>,
    kernel: &Kernel,
    point: &Vect<D>,
    seen: impl Fn(usize, &Vect<D>) -> f64,
) -> Option<[[f64; D]; D]> {
    velocity_and_gradient(nb, kernel, point, seen).map(|(_, g)| g)
}

/// The velocity at `point` and ∂u_a/∂x_b there, as [a][b], solved together (exact for a
/// linear field, one-sided supports included); None where the moments are singular.
pub fn velocity_and_gradient<const D: usize>(
    nb: &Neighborhood<D>,
    kernel: &Kernel,
    point: &Vect<D>,
    seen: impl Fn(usize, &Vect<D>) -> f64,
) -> Option<(Vect<D>, [[f64; D]; D])> {
    let h = kernel.h;
    let s2 = kernel.support() * kernel.support();
    // rows and columns 0..=D used; the rest is the identity (and zero right-hand sides)
    let mut m = Matrix4::<f64>::identity();
    for k in 0..=D {
        m[(k, k)] = 0.0;
    }
    let mut rhs = Matrix4x3::<f64>::zeros();
    nb.grid.for_each_range(point, |a, b| {
        for slot in a..b {
            let src = nb.source(slot);
            let d = src.x - point;
            let r2 = d.norm_squared();
            if r2 >= s2 {
                continue;
            }
            let w = seen(slot, &src.x) * src.vol;
            if w == 0.0 {
                continue;
            }
            let r = r2.sqrt();
            // lengths in units of h: the moments are O(1) whatever the resolution (the
            // unknowns are u and h ∇u)
            let dh = d / h;
            let ww = w * kernel.w(r);
            // h ∇_x W(x − x_j) = −h F d (the gradient rows in units of 1/h)
            let gw = -d * (w * kernel.grad_factor(r) * h);
            m[(0, 0)] += ww;
            for c in 0..D {
                m[(0, 1 + c)] += ww * dh[c];
                m[(1 + c, 0)] += gw[c];
                for e in 0..D {
                    m[(1 + c, 1 + e)] += gw[c] * dh[e];
                }
            }
            for e in 0..D {
                let u = src.vv[e];
                rhs[(0, e)] += ww * u;
                for c in 0..D {
                    rhs[(1 + c, e)] += gw[c] * u;
                }
            }
        }
    });
    let lu = m.lu();
    let det = lu.determinant().abs();
    if det.is_nan() || det < SINGULAR {
        return None;
    }
    let x = lu.solve(&rhs)?;
    // row 0, column a: u_a; row 1 + b, column a: ∂u_a/∂(x_b / h)
    Some((
        Vect::<D>::from_fn(|a, _| x[(0, a)]),
        std::array::from_fn(|a| std::array::from_fn(|b| x[(1 + b, a)] / h)),
    ))
}

/// ω from a velocity gradient (`components(D)` values).
pub fn curl<const D: usize>(g: &[[f64; D]; D], out: &mut [f64]) {
    if D == 2 {
        out[0] = g[1][0] - g[0][1];
    } else {
        out[0] = g[2][1] - g[1][2];
        out[1] = g[0][2] - g[2][0];
        out[2] = g[1][0] - g[0][1];
    }
}

/// ω at `point` (zero where the gradient is not defined).
pub fn at_point<const D: usize>(
    nb: &Neighborhood<D>,
    kernel: &Kernel,
    point: &Vect<D>,
    seen: impl Fn(usize, &Vect<D>) -> f64,
) -> Vec<f64> {
    let mut w = vec![0.0; components(D)];
    if let Some(g) = velocity_gradient(nb, kernel, point, seen) {
        curl(&g, &mut w);
    }
    w
}

/// ω of each of the `n` owned particles of the neighbourhood, `components(D)` values per
/// particle in their storage order (zero where the gradient is not defined).
pub fn of_particles<const D: usize>(nb: &Neighborhood<D>, kernel: &Kernel, n: usize) -> Vec<f64> {
    let nc = components(D);
    let mut out = vec![0.0; nc * n];
    out.par_chunks_mut(nc).enumerate().for_each(|(i, o)| {
        let s = nb.slot_of(i);
        let x = nb.source(s).x;
        if let Some(g) = velocity_gradient(nb, kernel, &x, |b, _| nb.weight(s, b)) {
            curl(&g, o);
        }
    });
    out
}
