//! Particle shifting (Lind, Xu, Stansby & Rogers 2012, J. Comput. Phys. 231, 1499–1523),
//! with the diffusion coefficient of Skillen, Lind, Stansby & Rogers (2013, Comput.
//! Methods Appl. Mech. Engrg. 265, 163–173): after each step every particle moves by
//!   δr_i = −D ∇C_i,  ∇C_i = Σ_j V_j ∇W_ij,  D = A h U dt,
//! down the gradient of the particle concentration, so that particles stay evenly spread
//! where the flow would order them into lines and clumps (the tensile and pairing
//! disorder of stretched flows, e.g. the Taylor–Green vortex). U is the largest particle
//! speed of the step, A the scene's `numerics.shifting.coefficient`. The velocity and
//! density are not corrected for the shift (it is of order h U dt |∇C|, small).
//!
//! Near a free surface ∇C points out of the fluid and the shift would pull surface
//! particles inwards (Lind et al. treat the surface apart): this implementation is for
//! flows without a free surface, and a scene with open faces is warned.
//!
//! In the pair loop, with w = F V_i V_j: i's sum gains w r_ij and j's −w r_ij; each sum
//! divided by the particle's own volume is its ∇C.

use super::lanes::Lanes;
use crate::neighbors::Vect;

/// i's sum plus the pair's term, one component: sum + w r_ij.
#[inline(always)]
pub fn own<L: Lanes>(w: L, dx: L, sum: L) -> L {
    w.mul_add(dx, sum)
}

/// j's sum plus the pair's term, one component: sum − w r_ij.
#[inline(always)]
pub fn neighbour<L: Lanes>(w: L, dx: L, sum: L) -> L {
    w.neg_mul_add(dx, sum)
}

/// The shift δr_i = −A h (U dt) ∇C_i.
#[inline(always)]
pub fn displacement<const D: usize>(grad_c: &Vect<D>, a: f64, h: f64, u_dt: f64) -> Vect<D> {
    grad_c * (-(a * h * u_dt))
}
