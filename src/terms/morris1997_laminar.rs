//! Laminar viscosity by the operator of Morris, Fox & Zhu (1997), eq. (8):
//!   du_i/dt += Σ_j m_j (μ_i + μ_j) r_ij·∇W_ij / (ρ_i ρ_j (r_ij² + η²)) u_ij,
//! with the dynamic viscosity μ = ρ0 ν constant (water: ρ varies by about 1 % in a weakly
//! compressible flow) and η² = 0.01 h². The pair's force is along u_ij, equal and opposite
//! on i and j: linear momentum is conserved exactly (angular momentum is not, as for every
//! operator of this form).
//!
//! With ∇W_ij = F r_ij and the loop's pair factor w = F V_i V_j = F m²/(ρ_i ρ_j), the term
//! is (1/m) w 2μ r²/(r² + η²) u_ij: the loop adds `coefficient` · u_ij to the pair's
//! momentum sum with the sign of the other terms (du_i/dt = g - sum/m).

use super::lanes::Lanes;

/// The term's constants, in lane form.
#[derive(Clone, Copy)]
pub struct Consts<L> {
    /// 2 μ = 2 ρ0 ν
    pub two_mu: L,
    /// 0.01 h²
    pub eta2: L,
}

impl<L: Lanes> Consts<L> {
    pub fn new(nu: f64, rho0: f64, h: f64) -> Self {
        Consts {
            two_mu: L::splat(2.0 * rho0 * nu),
            eta2: L::splat(0.01 * h * h),
        }
    }
}

/// λ_ij = w 2μ r² / (r² + η²): the pair contributes -λ_ij u_ij to i's momentum sum and
/// +λ_ij u_ij to j's.
#[inline(always)]
pub fn coefficient<L: Lanes>(k: &Consts<L>, w: L, r2: L) -> L {
    w.mul(k.two_mu.mul(r2).div(r2.add(k.eta2)))
}

/// The time-step limit of a kinematic viscosity ν: dt ≤ 0.125 h²/ν (Morris et al. 1997).
pub fn dt_limit(nu: f64, h: f64) -> f64 {
    0.125 * h * h / nu
}
