//! Monaghan (1992) artificial viscosity:
//! Π_ij = -α c0 μ_ij / ρ̄_ij for approaching pairs, μ_ij = h (u_ij·r_ij) / (r_ij² + 0.01 h²),
//! du_i/dt += -Σ_j m Π_ij ∇W_ij.

use super::lanes::Lanes;
use crate::neighbors::Vect;

/// The term's constants, in lane form.
#[derive(Clone, Copy)]
pub struct Consts<L> {
    pub h: L,
    /// 0.01 h²
    pub eta2: L,
    /// m · `scale`
    pub mass_scale: L,
}

impl<L: Lanes> Consts<L> {
    pub fn new(h: f64, mass: f64, alpha: f64, c0: f64) -> Self {
        Consts {
            h: L::splat(h),
            eta2: L::splat(0.01 * h * h),
            mass_scale: L::splat(mass * scale(mass, alpha, c0)),
        }
    }
}

/// Adds the term to q, the pair's coefficient of r_ij in the momentum sum (the pair loop's
/// form: w (p_i + p_j) - F μ_ij/(ρ_i + ρ_j) m `scale`), from the kernel factor f
/// (∇W = f r_ij), r², u_ij·r_ij and the two densities.
#[inline(always)]
pub fn radial<L: Lanes>(k: &Consts<L>, f: L, r2: L, dvdx: L, rho_i: L, rho_j: L, q: L) -> L {
    let mu =
        k.h.mul(dvdx.min_zero())
            .div(r2.add(k.eta2).mul(rho_i.add(rho_j)));
    f.mul(mu).neg_mul_add(k.mass_scale, q)
}

/// μ_ij / (ρ_i + ρ_j) (zero for receding pairs), plainly (the tests' reference).
#[inline(always)]
pub fn pair<const D: usize>(
    h: f64,
    dv: &Vect<D>,
    dx: &Vect<D>,
    r2: f64,
    eta2: f64,
    rho_i: f64,
    rho_j: f64,
) -> f64 {
    let vr = dv.dot(dx);
    h * vr.min(0.0) / ((r2 + eta2) * (rho_i + rho_j))
}

/// Factor applied to the summed pair terms: 2 m α c0 (ρ̄ = (ρ_i + ρ_j)/2 folded in).
pub fn scale(mass: f64, alpha: f64, c0: f64) -> f64 {
    2.0 * mass * alpha * c0
}

/// Effective kinematic viscosity ν = α h c0 / (2 (D + 2)), for the viscous time-step limit.
pub fn effective_nu(alpha: f64, h: f64, c0: f64, dim: usize) -> f64 {
    alpha * h * c0 / (2.0 * (dim as f64 + 2.0))
}
