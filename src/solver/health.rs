//! The health of a step's work state, in one pass over the particles and one reduction over
//! the ranks: the failure check (a non-finite value, a density beyond
//! `numerics.density_drift_limit`: the step fails, the state stays at the last good step)
//! and, until it has fired once, the density-variation guardrail (guardrails.rs: more than
//! 1 % of the fluid particles beyond 1 % of ρ0 — a warning, or with `numerics.strict` an
//! error).

use super::{MIN_LEN, Solver};
use crate::boundary::GHOST_BITS;
use crate::error::{HouleError, Result};
use crate::guardrails::{DENSITY_FRACTION, DENSITY_VARIATION};
use rayon::prelude::*;

impl<const D: usize> Solver<D> {
    /// Checks the work state of the step to `t_new`; the error says when and where.
    pub(super) fn check(&mut self, t_new: f64) -> Result<()> {
        let rho0 = self.pp.eos.rho0;
        let lim = self.scene.numerics.density_drift_limit;
        let w = &self.w;
        let failed_at = |i: usize| {
            let finite = w.rho[i].is_finite()
                && w.x[i].iter().all(|c| c.is_finite())
                && w.v[i].iter().all(|c| c.is_finite());
            !finite || (w.rho[i] / rho0 - 1.0).abs() > lim
        };
        let (bad, varied) = if self.density_guard_armed {
            // the first failing particle (the smallest index, as find_first) and the count
            // beyond the guardrail's variation
            (0..w.len())
                .into_par_iter()
                .with_min_len(MIN_LEN)
                .fold(
                    || (usize::MAX, 0u64),
                    |(b, c), i| {
                        let b = if b == usize::MAX && failed_at(i) {
                            i
                        } else {
                            b
                        };
                        let c = c + u64::from((w.rho[i] / rho0 - 1.0).abs() > DENSITY_VARIATION);
                        (b, c)
                    },
                )
                .reduce(|| (usize::MAX, 0), |a, b| (a.0.min(b.0), a.1 + b.1))
        } else {
            let b = (0..w.len())
                .into_par_iter()
                .with_min_len(MIN_LEN)
                .find_first(|&i| failed_at(i));
            (b.unwrap_or(usize::MAX), 0)
        };
        let bad = (bad != usize::MAX).then_some(bad);
        let local = u64::from(bad.is_some());
        let any_bad = if self.density_guard_armed {
            let mut v = [local, varied, w.len() as u64];
            self.comm.sum_u64(&mut v);
            let [b, varied, n] = v;
            if b == 0 && n > 0 && varied as f64 > DENSITY_FRACTION * n as f64 {
                self.density_guard_armed = false;
                let msg = crate::guardrails::density_warning(
                    &self.scene,
                    t_new,
                    varied as f64 / n as f64,
                );
                if self.scene.numerics.strict {
                    return Err(HouleError::Unstable(format!(
                        "numerics.strict = true: step {} from t = {:.6} s: {msg}; state kept \
                         at t = {:.6} s",
                        self.stats.steps + 1,
                        self.time,
                        self.time
                    )));
                }
                self.warnings.push(msg);
            }
            b > 0
        } else {
            self.comm.max(local as f64) > 0.0
        };
        if !any_bad {
            return Ok(());
        }
        let msg = match bad {
            Some(i) => {
                let what = if w.rho[i].is_finite()
                    && w.x[i].iter().chain(w.v[i].iter()).all(|c| c.is_finite())
                {
                    format!(
                        "density {:.6} kg/m³ is {:.2} % from rest (limit numerics.density_drift_limit = {} %)",
                        w.rho[i],
                        100.0 * (w.rho[i] / rho0 - 1.0),
                        100.0 * lim
                    )
                } else {
                    format!(
                        "non-finite state (x = {:?}, u = {:?}, rho = {})",
                        w.x[i].as_slice(),
                        w.v[i].as_slice(),
                        w.rho[i]
                    )
                };
                format!(
                    "step {} from t = {:.6} s to t = {:.6} s: particle {} at {:?}: {what}; state kept at t = {:.6} s",
                    self.stats.steps + 1,
                    self.time,
                    t_new,
                    self.ids[i] >> GHOST_BITS,
                    self.s.x[i].as_slice(),
                    self.time
                )
            }
            None => format!(
                "step {} from t = {:.6} s: another rank's particle failed the check; state kept",
                self.stats.steps + 1,
                self.time
            ),
        };
        Err(HouleError::Unstable(msg))
    }
}
