//! Creating and releasing a simulation: houle_create*, serial and over MPI, the slabs a
//! host may impose (houle_set_slab, houle_get_slab), and houle_destroy.

#[cfg(not(feature = "mpi"))]
use super::ffi::Failure;
use super::ffi::{Outcome, arg_str, boundary, out_ptr, write_out};
use super::{hand_out, houle_sim, houle_status, init_threads, sim_mut, sim_ref};
use crate::simulation::Simulation;
use std::ffi::c_char;

/// Creates a simulation from the scene file at `scene_path` (TOML, SI units; see
/// docs/SCENE.md): reads and validates the scene and builds the particles at time 0.
/// On success `*out` receives a new handle, owned by the caller, to be released with
/// houle_destroy. On failure `*out` is left unchanged.
/// Errors: HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT (path not UTF-8),
/// HOULE_ERR_IO (unreadable file), HOULE_ERR_SCENE (malformed or impossible scene).
/// The first create sizes the thread pool from HOULE_NUM_THREADS (else
/// RAYON_NUM_THREADS, else all cores). Not collective (serial); see houle_create_mpi.
///
/// # Safety
/// `scene_path` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_create(
    scene_path: *const c_char,
    out: *mut *mut houle_sim,
) -> houle_status {
    boundary("houle_create", || {
        // SAFETY: the caller's contract.
        let path = unsafe { arg_str(scene_path, "scene_path") }?;
        let out = out_ptr(out, "out")?;
        init_threads();
        let sim = Simulation::from_file(path)?;
        // SAFETY: checked by out_ptr.
        unsafe { hand_out(sim, out) };
        Ok(())
    })
}

/// Creates a simulation from the text of a scene (`scene_toml`, the content of a scene
/// file). Ownership, errors and collectiveness as for houle_create (no HOULE_ERR_IO).
///
/// # Safety
/// `scene_toml` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_create_from_toml(
    scene_toml: *const c_char,
    out: *mut *mut houle_sim,
) -> houle_status {
    boundary("houle_create_from_toml", || {
        // SAFETY: the caller's contract.
        let text = unsafe { arg_str(scene_toml, "scene_toml") }?;
        let out = out_ptr(out, "out")?;
        init_threads();
        let sim = Simulation::from_toml_str(text)?;
        // SAFETY: checked by out_ptr.
        unsafe { hand_out(sim, out) };
        Ok(())
    })
}

/// Creates a simulation decomposed into slabs along x over the ranks of an MPI
/// communicator, from the scene file at `scene_path`, which every rank reads itself.
/// `comm` is the communicator's Fortran handle: C hosts pass `MPI_Comm_c2f(c)`, Fortran
/// hosts an integer communicator or `comm%MPI_VAL` (mpi_f08). Houle duplicates the
/// communicator and never calls MPI_Init or MPI_Finalize; the host must have initialised
/// MPI with MPI_Init_thread at MPI_THREAD_FUNNELED or higher (Houle runs its own threads
/// in each rank, and only the calling thread talks to MPI). Slabs start with equal
/// particle counts and are rebalanced every parallel.rebalance_interval steps.
/// Results do not depend on the number of ranks: states and probes are bitwise those of
/// a serial run.
/// Errors, on every rank alike: HOULE_ERR_MPI (MPI not initialised or already finalised,
/// thread level below MPI_THREAD_FUNNELED, comm is MPI_COMM_NULL or not a valid handle,
/// the scene could not be read on some other rank, the ranks read different scenes, or a
/// library built without the Cargo feature `mpi` / CMake HOULE_WITH_MPI); on the rank that
/// failed to read it, HOULE_ERR_IO or HOULE_ERR_SCENE as for houle_create;
/// HOULE_ERR_NULL_ARGUMENT; HOULE_ERR_INVALID_ARGUMENT (path not UTF-8).
/// Collective over comm.
///
/// # Safety
/// `scene_path` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_create_mpi(
    scene_path: *const c_char,
    comm: i32,
    out: *mut *mut houle_sim,
) -> houle_status {
    boundary("houle_create_mpi", || {
        init_threads();
        // every local check first, then one agreement over the ranks (no rank may leave
        // before a collective the others enter)
        let local = (|| {
            // SAFETY: the caller's contract.
            let path = unsafe { arg_str(scene_path, "scene_path") }?;
            out_ptr(out, "out")?;
            Ok(crate::Scene::read_file(path)?)
        })();
        create_mpi_common(comm, local, out)
    })
}

/// Creates an MPI simulation from the text of a scene (`scene_toml`, the same on every
/// rank). Everything else as for houle_create_mpi (no HOULE_ERR_IO). Collective over comm.
///
/// # Safety
/// `scene_toml` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_create_mpi_from_toml(
    scene_toml: *const c_char,
    comm: i32,
    out: *mut *mut houle_sim,
) -> houle_status {
    boundary("houle_create_mpi_from_toml", || {
        init_threads();
        let local = (|| {
            // SAFETY: the caller's contract.
            let text = unsafe { arg_str(scene_toml, "scene_toml") }?;
            out_ptr(out, "out")?;
            let scene = crate::Scene::from_toml_str(text)?;
            Ok((text.to_string(), scene))
        })();
        create_mpi_common(comm, local, out)
    })
}

#[cfg(feature = "mpi")]
fn create_mpi_common(
    comm: i32,
    local: Outcome<(String, crate::Scene)>,
    out: *mut *mut houle_sim,
) -> Outcome<()> {
    let sim = Simulation::create_mpi(comm, local)?;
    let out = out_ptr(out, "out")?;
    // SAFETY: checked by out_ptr.
    unsafe { hand_out(sim, out) };
    Ok(())
}

#[cfg(not(feature = "mpi"))]
fn create_mpi_common(
    _comm: i32,
    local: Outcome<(String, crate::Scene)>,
    _out: *mut *mut houle_sim,
) -> Outcome<()> {
    local?;
    Err(Failure::new(
        houle_status::HOULE_ERR_MPI,
        "this libhoule was built without MPI: rebuild with the Cargo feature `mpi` \
         (CMake -DHOULE_WITH_MPI=ON)",
    ))
}

/// Imposes this rank's slab [x_lo, x_hi) along x, for hosts with their own decomposition.
/// In rank order the slabs must tile the tank: rank r's x_hi equals rank r+1's x_lo,
/// x_lo < x_hi, rank 0's x_lo is at or below the tank's minimum x and the last rank's x_hi
/// at or above its maximum (particles beyond the outer bounds belong to the outer slabs).
/// Particles move to their new owners at once; afterwards Houle keeps these bounds and
/// does not rebalance. Results stay bitwise those of a serial run. On a serial simulation
/// the one slab must cover the tank.
/// Errors, on every rank alike (every rank checks all the bounds):
/// HOULE_ERR_INVALID_ARGUMENT (the slabs do not tile the tank; the message lists them),
/// HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_PANIC.
/// Collective on an MPI simulation.
///
/// # Safety
/// `sim` is NULL or a live handle not used by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_set_slab(sim: *mut houle_sim, x_lo: f64, x_hi: f64) -> houle_status {
    boundary("houle_set_slab", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_mut(sim) }?;
        h.mutate(|s| s.set_slab(x_lo, x_hi))
    })
}

/// Writes this rank's current slab bounds to `*x_lo` and `*x_hi` (m, along x): set by
/// houle_set_slab, else chosen by Houle (they move at each rebalance). Rank 0's x_lo is
/// the tank's minimum x and the last rank's x_hi its maximum unless the host set others.
/// A serial simulation has one slab, the tank. Not collective.
///
/// # Safety
/// `sim` is NULL or a live handle; `x_lo`, `x_hi` are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_get_slab(
    sim: *const houle_sim,
    x_lo: *mut f64,
    x_hi: *mut f64,
) -> houle_status {
    boundary("houle_get_slab", || {
        // SAFETY: the caller's contract.
        let h = unsafe { sim_ref(sim) }?;
        let lo = out_ptr(x_lo, "x_lo")?;
        let hi = out_ptr(x_hi, "x_hi")?;
        let (a, b) = h.sim.slab();
        // SAFETY: checked by out_ptr.
        unsafe {
            write_out(lo, a);
            write_out(hi, b);
        }
        Ok(())
    })
}

/// Releases a simulation and everything it owns. NULL is a no-op. The handle must not be
/// used afterwards. Collective on an MPI simulation (it frees the duplicated communicator:
/// destroy before MPI_Finalize).
///
/// # Safety
/// `sim` is NULL or a live handle from houle_create*, not used by any other thread, and
/// not destroyed before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn houle_destroy(sim: *mut houle_sim) {
    let _ = boundary("houle_destroy", || {
        if !sim.is_null() {
            // SAFETY: a live handle from Box::into_raw, by the caller's contract.
            drop(unsafe { Box::from_raw(sim) });
        }
        Ok(())
    });
}
