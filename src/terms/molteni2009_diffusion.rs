//! delta-SPH density diffusion of Molteni & Colagrossi (2009):
//! dρ_i/dt += δ h c0 Σ_j ψ_ji · ∇W_ij V_j, ψ_ji = 2 (ρ_j - ρ_i) (x_j - x_i) / |x_j - x_i|².
//! With ∇W_ij = F (x_i - x_j) the pair term is -2 (ρ_j - ρ_i) F V_j.

/// (ρ_j - ρ_i) F V_j; the loop multiplies the sum by `scale`.
#[inline(always)]
pub fn pair(rho_i: f64, rho_j: f64, f: f64, vol_j: f64) -> f64 {
    (rho_j - rho_i) * f * vol_j
}

/// -2 δ h c0.
pub fn scale(delta: f64, h: f64, c0: f64) -> f64 {
    -2.0 * delta * h * c0
}
