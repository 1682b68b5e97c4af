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
