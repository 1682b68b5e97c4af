//! The wavemaker as a host sees it: the piston's displacement and velocity, and the host's
//! paddle for the next step (collective under MPI).

use super::Solver;
use crate::error::{HouleError, Result};

impl<const D: usize> Solver<D> {
    /// The piston's displacement from rest (m) and velocity (m/s) at the current time, or
    /// None without a wavemaker.
    pub fn wavemaker_motion(&self) -> Option<(f64, f64)> {
        self.wavemaker.as_ref().map(|w| w.readback(self.time))
    }

    /// The x of the piston at rest (m), or None without a wavemaker.
    pub fn wavemaker_rest(&self) -> Option<f64> {
        self.wavemaker.as_ref().map(|w| w.rest)
    }

    /// After a step of `dt`: an absorbing paddle samples its gauges when due (collective)
    /// and relaxes its correction (wavemaker::absorption).
    pub(super) fn absorb(&mut self, dt: f64) {
        let Some(w) = self.wavemaker.as_ref() else {
            return;
        };
        let Some(a) = w.absorber.as_ref() else {
            return;
        };
        let sample = a.due(self.time).then(|| a.x.map(|x| w.rest + x));
        if let Some(xs) = sample {
            let eta = self.elevations(&xs);
            let a = self.wavemaker.as_mut().and_then(|w| w.absorber.as_mut());
            a.expect("checked")
                .record(self.time, [eta[0], eta[1], eta[2]]);
        }
        let a = self.wavemaker.as_mut().and_then(|w| w.absorber.as_mut());
        a.expect("checked").relax(dt);
    }

    /// Sets the host-driven paddle for the next step: at `displacement` from rest now,
    /// moving at `velocity` through the step (collective: every rank must give the same
    /// values; on a refusal nothing changes on any rank).
    pub fn set_wavemaker(&mut self, displacement: f64, velocity: f64) -> Result<()> {
        let first_x = -self.comm.max(
            self.s
                .x
                .iter()
                .map(|x| -x[0])
                .fold(f64::NEG_INFINITY, f64::max),
        );
        let local = match self.wavemaker.as_ref() {
            None => Err("the scene has no [wavemaker]".to_string()),
            Some(w) => w.check_host(displacement, velocity, first_x),
        };
        // the same finite values on every rank (NaN was refused above, on every rank)
        let finite = displacement.is_finite() && velocity.is_finite();
        let mut m = if finite {
            [displacement, -displacement, velocity, -velocity]
        } else {
            [0.0; 4]
        };
        let mut failed = [if local.is_err() { 1.0 } else { 0.0 }];
        self.comm.max_f64(&mut failed);
        self.comm.max_f64(&mut m);
        if failed[0] > 0.0 {
            return Err(HouleError::InvalidArgument(local.err().unwrap_or_else(
                || "another rank refused the paddle's values; nothing changed".into(),
            )));
        }
        if m[0] != -m[1] || m[2] != -m[3] {
            return Err(HouleError::InvalidArgument(format!(
                "the ranks gave different paddle values (displacement from {} to {} m, velocity \
                 from {} to {} m/s): houle_set_wavemaker needs the same on every rank; nothing \
                 changed",
                -m[1], m[0], -m[3], m[2]
            )));
        }
        let w = self.wavemaker.as_mut().expect("checked");
        w.set_host(self.time, displacement, velocity, first_x)
            .map_err(HouleError::InvalidArgument)?;
        self.place_piston(self.time);
        self.halo_of_s.set(false);
        Ok(())
    }
}
