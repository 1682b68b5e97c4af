//! The host's time loop: houle_step, houle_step_limited, houle_advance, and the clock and
//! state they leave (time, dt, end_time, step count, failure, dimension).

use super::ffi::{boundary, out_ptr, write_out};
use super::{houle_sim, houle_status, sim_mut, sim_ref};

/// Takes one adaptive time step (dt from the CFL, force and viscous limits) and writes
/// the step taken, in seconds, to `*dt_taken`.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_UNSTABLE (this step failed, or an earlier
/// one did: the state stays at the last good step), HOULE_ERR_PANIC.
/// Collective on an MPI simulation.
///
/// # Safety
/// `sim` is NULL or a live handle not used by another thread; `dt_taken` is NULL or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_step(sim: *mut houle_sim, dt_taken: *mut f64) -> houle_status {
    boundary("houle_step", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_mut(sim) }?;
        let out = out_ptr(dt_taken, "dt_taken")?;
        let dt = h.mutate(|s| s.step())?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, dt) };
        Ok(())
    })
}

/// Takes one adaptive time step of at most `dt_max` seconds (> 0) and writes the step
/// taken, in seconds, to `*dt_taken`: lets a host cap the step, e.g. to meet its own
/// coupling times. Errors as for houle_step, plus HOULE_ERR_INVALID_ARGUMENT for
/// dt_max <= 0 or NaN, or a dt_max that would not move the clock (t + dt_max == t; the
/// state is unchanged and the next step may go on). Collective on an MPI simulation.
///
/// # Safety
/// As for houle_step.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_step_limited(
    sim: *mut houle_sim,
    dt_max: f64,
    dt_taken: *mut f64,
) -> houle_status {
    boundary("houle_step_limited", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_mut(sim) }?;
        let out = out_ptr(dt_taken, "dt_taken")?;
        let dt = h.mutate(|s| s.step_limited(dt_max))?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, dt) };
        Ok(())
    })
}

/// Steps until the time `t_end` (s), landing on it exactly (the last step is shortened);
/// does nothing when t_end equals the current time.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (t_end not finite or
/// before the current time), HOULE_ERR_UNSTABLE (the state stays at the last good step,
/// between the current time and t_end: read houle_time), HOULE_ERR_PANIC.
/// Collective on an MPI simulation.
///
/// # Safety
/// `sim` is NULL or a live handle not used by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_advance(sim: *mut houle_sim, t_end: f64) -> houle_status {
    boundary("houle_advance", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_mut(sim) }?;
        h.mutate(|s| s.advance(t_end))
    })
}

/// Writes the current physical time (s) to `*t`. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `t` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_time(sim: *const houle_sim, t: *mut f64) -> houle_status {
    boundary("houle_time", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(t, "t")?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, h.sim.time()) };
        Ok(())
    })
}

/// Writes the last time step taken (s) to `*dt`; 0 before the first step. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `dt` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_dt(sim: *const houle_sim, dt: *mut f64) -> houle_status {
    boundary("houle_dt", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(dt, "dt")?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, h.sim.last_dt()) };
        Ok(())
    })
}

/// Writes the scene's end_time (s) to `*t_end`: where the scene's author meant the run to
/// stop. houle itself does not stop there; the host owns the time loop. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `t_end` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_end_time(sim: *const houle_sim, t_end: *mut f64) -> houle_status {
    boundary("houle_end_time", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(t_end, "t_end")?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, h.sim.scene().end_time) };
        Ok(())
    })
}

/// Writes the number of steps taken so far to `*steps`. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `steps` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_step_count(sim: *const houle_sim, steps: *mut i64) -> houle_status {
    boundary("houle_step_count", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(steps, "steps")?;
        let n = i64::try_from(h.sim.stats().steps).unwrap_or(i64::MAX);
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, n) };
        Ok(())
    })
}

/// Writes 1 to `*failed` when an instability stopped the simulation (every later step
/// fails with HOULE_ERR_UNSTABLE), else 0. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `failed` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_has_failed(sim: *const houle_sim, failed: *mut i32) -> houle_status {
    boundary("houle_has_failed", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(failed, "failed")?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, i32::from(h.sim.has_failed())) };
        Ok(())
    })
}

/// Writes the number of space dimensions of the scene (2 or 3) to `*dim`. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `dim` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_dim(sim: *const houle_sim, dim: *mut i32) -> houle_status {
    boundary("houle_dim", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(dim, "dim")?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, h.sim.dim() as i32) };
        Ok(())
    })
}
