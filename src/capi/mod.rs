//! The C ABI: the only `extern "C"` code of the crate.
//!
//! Conventions, the same for every function (they are repeated in `include/houle.h`, which
//! cbindgen generates from this module; `tests/header.rs` keeps the two in sync):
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

// cbindgen writes the header's functions in the order it meets them: this file's, then
// each module's in the order declared here (kept by the blank lines, which rustfmt does
// not reorder across).
mod create;

mod stepping;

mod particles;

mod probes;

mod checkpoint;
mod ffi;
mod host_fields;
mod plates;
mod warnings;
mod wavemaker;

pub use checkpoint::{houle_load, houle_load_mpi, houle_save};
pub use create::{
    houle_create, houle_create_from_toml, houle_create_mpi, houle_create_mpi_from_toml,
    houle_destroy, houle_get_slab, houle_set_slab,
};
pub use host_fields::{houle_set_positions, houle_set_velocities};
pub use particles::{
    houle_get_densities, houle_get_ids, houle_get_positions, houle_get_pressures,
    houle_get_velocities, houle_particle_count,
};
pub use plates::{houle_plate_force, houle_plate_force_parts};
pub use probes::{
    houle_get_probe_values, houle_probe, houle_probe_by_index, houle_probe_count,
    houle_probe_index, houle_probe_name,
};
pub use stepping::{
    houle_advance, houle_dim, houle_dt, houle_end_time, houle_has_failed, houle_step,
    houle_step_count, houle_step_limited, houle_time,
};
pub use warnings::{houle_warning_count, houle_warning_message};
pub use wavemaker::{houle_get_wavemaker, houle_reflection, houle_set_wavemaker};

use crate::simulation::Simulation;
use ffi::{Failure, Outcome, arg_mut, arg_ref, write_out};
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

#[cfg(test)]
mod tests {
    use super::ffi::boundary;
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
