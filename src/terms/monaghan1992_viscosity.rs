//! Monaghan (1992) artificial viscosity:
//! Π_ij = -α c0 μ_ij / ρ̄_ij for approaching pairs, μ_ij = h (u_ij·r_ij) / (r_ij² + 0.01 h²),
//! du_i/dt += -Σ_j m Π_ij ∇W_ij.

use crate::neighbors::Vect;

/// μ_ij / (ρ_i + ρ_j) (zero for receding pairs); the pair loop sums this times ∇W and
/// multiplies the sum by `scale`.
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
