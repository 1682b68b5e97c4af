//! The C ABI: the only `extern "C"` code of the crate.
//!
//! Conventions, the same for every function (they are repeated in `include/houle.h`, which
//! cbindgen generates from this file; `tests/header.rs` keeps the two in sync):
//! - a call returns a [`houle_status`]; `HOULE_OK` (0) is success, every other value names
//!   one kind of failure and comes with a message from [`houle_last_error_message`];
//! - outputs (pointers written by the call) are written only on success;
//! - every pointer argument must be non-NULL (a NULL gives `HOULE_ERR_NULL_ARGUMENT`), except
//!   the handle given to [`houle_destroy`];
//! - a buffer is followed by its length in elements; a buffer that is too short gives
//!   `HOULE_ERR_BUFFER_TOO_SHORT` and is left untouched;
//! - strings from the host are NUL-terminated UTF-8;
//! - a panic never crosses the boundary: it gives `HOULE_ERR_PANIC`.

#![allow(non_camel_case_types)]

mod checkpoint;
mod ffi;
mod host_fields;
mod plates;
mod warnings;
mod wavemaker;

pub use checkpoint::{houle_load, houle_load_mpi, houle_save};
pub use host_fields::{houle_set_positions, houle_set_velocities};
pub use plates::houle_plate_force;
pub use warnings::{houle_warning_count, houle_warning_message};
pub use wavemaker::{houle_get_wavemaker, houle_reflection, houle_set_wavemaker};

use crate::simulation::Simulation;
use ffi::{
    Failure, Outcome, arg_mut, arg_ref, arg_str, boundary, copy_to_buffer, out_ptr, write_out,
};
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::{Mutex, Once};

/// What a call to houle did. 0 is success; each other value names one kind of failure.
/// Values are never reused: a new kind of failure gets a new number.
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum houle_status {
    /// Success.
    HOULE_OK = 0,
    /// A pointer argument that must not be NULL was NULL.
    HOULE_ERR_NULL_ARGUMENT = 1,
    /// An argument is out of range (a negative length, an index past the end, a time
    /// before the current time, a string that is not UTF-8, ...).
    HOULE_ERR_INVALID_ARGUMENT = 2,
    /// The scene is malformed (TOML syntax, unknown key, missing key) or describes
    /// something impossible (dx <= 0, a fluid box outside the tank, ...); the message
    /// names the key.
    HOULE_ERR_SCENE = 3,
    /// A file could not be read or written.
    HOULE_ERR_IO = 4,
    /// The simulation became unstable (non-finite state, density drift past
    /// numerics.density_drift_limit, or a time step that collapsed below 1e-9 h / c0 or
    /// could not move the clock). The state stays at the last good step; every
    /// later step or advance on the same handle fails with this status too.
    HOULE_ERR_UNSTABLE = 5,
    /// The parallel layer (MPI) failed.
    HOULE_ERR_MPI = 6,
    /// An internal error (a Rust panic) was caught at the boundary. Please report it.
    /// A handle whose step or advance panicked can only be destroyed.
    HOULE_ERR_PANIC = 7,
    /// A host buffer is shorter than the data to copy; nothing was written.
    HOULE_ERR_BUFFER_TOO_SHORT = 8,
    /// No probe has the given name.
    HOULE_ERR_NOT_FOUND = 9,
}

impl houle_status {
    const ALL: [houle_status; 10] = [
        houle_status::HOULE_OK,
        houle_status::HOULE_ERR_NULL_ARGUMENT,
        houle_status::HOULE_ERR_INVALID_ARGUMENT,
        houle_status::HOULE_ERR_SCENE,
        houle_status::HOULE_ERR_IO,
        houle_status::HOULE_ERR_UNSTABLE,
        houle_status::HOULE_ERR_MPI,
        houle_status::HOULE_ERR_PANIC,
        houle_status::HOULE_ERR_BUFFER_TOO_SHORT,
        houle_status::HOULE_ERR_NOT_FOUND,
    ];

    /// The enumerator's name, as a C string.
    fn name(self) -> &'static CStr {
        match self {
            houle_status::HOULE_OK => c"HOULE_OK",
            houle_status::HOULE_ERR_NULL_ARGUMENT => c"HOULE_ERR_NULL_ARGUMENT",
            houle_status::HOULE_ERR_INVALID_ARGUMENT => c"HOULE_ERR_INVALID_ARGUMENT",
            houle_status::HOULE_ERR_SCENE => c"HOULE_ERR_SCENE",
            houle_status::HOULE_ERR_IO => c"HOULE_ERR_IO",
            houle_status::HOULE_ERR_UNSTABLE => c"HOULE_ERR_UNSTABLE",
            houle_status::HOULE_ERR_MPI => c"HOULE_ERR_MPI",
            houle_status::HOULE_ERR_PANIC => c"HOULE_ERR_PANIC",
            houle_status::HOULE_ERR_BUFFER_TOO_SHORT => c"HOULE_ERR_BUFFER_TOO_SHORT",
            houle_status::HOULE_ERR_NOT_FOUND => c"HOULE_ERR_NOT_FOUND",
        }
    }
}

/// An integer holding a `houle_status` value, or any other value (as a host may pass).
/// In the header it is `houle_status` itself (see cbindgen.toml).
pub type houle_status_code = i32;

/// A simulation: the particles, the scene and the time. Opaque; created by houle_create
/// or houle_create_from_toml, released by houle_destroy. A handle may be moved between
/// threads, but must not be used by two threads at once.
pub struct houle_sim {
    sim: Simulation,
    /// Probe values at the current state; cleared by every call that changes the state.
    probes: Mutex<Option<Vec<f64>>>,
    /// Set when a step or advance panicked: the state is then unknown.
    poisoned: bool,
}

// A handle may move between threads (documented in the header): keep it Send.
const _: () = {
    const fn assert_send<T: Send>() {}
    assert_send::<houle_sim>();
};

impl houle_sim {
    fn new(sim: Simulation) -> houle_sim {
        houle_sim {
            sim,
            probes: Mutex::new(None),
            poisoned: false,
        }
    }

    fn check(&self) -> Outcome<&houle_sim> {
        if self.poisoned {
            Err(Failure::new(
                houle_status::HOULE_ERR_PANIC,
                "an earlier step or advance on this handle panicked; its state is unknown, \
                 so the handle can only be destroyed",
            ))
        } else {
            Ok(self)
        }
    }

    /// Runs `f`, which changes the state: clears the probe cache, and poisons the handle
    /// if `f` panics.
    fn mutate<T>(&mut self, f: impl FnOnce(&mut Simulation) -> crate::Result<T>) -> Outcome<T> {
        self.check()?;
        *self.probes.get_mut().unwrap_or_else(|e| e.into_inner()) = None;
        match catch_unwind(AssertUnwindSafe(|| f(&mut self.sim))) {
            Ok(r) => r.map_err(Failure::from),
            Err(payload) => {
                self.poisoned = true;
                resume_unwind(payload)
            }
        }
    }

    /// Probe values at the current state, in scene order (computed once per state).
    fn probe_values(&self) -> Vec<f64> {
        let mut cache = self.probes.lock().unwrap_or_else(|e| e.into_inner());
        cache.get_or_insert_with(|| self.sim.probe_values()).clone()
    }

    fn probe_value(&self, index: usize) -> f64 {
        let mut cache = self.probes.lock().unwrap_or_else(|e| e.into_inner());
        cache.get_or_insert_with(|| self.sim.probe_values())[index]
    }

    fn probe_by_name(&self, name: &str) -> Outcome<usize> {
        self.sim.probe_index(name).ok_or_else(|| {
            let known = self.sim.probe_names();
            Failure::new(
                houle_status::HOULE_ERR_NOT_FOUND,
                if known.is_empty() {
                    format!("no probe named `{name}`: the scene has no probes")
                } else {
                    format!(
                        "no probe named `{name}`; the scene's probes are: {}",
                        known.join(", ")
                    )
                },
            )
        })
    }

    fn probe_at(&self, index: i32) -> Outcome<usize> {
        let n = self.sim.probe_names().len();
        usize::try_from(index)
            .ok()
            .filter(|i| *i < n)
            .ok_or_else(|| {
                Failure::new(
                    houle_status::HOULE_ERR_INVALID_ARGUMENT,
                    format!("probe index {index} is out of range: the scene has {n} probes (indices 0 to n-1)"),
                )
            })
    }
}

/// # Safety
/// `sim` is NULL or a live handle from houle_create*.
unsafe fn sim_ref<'a>(sim: *const houle_sim) -> Outcome<&'a houle_sim> {
    // SAFETY: the caller's contract.
    unsafe { arg_ref(sim, "sim") }?.check()
}

/// # Safety
/// `sim` is NULL or a live handle from houle_create* that nothing else uses.
unsafe fn sim_mut<'a>(sim: *mut houle_sim) -> Outcome<&'a mut houle_sim> {
    // SAFETY: the caller's contract.
    unsafe { arg_mut(sim, "sim") }
}

/// Sizes rayon's global pool from HOULE_NUM_THREADS, once, before the first simulation.
fn init_threads() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let n = std::env::var("HOULE_NUM_THREADS")
            .ok()
            .and_then(|v| v.trim().parse::<usize>().ok())
            .filter(|n| *n > 0);
        if let Some(n) = n {
            // Fails only when the pool already exists (the host built it): keep that one.
            let _ = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build_global();
        }
    });
}

/// Boxes `sim` and hands it to the host through `out`.
///
/// # Safety
/// `out` passed `out_ptr`.
unsafe fn hand_out(sim: Simulation, out: *mut *mut houle_sim) {
    let handle = Box::into_raw(Box::new(houle_sim::new(sim)));
    // SAFETY: the caller's contract.
    unsafe { write_out(out, handle) };
}

const VERSION: &CStr =
    match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(v) => v,
        Err(_) => panic!("the package version contains a NUL"),
    };

/// The library's version, "MAJOR.MINOR.PATCH" (the same as HOULE_VERSION_STRING for the
/// header the library was built with). A static string: never NULL, never free it.
/// Not collective.
#[unsafe(no_mangle)]
pub extern "C" fn houle_version() -> *const c_char {
    catch_unwind(|| VERSION.as_ptr()).unwrap_or(c"".as_ptr())
}

/// The name of a status ("HOULE_OK", "HOULE_ERR_SCENE", ...), or "HOULE_UNKNOWN_STATUS"
/// for a value that is not a houle_status. A static string: never NULL, never free it.
/// Not collective.
#[unsafe(no_mangle)]
pub extern "C" fn houle_status_name(status: houle_status_code) -> *const c_char {
    catch_unwind(|| {
        houle_status::ALL
            .iter()
            .find(|s| **s as i32 == status)
            .map_or(c"HOULE_UNKNOWN_STATUS".as_ptr(), |s| s.name().as_ptr())
    })
    .unwrap_or(c"HOULE_UNKNOWN_STATUS".as_ptr())
}

/// The message of the last failed call on the calling thread, naming the function and
/// the problem ("houle_create: I/O error: cannot read scene file ..."); "" when no call
/// has failed on this thread. Successful calls leave it unchanged. Never NULL. The string
/// belongs to houle: do not free it; it stays valid until the next failing call on the
/// same thread (copy it to keep it). Not collective.
#[unsafe(no_mangle)]
pub extern "C" fn houle_last_error_message() -> *const c_char {
    catch_unwind(ffi::last_error_ptr).unwrap_or(c"".as_ptr())
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_names_are_the_enumerators() {
        for s in houle_status::ALL {
            let name = unsafe { CStr::from_ptr(houle_status_name(s as i32)) };
            assert_eq!(name.to_str().unwrap(), format!("{s:?}"));
        }
        let unknown = unsafe { CStr::from_ptr(houle_status_name(1000)) };
        assert_eq!(unknown.to_str().unwrap(), "HOULE_UNKNOWN_STATUS");
    }

    #[test]
    fn status_values_are_distinct_and_dense() {
        for (i, s) in houle_status::ALL.iter().enumerate() {
            assert_eq!(*s as i32, i as i32);
        }
    }

    const SMALL: &str = "dim = 2\nend_time = 1.0\n[fluid]\ngravity = [0.0, -9.81]\n\
        reference_depth = 0.2\n[numerics]\ndx = 0.05\n[tank]\nmin = [0.0, 0.0]\n\
        max = [1.0, 0.5]\n[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [0.2, 0.2]\n";

    #[test]
    fn a_panic_in_a_step_poisons_the_handle() {
        let sim = Simulation::from_toml_str(SMALL).unwrap();
        let handle = Box::into_raw(Box::new(houle_sim::new(sim)));
        let s = boundary("houle_test_step", || {
            // SAFETY: a live handle.
            let h = unsafe { sim_mut(handle) }?;
            h.mutate(|_| -> crate::Result<()> { panic!("injected") })
        });
        assert_eq!(s, houle_status::HOULE_ERR_PANIC);
        let mut t = -1.0;
        // SAFETY: a live handle and a valid out-pointer.
        assert_eq!(
            unsafe { houle_time(handle, &mut t) },
            houle_status::HOULE_ERR_PANIC
        );
        assert_eq!(t, -1.0);
        let mut dt = -1.0;
        // SAFETY: as above.
        assert_eq!(
            unsafe { houle_step(handle, &mut dt) },
            houle_status::HOULE_ERR_PANIC
        );
        let m = unsafe { CStr::from_ptr(houle_last_error_message()) };
        assert!(m.to_str().unwrap().contains("can only be destroyed"));
        // SAFETY: destroying is still allowed.
        unsafe { houle_destroy(handle) };
    }

    #[test]
    fn probe_values_are_cached_per_state() {
        let sim = Simulation::from_toml_str(&format!(
            "{SMALL}[[probe]]\nname = \"front\"\nkind = \"front\"\n"
        ))
        .unwrap();
        let mut h = houle_sim::new(sim);
        let before = h.probe_values();
        assert!(h.probes.lock().unwrap().is_some());
        h.mutate(|s| s.step()).unwrap();
        assert!(h.probes.lock().unwrap().is_none());
        assert_eq!(h.probe_value(0), h.sim.probe_values()[0]);
        assert_ne!(before, h.probe_values());
    }

    #[test]
    fn version_is_the_package_version() {
        let v = unsafe { CStr::from_ptr(houle_version()) };
        assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    }
}
