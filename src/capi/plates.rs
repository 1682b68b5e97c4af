//! The plates as a host sees them: houle_plate_force, houle_plate_force_parts.

use super::ffi::{Failure, arg_str, boundary, out_ptr, write_out};
use super::{houle_sim, houle_status, sim_ref};
use std::ffi::c_char;

/// Writes the force on the plate called `name` (`[[plate]]`) at the current time
/// to `force[0..3]` (N per metre of span in 2D: x, y, and a zero third component) and its
/// moment about the plate's centre to `*moment` (N·m/m, counter-clockwise positive): the
/// faces' pressures, read just outside each face, integrated over the faces, plus on a
/// no-slip plate the viscous stress read at the same points (the `force` probe's columns;
/// the parts: houle_plate_force_parts). Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (not
/// UTF-8), HOULE_ERR_NOT_FOUND (the message lists the scene's plates), HOULE_ERR_PANIC;
/// the outputs are then untouched. Collective on an MPI simulation (the same name on every
/// rank): every rank gets the same values, bitwise, whatever the decomposition.
///
/// # Safety
/// `sim` is NULL or a live handle; `name` is NULL or NUL-terminated; `force` is NULL or
/// points to 3 writable doubles; `moment` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_plate_force(
    sim: *const houle_sim,
    name: *const c_char,
    force: *mut f64,
    moment: *mut f64,
) -> houle_status {
    boundary("houle_plate_force", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        let name = unsafe { arg_str(name, "name") }?;
        let (force, moment) = (out_ptr(force, "force")?, out_ptr(moment, "moment")?);
        let Some((f, m)) = h.sim.plate_force(name) else {
            return Err(not_found(&h.sim, name));
        };
        // SAFETY: checked by `out_ptr`; the caller's contract gives 3 doubles at `force`.
        unsafe {
            std::slice::from_raw_parts_mut(force, 3).copy_from_slice(&f);
            write_out(moment, m);
        }
        Ok(())
    })
}

/// The error for an unknown plate name, listing the scene's plates.
fn not_found(sim: &crate::Simulation, name: &str) -> Failure {
    let known = sim.plate_names();
    Failure::new(
        houle_status::HOULE_ERR_NOT_FOUND,
        if known.is_empty() {
            format!("no plate named `{name}`: the scene has no [[plate]]")
        } else {
            format!(
                "no plate named `{name}`; the scene's plates are: {}",
                known.join(", ")
            )
        },
    )
}

/// Writes the two parts of the force on the plate called `name` at the current time:
/// `pressure[0..3]`, the faces' pressures integrated (houle_plate_force's force on a slip
/// plate), and `viscous[0..3]`, the viscous stress μ (∇u + ∇uᵀ) n integrated over the faces
/// (zero on a slip plate; N/m in 2D, zero third components); their sum is
/// houle_plate_force's force. Errors as houle_plate_force's, the outputs then untouched.
/// Collective on an MPI simulation: the same values on every rank, bitwise, whatever the
/// decomposition.
///
/// # Safety
/// `sim` is NULL or a live handle; `name` is NULL or NUL-terminated; `pressure` and
/// `viscous` are NULL or point to 3 writable doubles each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_plate_force_parts(
    sim: *const houle_sim,
    name: *const c_char,
    pressure: *mut f64,
    viscous: *mut f64,
) -> houle_status {
    boundary("houle_plate_force_parts", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        let name = unsafe { arg_str(name, "name") }?;
        let (pressure, viscous) = (out_ptr(pressure, "pressure")?, out_ptr(viscous, "viscous")?);
        let Some([(p, _), (v, _)]) = h.sim.plate_force_parts(name) else {
            return Err(not_found(&h.sim, name));
        };
        // SAFETY: checked by `out_ptr`; the caller's contract gives 3 doubles at each.
        unsafe {
            std::slice::from_raw_parts_mut(pressure, 3).copy_from_slice(&p);
            std::slice::from_raw_parts_mut(viscous, 3).copy_from_slice(&v);
        }
        Ok(())
    })
}
