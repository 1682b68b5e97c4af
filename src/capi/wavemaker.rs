//! The wavemaker driven by the host: houle_set_wavemaker / houle_get_wavemaker.

use super::ffi::{Failure, boundary};
use super::{houle_sim, houle_status, sim_mut, sim_ref};

/// Sets the piston of a scene with `[wavemaker] motion = "host"` for the next step: it
/// stands at `displacement` (m, from its rest position) at the current time and moves at
/// `velocity` (m/s) through the next step (its stage positions follow from it). Call it
/// before each step: a step without one fails with HOULE_ERR_INVALID_ARGUMENT, state
/// unchanged. Errors, with the state unchanged: HOULE_ERR_NULL_ARGUMENT,
/// HOULE_ERR_INVALID_ARGUMENT (a scene without a wavemaker or whose motion is not "host",
/// a NaN or infinite value, a piston behind the tank's left end or at or past the first
/// particle; on an MPI simulation, values that differ between ranks — every rank gets the
/// error), HOULE_ERR_PANIC. Collective on an MPI simulation (the same values on every
/// rank).
///
/// # Safety
/// `sim` is NULL or a live handle not used by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_set_wavemaker(
    sim: *mut houle_sim,
    displacement: f64,
    velocity: f64,
) -> houle_status {
    boundary("houle_set_wavemaker", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_mut(sim) }?;
        h.mutate(|s| s.set_wavemaker(displacement, velocity))
    })
}

/// Reads the piston's displacement (m, from rest) and velocity (m/s) at the current time,
/// for any motion (for "host": the values set for the next step, or where the last step
/// left it). Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (a scene without
/// a wavemaker; the outputs are then untouched), HOULE_ERR_PANIC. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `displacement` and `velocity` are NULL or point to a
/// writable double each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_wavemaker(
    sim: *const houle_sim,
    displacement: *mut f64,
    velocity: *mut f64,
) -> houle_status {
    boundary("houle_get_wavemaker", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        if displacement.is_null() || velocity.is_null() {
            return Err(Failure::new(
                houle_status::HOULE_ERR_NULL_ARGUMENT,
                "displacement or velocity is NULL",
            ));
        }
        let Some((x, u)) = h.sim.wavemaker_motion() else {
            return Err(Failure::new(
                houle_status::HOULE_ERR_INVALID_ARGUMENT,
                "the scene has no [wavemaker]",
            ));
        };
        // SAFETY: both point to writable doubles (checked non-NULL above).
        unsafe {
            *displacement = x;
            *velocity = u;
        }
        Ok(())
    })
}

/// The in-run analysis `name` (`[[analysis]] kind = "reflection"`) from its samples so far:
/// the reflection coefficient `kr` = H_R / H_I and the incident and reflected wave heights
/// (m). Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (no analysis of that
/// name — the message lists the scene's —, fewer samples than one period of its window so
/// far; the outputs are then untouched), HOULE_ERR_PANIC. Not collective (every rank holds
/// the same samples).
///
/// # Safety
/// `sim` is NULL or a live handle; `name` is NULL or a NUL-terminated string; `kr`,
/// `h_incident` and `h_reflected` are NULL or point to a writable double each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_reflection(
    sim: *const houle_sim,
    name: *const std::ffi::c_char,
    kr: *mut f64,
    h_incident: *mut f64,
    h_reflected: *mut f64,
) -> houle_status {
    boundary("houle_reflection", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        let name = unsafe { super::ffi::arg_str(name, "name") }?;
        if kr.is_null() || h_incident.is_null() || h_reflected.is_null() {
            return Err(Failure::new(
                houle_status::HOULE_ERR_NULL_ARGUMENT,
                "kr, h_incident or h_reflected is NULL",
            ));
        }
        let r = h.sim.reflection(name).map_err(Failure::from)?;
        let s = r.separation;
        // SAFETY: the three point to writable doubles (checked non-NULL above).
        unsafe {
            *kr = s.reflection_coefficient();
            *h_incident = s.incident_height();
            *h_reflected = s.reflected_height();
        }
        Ok(())
    })
}
