//! The plates as a host sees them: houle_plate_force.

use super::ffi::{Failure, arg_str, boundary, out_ptr, write_out};
use super::{houle_sim, houle_status, sim_ref};
use std::ffi::c_char;

/// Writes the pressure force on the plate called `name` (`[[plate]]`) at the current time
/// to `force[0..3]` (N per metre of span in 2D: x, y, and a zero third component) and its
/// moment about the plate's centre to `*moment` (N·m/m, counter-clockwise positive): the
/// faces' pressures, read just outside each face, integrated over the faces (the `force`
/// probe's columns). Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (not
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
            let known = h.sim.plate_names();
            return Err(Failure::new(
                houle_status::HOULE_ERR_NOT_FOUND,
                if known.is_empty() {
                    format!("no plate named `{name}`: the scene has no [[plate]]")
                } else {
                    format!(
                        "no plate named `{name}`; the scene's plates are: {}",
                        known.join(", ")
                    )
                },
            ));
        };
        // SAFETY: checked by `out_ptr`; the caller's contract gives 3 doubles at `force`.
        unsafe {
            std::slice::from_raw_parts_mut(force, 3).copy_from_slice(&f);
            write_out(moment, m);
        }
        Ok(())
    })
}
