//! Warnings a simulation found at creation: valid but doubtful scene values (an absurd
//! gravity, a run that needs more than 10⁷ steps, more than 10⁷ probe rows; docs/SCENE.md,
//! "Limits"). They never change the physics.

use super::ffi::{Failure, boundary, copy_to_buffer, out_ptr, write_out};
use super::{houle_sim, houle_status, sim_ref};
use std::ffi::c_char;

/// Writes the number of warnings of the simulation to `*n` (0 when there are none): those
/// found at creation, then those a step adds (the count only grows). Not collective (every
/// rank has the same warnings).
///
/// # Safety
/// `sim` is NULL or a live handle; `n` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_warning_count(sim: *const houle_sim, n: *mut i32) -> houle_status {
    boundary("houle_warning_count", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(n, "n")?;
        let count = i32::try_from(h.sim.warnings().len()).unwrap_or(i32::MAX);
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, count) };
        Ok(())
    })
}

/// Copies warning `index` (0-based, 0 to houle_warning_count - 1) into `buf` as a
/// NUL-terminated UTF-8 string; `len` is the size of `buf` in bytes.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (index out of range,
/// len < 0), HOULE_ERR_BUFFER_TOO_SHORT (nothing written; the message gives the size
/// needed). Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `buf` is NULL or holds `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_warning_message(
    sim: *const houle_sim,
    index: i32,
    buf: *mut c_char,
    len: i64,
) -> houle_status {
    boundary("houle_warning_message", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let all = h.sim.warnings();
        let w = usize::try_from(index)
            .ok()
            .and_then(|i| all.get(i))
            .ok_or_else(|| {
                Failure::new(
                    houle_status::HOULE_ERR_INVALID_ARGUMENT,
                    format!(
                        "warning index {index} is out of range: the simulation has {} warnings \
                         (indices 0 to n-1)",
                        all.len()
                    ),
                )
            })?;
        let mut bytes: Vec<c_char> = w.bytes().map(|b| b as c_char).collect();
        bytes.push(0);
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&bytes, buf, len, "buf", "the message's length + 1") }
    })
}
