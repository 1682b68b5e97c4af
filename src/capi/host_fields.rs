//! Fields set by the host: houle_set_velocities (a host starts Houle from its own flow) and
//! houle_set_positions (a host places the particles itself).

use super::ffi::{Failure, boundary};
use super::{houle_sim, houle_status, sim_mut};

/// The host's buffer `ptr` of `len` doubles, named `name` in the messages.
///
/// # Safety
/// `ptr` is NULL or holds `len` readable doubles that outlive the returned slice.
unsafe fn host_values<'a>(ptr: *const f64, len: i64, name: &str) -> Result<&'a [f64], Failure> {
    if ptr.is_null() {
        return Err(Failure::new(
            houle_status::HOULE_ERR_NULL_ARGUMENT,
            format!("{name} is NULL"),
        ));
    }
    let n = usize::try_from(len).map_err(|_| {
        Failure::new(
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            format!("len = {len}: must be >= 0"),
        )
    })?;
    // SAFETY: the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// Sets the fluid particles' velocities (m/s) from the host buffer `uv` of `len` doubles,
/// laid out as houle_get_velocities gives them (dim values per particle, interleaved, in
/// houle_get_ids order; on an MPI simulation each rank gives its own particles'). Before
/// the first step or between steps; with the Verlet integrator the next step is a
/// corrective Euler step. The probe values are recomputed at the next probe call.
/// Errors, with the state unchanged: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT
/// (len < 0, len not particle_count * dim, a value that is NaN or infinite — the message
/// names its index, particle and component; on an MPI simulation every rank fails if one
/// rank's values are refused), HOULE_ERR_PANIC. Collective on an MPI simulation.
///
/// # Safety
/// `sim` is NULL or a live handle not used by another thread; `uv` is NULL or holds `len`
/// readable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_set_velocities(
    sim: *mut houle_sim,
    uv: *const f64,
    len: i64,
) -> houle_status {
    boundary("houle_set_velocities", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_mut(sim) }?;
        // SAFETY: the caller's contract: uv holds len readable doubles.
        let values = unsafe { host_values(uv, len, "uv") }?;
        h.mutate(|s| s.set_velocities(values))
    })
}

/// Sets the fluid particles' positions (m) from the host buffer `x` of `len` doubles, laid
/// out as houle_get_positions gives them (dim values per particle, interleaved, in
/// houle_get_ids order; on an MPI simulation each rank gives its own particles'). Before
/// the first step or between steps. A position must be inside the tank (a wall, an open
/// face or a corner counts as inside; along a periodic axis [min, max)), ahead of the
/// piston and not inside a plate. Each particle keeps its velocity and its density (moved
/// far from its depth, its pressure goes with it). A particle within dx/4 of a wall or a
/// plate adds a warning (houle_warning_count; a mirror wall or plate face expects its
/// first layer dx/2 from it), or
/// with `numerics.strict = true` is refused. On an MPI simulation a particle placed in
/// another rank's slab moves to that rank: call houle_particle_count and houle_get_ids
/// again. With the Verlet integrator the next step is a corrective Euler step.
/// Errors, with the state unchanged: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT
/// (len < 0, len not particle_count * dim, a value that is NaN or infinite, a position
/// outside the tank, behind the piston or inside a plate, a particle within dx/4 of a wall
/// or a plate with numerics.strict — the message names its index, the particle and why; on an MPI
/// simulation every rank fails if one rank's values are refused), HOULE_ERR_PANIC.
/// Collective on an MPI simulation.
///
/// # Safety
/// `sim` is NULL or a live handle not used by another thread; `x` is NULL or holds `len`
/// readable doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_set_positions(
    sim: *mut houle_sim,
    x: *const f64,
    len: i64,
) -> houle_status {
    boundary("houle_set_positions", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_mut(sim) }?;
        // SAFETY: the caller's contract: x holds len readable doubles.
        let values = unsafe { host_values(x, len, "x") }?;
        h.mutate(|s| s.set_positions(values))
    })
}
