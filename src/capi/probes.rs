//! The scene's probes as a host reads them: houle_probe_count, houle_probe_index,
//! houle_probe_name, houle_probe, houle_probe_by_index, houle_get_probe_values.

use super::ffi::{arg_str, boundary, copy_to_buffer, out_ptr, write_out};
use super::{houle_sim, houle_status, sim_ref};
use std::ffi::c_char;

/// Writes the number of probes of the scene to `*n`. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `n` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_probe_count(sim: *const houle_sim, n: *mut i32) -> houle_status {
    boundary("houle_probe_count", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(n, "n")?;
        let count = i32::try_from(h.sim.probe_names().len()).unwrap_or(i32::MAX);
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, count) };
        Ok(())
    })
}

/// Writes the index (0-based, in scene order) of the probe called `name` to `*index`.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (not UTF-8),
/// HOULE_ERR_NOT_FOUND (the message lists the scene's probes). Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `name` is NULL or NUL-terminated; `index` is NULL or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_probe_index(
    sim: *const houle_sim,
    name: *const c_char,
    index: *mut i32,
) -> houle_status {
    boundary("houle_probe_index", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        let name = unsafe { arg_str(name, "name") }?;
        let out = out_ptr(index, "index")?;
        let i = h.probe_by_name(name)?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, i as i32) };
        Ok(())
    })
}

/// Copies the name of the probe at `index` (0-based) into the host-owned buffer `name` of
/// `len` bytes, NUL-terminated. Needs len >= strlen(name) + 1.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (index out of range,
/// len < 0), HOULE_ERR_BUFFER_TOO_SHORT (nothing written). Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `name` is NULL or holds `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_probe_name(
    sim: *const houle_sim,
    index: i32,
    name: *mut c_char,
    len: i64,
) -> houle_status {
    boundary("houle_probe_name", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let i = h.probe_at(index)?;
        let mut bytes: Vec<c_char> = h.sim.probe_names()[i]
            .bytes()
            .map(|b| b as c_char)
            .collect();
        bytes.push(0);
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&bytes, name, len, "name", "the name's length + 1") }
    })
}

/// Writes the value of the probe called `name` at the current time to `*value`: pressure
/// probes in Pa, front in m (largest x of the fluid), elevation in m above the tank
/// bottom, velocity components in m/s. A probe is one column of probes.csv: an array of
/// gauges and a velocity probe give several (`g_0`, `g_1`, ...; `u_u`, `u_v`). The probes
/// are evaluated once per state (the first probe call after a step
/// evaluates all of them), so reading several probes costs one evaluation.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (not UTF-8),
/// HOULE_ERR_NOT_FOUND. Collective on an MPI simulation: the first probe call after a change of state
/// computes every probe on the rank that owns it and reduces over ranks, so that every
/// rank gets the same values.
///
/// # Safety
/// `sim` is NULL or a live handle; `name` is NULL or NUL-terminated; `value` is NULL or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_probe(
    sim: *const houle_sim,
    name: *const c_char,
    value: *mut f64,
) -> houle_status {
    boundary("houle_probe", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        let name = unsafe { arg_str(name, "name") }?;
        let out = out_ptr(value, "value")?;
        let i = h.probe_by_name(name)?;
        let v = h.probe_value(i);
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, v) };
        Ok(())
    })
}

/// Writes the value of the probe at `index` (0-based, from houle_probe_index) at the
/// current time to `*value`; units as for houle_probe.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (index out of range).
/// Collective on an MPI simulation.
///
/// # Safety
/// `sim` is NULL or a live handle; `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_probe_by_index(
    sim: *const houle_sim,
    index: i32,
    value: *mut f64,
) -> houle_status {
    boundary("houle_probe_by_index", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(value, "value")?;
        let i = h.probe_at(index)?;
        let v = h.probe_value(i);
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, v) };
        Ok(())
    })
}

/// Copies the values of all probes at the current time, in scene order, into the
/// host-owned buffer `values` of `len` doubles; units as for houle_probe. Needs
/// len >= probe_count. Errors as for houle_get_positions. Collective on an MPI simulation.
///
/// # Safety
/// `sim` is NULL or a live handle; `values` is NULL or holds `len` writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_probe_values(
    sim: *const houle_sim,
    values: *mut f64,
    len: i64,
) -> houle_status {
    boundary("houle_get_probe_values", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&h.probe_values(), values, len, "values", "probe_count") }
    })
}
