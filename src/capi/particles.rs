//! The particles' fields as a host reads them: houle_particle_count and houle_get_*
//! (positions, velocities, densities, ids, pressures, vorticity).

use super::ffi::{boundary, copy_to_buffer, out_ptr, write_out};
use super::{houle_sim, houle_status, sim_ref};

/// Writes the number of fluid particles to `*n` (this rank's, on an MPI simulation; ghost
/// particles are not counted). It can change from one step to the next once particles
/// migrate between ranks: size field buffers after the last step. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `n` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_particle_count(sim: *const houle_sim, n: *mut i64) -> houle_status {
    boundary("houle_particle_count", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let out = out_ptr(n, "n")?;
        // SAFETY: checked by out_ptr.
        unsafe { write_out(out, h.sim.particle_count() as i64) };
        Ok(())
    })
}

/// Copies the fluid particles' positions (m) into the host-owned buffer `xy` of `len`
/// doubles: dim values per particle, interleaved (x0, y0, x1, y1, ... in 2D), in the
/// engine's storage order (which changes when particles are reordered). Needs
/// len >= particle_count * dim; a longer buffer keeps its extra values.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (len < 0),
/// HOULE_ERR_BUFFER_TOO_SHORT (nothing written). This rank's particles; not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `xy` is NULL or holds `len` writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_positions(
    sim: *const houle_sim,
    xy: *mut f64,
    len: i64,
) -> houle_status {
    boundary("houle_get_positions", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&h.sim.positions(), xy, len, "xy", "particle_count * dim") }
    })
}

/// Copies the fluid particles' velocities (m/s) into the host-owned buffer `uv` of `len`
/// doubles, laid out as for houle_get_positions (same particle order). Needs
/// len >= particle_count * dim. Errors as for houle_get_positions. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `uv` is NULL or holds `len` writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_velocities(
    sim: *const houle_sim,
    uv: *mut f64,
    len: i64,
) -> houle_status {
    boundary("houle_get_velocities", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&h.sim.velocities(), uv, len, "uv", "particle_count * dim") }
    })
}

/// Copies the fluid particles' densities (kg/m^3) into the host-owned buffer `rho` of
/// `len` doubles, one per particle, in the order of houle_get_positions. Needs
/// len >= particle_count. Errors as for houle_get_positions. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `rho` is NULL or holds `len` writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_densities(
    sim: *const houle_sim,
    rho: *mut f64,
    len: i64,
) -> houle_status {
    boundary("houle_get_densities", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&h.sim.densities(), rho, len, "rho", "particle_count") }
    })
}

/// Copies the fluid particles' global ids (0-based, in the order the scene's fluid boxes
/// create them; the same particle has the same id on any rank and for any number of ranks)
/// into the host-owned buffer `ids` of `len` integers, in the order of houle_get_positions.
/// Needs len >= particle_count. Errors as for houle_get_positions. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `ids` is NULL or holds `len` writable integers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_ids(
    sim: *const houle_sim,
    ids: *mut i64,
    len: i64,
) -> houle_status {
    boundary("houle_get_ids", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let v: Vec<i64> = h.sim.ids().iter().map(|&i| i as i64).collect();
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&v, ids, len, "ids", "particle_count") }
    })
}

/// Copies the fluid particles' pressures (Pa, from the equation of state) into the
/// host-owned buffer `p` of `len` doubles, one per particle, in the order of
/// houle_get_positions. Needs len >= particle_count. Errors as for houle_get_positions.
/// Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `p` is NULL or holds `len` writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_pressures(
    sim: *const houle_sim,
    p: *mut f64,
    len: i64,
) -> houle_status {
    boundary("houle_get_pressures", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&h.sim.pressures(), p, len, "p", "particle_count") }
    })
}

/// Copies the vorticity ω = ∇ × u of the fluid particles (1/s; the finite particle method,
/// docs/SCENE.md, "Vorticity") into the host-owned buffer `w` of `len` doubles: 1 value per
/// particle in 2D (ω_z, counter-clockwise positive), 3 in 3D (interleaved), in the order
/// of houle_get_positions; 0 for a particle with too few neighbours to define a gradient.
/// Computed on each call (one pass over the neighbours). Needs len >= particle_count in
/// 2D, particle_count * 3 in 3D. Errors as for houle_get_positions. Collective on an MPI
/// simulation (the neighbours across a slab boundary are exchanged).
///
/// # Safety
/// `sim` is NULL or a live handle; `w` is NULL or holds `len` writable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_vorticity(
    sim: *const houle_sim,
    w: *mut f64,
    len: i64,
) -> houle_status {
    boundary("houle_get_vorticity", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let need = if h.sim.dim() == 2 {
            "particle_count"
        } else {
            "particle_count * 3"
        };
        // every rank computes before any checks its buffer: a bad buffer on one rank
        // leaves no other waiting
        let values = h.sim.vorticity();
        // SAFETY: the caller's contract.
        unsafe { copy_to_buffer(&values, w, len, "w", need) }
    })
}
