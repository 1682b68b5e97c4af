//! Smoothing kernels. `Kernel` evaluates W and its gradient analytically; `GradTable`
//! tabulates the gradient factor F(r²) = W'(r)/r (so that ∇W = F(r²) r_vec) for the pair
//! loop, which then needs neither a square root nor an exponential per pair.

pub mod gaussian;
pub mod monaghan1985_cubic;
pub mod wendland1995;

use crate::scene::KernelKind;

/// A kernel of a given family, smoothing length and dimension.
#[derive(Debug, Clone, Copy)]
pub struct Kernel {
    pub kind: KernelKind,
    pub h: f64,
    pub dim: usize,
    /// sigma / h^dim
    norm: f64,
}

impl Kernel {
    pub fn new(kind: KernelKind, h: f64, dim: usize) -> Kernel {
        let sigma = match kind {
            KernelKind::Gaussian => gaussian::sigma(dim),
            KernelKind::Wendland => wendland1995::sigma(dim),
            KernelKind::Cubic => monaghan1985_cubic::sigma(dim),
        };
        Kernel {
            kind,
            h,
            dim,
            norm: sigma / h.powi(dim as i32),
        }
    }

    /// Support radius in units of h.
    pub fn support_factor(kind: KernelKind) -> f64 {
        match kind {
            KernelKind::Gaussian => gaussian::SUPPORT,
            KernelKind::Wendland => wendland1995::SUPPORT,
            KernelKind::Cubic => monaghan1985_cubic::SUPPORT,
        }
    }

    /// Support radius (m).
    pub fn support(&self) -> f64 {
        Self::support_factor(self.kind) * self.h
    }

    /// W(r).
    pub fn w(&self, r: f64) -> f64 {
        let q = r / self.h;
        self.norm
            * match self.kind {
                KernelKind::Gaussian => gaussian::shape(q),
                KernelKind::Wendland => wendland1995::shape(q),
                KernelKind::Cubic => monaghan1985_cubic::shape(q),
            }
    }

    /// dW/dr.
    pub fn dw(&self, r: f64) -> f64 {
        let q = r / self.h;
        self.norm / self.h
            * match self.kind {
                KernelKind::Gaussian => gaussian::dshape(q),
                KernelKind::Wendland => wendland1995::dshape(q),
                KernelKind::Cubic => monaghan1985_cubic::dshape(q),
            }
    }

    /// F(r) = W'(r) / r, so that ∇_i W(x_i - x_j) = F (x_i - x_j). Finite at r = 0.
    pub fn grad_factor(&self, r: f64) -> f64 {
        if r > 1e-12 * self.h {
            self.dw(r) / r
        } else {
            // limit r -> 0: W''(0)
            let e = 1e-6 * self.h;
            self.dw(e) / e
        }
    }
}

/// Number of intervals of the gradient table.
pub const TABLE_INTERVALS: usize = 4096;

/// F(r²) tabulated on a uniform grid in r² over [0, support²], linearly interpolated,
/// zero beyond the support. Branch-free lookup.
#[derive(Debug, Clone)]
pub struct GradTable {
    scale: f64,
    /// (value, slope) pairs, TABLE_INTERVALS + 1 of them; the last is (0, 0).
    data: Box<[[f64; 2]; TABLE_INTERVALS + 1]>,
}

impl GradTable {
    pub fn new(k: &Kernel) -> GradTable {
        let s2 = k.support() * k.support();
        let n = TABLE_INTERVALS;
        let f = |i: usize| {
            if i >= n {
                0.0
            } else {
                k.grad_factor((s2 * i as f64 / n as f64).sqrt())
            }
        };
        let mut data = Box::new([[0.0; 2]; TABLE_INTERVALS + 1]);
        for (i, d) in data.iter_mut().enumerate() {
            *d = [f(i), f(i + 1) - f(i)];
        }
        GradTable {
            scale: n as f64 / s2,
            data,
        }
    }

    /// (scale, pointer to the (value, slope) pairs) for vectorised lookups.
    pub fn raw(&self) -> (f64, *const [f64; 2]) {
        (self.scale, self.data.as_ptr())
    }

    /// F at squared distance r2 (>= 0); 0 at and beyond the support.
    #[inline(always)]
    pub fn eval(&self, r2: f64) -> f64 {
        // f64::min returns the other operand for NaN, so t is in [0, TABLE_INTERVALS]
        let t = (r2 * self.scale).min(TABLE_INTERVALS as f64);
        // SAFETY: t is finite and in [0, TABLE_INTERVALS], which fits an i32.
        let i = unsafe { t.to_int_unchecked::<i32>() } as usize;
        let frac = t - i as f64;
        debug_assert!(i <= TABLE_INTERVALS);
        // SAFETY: i <= TABLE_INTERVALS and the table has TABLE_INTERVALS + 1 entries;
        // the last is (0, 0), so the support's edge and beyond give 0.
        let [a, b] = unsafe { *self.data.get_unchecked(i) };
        a + b * frac
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KINDS: [KernelKind; 3] = [
        KernelKind::Gaussian,
        KernelKind::Wendland,
        KernelKind::Cubic,
    ];

    /// Lattice points (spacing dx) within the support of a point at `offset` (in units of dx).
    fn lattice(dim: usize, k: &Kernel, dx: f64, offset: f64) -> Vec<[f64; 3]> {
        let n = (k.support() / dx).ceil() as i64 + 1;
        let mut pts = Vec::new();
        let zr = if dim == 3 { -n..=n } else { 0..=0 };
        let zoff = if dim == 3 { offset } else { 0.0 };
        for i in -n..=n {
            for j in -n..=n {
                for l in zr.clone() {
                    pts.push([
                        (i as f64 - offset) * dx,
                        (j as f64 - offset) * dx,
                        (l as f64 - zoff) * dx,
                    ]);
                }
            }
        }
        pts
    }

    #[test]
    fn kernels_normalise_to_one_on_a_lattice() {
        // tolerance: the lattice sum differs from the integral by an aliasing error that
        // falls with h/dx. Measured (worst of the offsets): Gaussian 1.9e-5 (2D) and
        // 7.6e-5 (3D) at h = 1.33 dx; Wendland 9.0e-3 / 7.6e-3 at 1.33 dx and 1.2e-3 /
        // 5.5e-4 at 2 dx; cubic 5.1e-4 / 3.3e-3 at 1.33 dx, 9e-5 at 2 dx. The bounds
        // below sit about 2x above these (see docs/VALIDATION.md).
        let dx = 0.01;
        for dim in [2, 3] {
            for (kind, hdx) in KINDS.iter().flat_map(|k| [(*k, 1.33), (*k, 2.0)]) {
                let k = Kernel::new(kind, hdx * dx, dim);
                for offset in [0.0, 0.5, 0.3] {
                    let vol = dx.powi(dim as i32);
                    let sum: f64 = lattice(dim, &k, dx, offset)
                        .iter()
                        .map(|p| k.w((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()) * vol)
                        .sum();
                    let tol = match (kind, hdx < 1.5) {
                        (KernelKind::Gaussian, _) => 2e-4,
                        (_, true) => 1.5e-2,
                        (_, false) => 2.5e-3,
                    };
                    assert!(
                        (sum - 1.0).abs() < tol,
                        "{kind:?} h/dx {hdx} {dim}D offset {offset}: sum = {sum}"
                    );
                }
            }
        }
    }

    #[test]
    fn gradient_sums_vanish_on_a_lattice() {
        let dx = 0.01;
        for dim in [2, 3] {
            for kind in KINDS {
                let k = Kernel::new(kind, 1.33 * dx, dim);
                let vol = dx.powi(dim as i32);
                let mut g = [0.0f64; 3];
                let mut scale = 0.0f64;
                for p in lattice(dim, &k, dx, 0.0) {
                    let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                    let f = k.grad_factor(r);
                    for c in 0..3 {
                        g[c] += f * p[c] * vol;
                        scale = scale.max((f * p[c] * vol).abs());
                    }
                }
                for c in 0..3 {
                    assert!(
                        g[c].abs() < 1e-12 * scale,
                        "{kind:?} {dim}D: grad sum {g:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn gradient_reproduces_identity() {
        // Σ_j (x_j - x_i) ⊗ ∇_i W_ij V_j = I on a full lattice (gradient of x is 1);
        // same aliasing argument as for the normalisation. Measured: Gaussian <= 9.8e-4,
        // Wendland 2.1e-2 / cubic 2.4e-2 at h = 1.33 dx, <= 2.1e-3 at h = 2 dx
        let dx = 0.01;
        for dim in [2, 3] {
            for (kind, hdx) in KINDS.iter().flat_map(|k| [(*k, 1.33), (*k, 2.0)]) {
                let k = Kernel::new(kind, hdx * dx, dim);
                let vol = dx.powi(dim as i32);
                let mut m = 0.0;
                for p in lattice(dim, &k, dx, 0.5) {
                    let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                    // x_i = 0, x_j = p: ∇_i W = F (x_i - x_j) = -F p; (x_j - x_i)_0 ∇W_0
                    m += p[0] * (-k.grad_factor(r) * p[0]) * vol;
                }
                let tol = match (kind, hdx < 1.5) {
                    (KernelKind::Gaussian, _) => 2e-3,
                    (_, true) => 4e-2,
                    (_, false) => 4e-3,
                };
                assert!((m - 1.0).abs() < tol, "{kind:?} h/dx {hdx} {dim}D: {m}");
            }
        }
    }

    #[test]
    fn table_matches_analytic_gradient() {
        for dim in [2, 3] {
            for kind in KINDS {
                let k = Kernel::new(kind, 0.02, dim);
                let t = GradTable::new(&k);
                let s = k.support();
                let fmax = k.grad_factor(0.0).abs();
                for i in 0..2000 {
                    let r = s * (i as f64 + 0.37) / 2000.0;
                    let exact = k.grad_factor(r);
                    let got = t.eval(r * r);
                    // linear interpolation in r² is accurate to 1e-5 of max |F| for
                    // r >= support/8; below, F of the polynomial kernels has a square-root
                    // cusp in r² and the error grows to ~1.5e-3 k^-1.5 in interval k (1.5 %
                    // in the first, r < support/64); only near-coincident particles get there
                    let tol = if r < s / 8.0 { 2e-2 } else { 1e-5 };
                    assert!(
                        (got - exact).abs() < tol * fmax,
                        "{kind:?} r = {r}: {got} vs {exact}"
                    );
                }
                assert_eq!(t.eval(s * s), 0.0);
                assert_eq!(t.eval(4.0 * s * s), 0.0);
                assert_eq!(t.eval(f64::NAN), 0.0);
            }
        }
    }

    /// Worst |Σ W V − 1| and |Σ (x_j − x_i)_0 ∂_0 W V − 1| over lattice offsets 0, 0.3 and
    /// 0.5 dx, 2D and 3D, at h = `tenths` / 10 dx.
    fn lattice_errors(kind: KernelKind, tenths: u32) -> (f64, f64) {
        let dx = 0.01;
        let mut worst = (0.0f64, 0.0f64);
        for dim in [2, 3] {
            let k = Kernel::new(kind, tenths as f64 / 10.0 * dx, dim);
            let vol = dx.powi(dim as i32);
            for offset in [0.0, 0.5, 0.3] {
                let (mut sum, mut m) = (0.0, 0.0);
                for p in lattice(dim, &k, dx, offset) {
                    let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                    sum += k.w(r) * vol;
                    m += -p[0] * k.grad_factor(r) * p[0] * vol;
                }
                worst.0 = worst.0.max((sum - 1.0f64).abs());
                worst.1 = worst.1.max((m - 1.0f64).abs());
            }
        }
        worst
    }

    /// The h/dx range the guardrail calls tested (guardrails::tested_h_over_dx): from its
    /// lower end to its upper, every tenth keeps the lattice sums within the bounds the
    /// tests above assert at 1.33 dx (Gaussian 2e-4 and 2e-3; polynomial 1.5e-2 and 4e-2),
    /// and a tenth below the lower end does not. Measured lower ends: Gaussian 1.1 (at 1.0
    /// the sum is off by 5.0e-4), Wendland 1.3 (1.2: 1.8e-2), cubic 0.9 (0.8: 4.0e-2).
    #[test]
    fn h_over_dx_ranges_keep_the_lattice_sums() {
        for kind in KINDS {
            let (lo, hi) = crate::guardrails::tested_h_over_dx(kind);
            let (lo, hi) = ((lo * 10.0).round() as u32, (hi * 10.0).round() as u32);
            let bounds = match kind {
                KernelKind::Gaussian => (2e-4, 2e-3),
                _ => (1.5e-2, 4e-2),
            };
            for t in lo..=hi {
                let e = lattice_errors(kind, t);
                assert!(
                    e.0 < bounds.0 && e.1 < bounds.1,
                    "{kind:?} h/dx {t}/10: {e:?}"
                );
            }
            let e = lattice_errors(kind, lo - 1);
            assert!(
                e.0 >= bounds.0 || e.1 >= bounds.1,
                "{kind:?} h/dx {}/10: {e:?}",
                lo - 1
            );
        }
    }

    #[test]
    fn kernels_vanish_at_support() {
        for dim in [2, 3] {
            for kind in KINDS {
                let k = Kernel::new(kind, 0.02, dim);
                assert!(k.w(k.support()).abs() < 1e-14 * k.w(0.0));
                assert_eq!(k.w(1.01 * k.support()), 0.0);
            }
        }
    }
}
