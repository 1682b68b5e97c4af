//! Fields set by the host between steps: the particles' velocities (a host starts Houle
//! from its own flow) and positions (a host places the particles itself: its own
//! geometry, or a start exactly on a wall, a corner or a cell boundary).

use super::Solver;
use crate::boundary::GHOST_BITS;
use crate::error::{HouleError, Result};
use crate::neighbors::Vect;

impl<const D: usize> Solver<D> {
    /// Sets this rank's particles' velocities from the host: `uv` holds D values per
    /// particle, in the order of `ids` (collective: if one rank's values are refused, every
    /// rank's are, and nothing changes anywhere). With Verlet the next step is a corrective
    /// Euler step (the previous step's state no longer belongs to this one).
    pub fn set_velocities(&mut self, uv: &[f64]) -> Result<()> {
        let n = self.s.len();
        let local = if uv.len() != D * n {
            Err(format!(
                "uv has {} values; this rank has {n} particles in {D}D: it needs {}",
                uv.len(),
                D * n
            ))
        } else if let Some(i) = uv.iter().position(|u| !u.is_finite()) {
            Err(format!(
                "uv[{i}] = {} (particle {}, component {}): must be a finite number",
                uv[i],
                self.ids[i / D] >> GHOST_BITS,
                i % D
            ))
        } else {
            Ok(())
        };
        if self.comm.max(if local.is_err() { 1.0 } else { 0.0 }) > 0.0 {
            return Err(HouleError::InvalidArgument(local.err().unwrap_or_else(
                || "another rank's velocities were refused; nothing changed".into(),
            )));
        }
        for (v, u) in self.s.v.iter_mut().zip(uv.chunks_exact(D)) {
            *v = Vect::<D>::from_column_slice(u);
        }
        self.verlet_prev_valid = false;
        self.halo_of_s.set(false);
        Ok(())
    }
}
