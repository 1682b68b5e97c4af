//! The machinery every export shares: the panic boundary, the thread-local last error,
//! and argument checks (NULL pointers, C strings, output buffers). Nothing here is
//! `extern "C"`; the exports live in `capi/mod.rs`.

use super::houle_status;
use crate::error::HouleError;
use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// A failed call: its status and a message for a person.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Failure {
    pub status: houle_status,
    pub message: String,
}

impl Failure {
    pub fn new(status: houle_status, message: impl Into<String>) -> Failure {
        Failure {
            status,
            message: message.into(),
        }
    }
}

impl From<HouleError> for Failure {
    fn from(e: HouleError) -> Failure {
        Failure::new(status_of(&e), e.to_string())
    }
}

pub(crate) type Outcome<T> = std::result::Result<T, Failure>;

/// The status that stands for each kind of engine error.
pub(crate) fn status_of(e: &HouleError) -> houle_status {
    match e {
        HouleError::Scene(_) => houle_status::HOULE_ERR_SCENE,
        HouleError::Io(_) => houle_status::HOULE_ERR_IO,
        HouleError::Unstable(_) => houle_status::HOULE_ERR_UNSTABLE,
        HouleError::InvalidArgument(_) => houle_status::HOULE_ERR_INVALID_ARGUMENT,
        HouleError::Parallel(_) => houle_status::HOULE_ERR_MPI,
    }
}

thread_local! {
    /// The message of the last failed call on this thread ("" before any failure).
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// Records `message` as this thread's last error. Interior NULs are escaped so that
/// the whole message reaches C.
pub(crate) fn set_last_error(message: &str) {
    let c = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
    // Fails only while the thread is being torn down; there is no one to tell then.
    let _ = LAST_ERROR.try_with(|slot| {
        if let Ok(mut s) = slot.try_borrow_mut() {
            *s = c;
        }
    });
}

/// This thread's last error as a C string: never NULL, valid until the next failing call
/// on this thread.
pub(crate) fn last_error_ptr() -> *const c_char {
    LAST_ERROR
        .try_with(|slot| slot.try_borrow().map(|s| s.as_ptr()).ok())
        .ok()
        .flatten()
        .unwrap_or(c"".as_ptr())
}

/// The text of a panic payload.
pub(crate) fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(a panic without a message)".to_string()
    }
}

/// Runs the body of the export `name`: a panic becomes `HOULE_ERR_PANIC`, a failure sets
/// the thread's last error (prefixed by `name`) and returns its status.
pub(crate) fn boundary(name: &str, body: impl FnOnce() -> Outcome<()>) -> houle_status {
    let failure = match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => return houle_status::HOULE_OK,
        Ok(Err(f)) => f,
        Err(payload) => Failure::new(
            houle_status::HOULE_ERR_PANIC,
            format!(
                "internal error (panic): {}; please report it",
                panic_text(payload.as_ref())
            ),
        ),
    };
    // Formatting cannot panic here, but stay on the safe side of the boundary anyway.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        set_last_error(&format!("{name}: {}", failure.message))
    }));
    failure.status
}

/// `p` as a shared reference, or a NULL-argument failure naming `what`.
///
/// # Safety
/// `p` is NULL or points to a live `T` that nothing mutates for `'a`.
pub(crate) unsafe fn arg_ref<'a, T>(p: *const T, what: &str) -> Outcome<&'a T> {
    // SAFETY: the caller's contract.
    unsafe { p.as_ref() }.ok_or_else(|| null(what))
}

/// `p` as an exclusive reference, or a NULL-argument failure naming `what`.
///
/// # Safety
/// `p` is NULL or points to a live `T` that nothing else uses for `'a`.
pub(crate) unsafe fn arg_mut<'a, T>(p: *mut T, what: &str) -> Outcome<&'a mut T> {
    // SAFETY: the caller's contract.
    unsafe { p.as_mut() }.ok_or_else(|| null(what))
}

/// Checks an output pointer: non-NULL and aligned.
pub(crate) fn out_ptr<T>(p: *mut T, what: &str) -> Outcome<*mut T> {
    if p.is_null() {
        Err(null(what))
    } else if !p.is_aligned() {
        Err(Failure::new(
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            format!("{what} is not aligned for its type"),
        ))
    } else {
        Ok(p)
    }
}

/// Writes `v` through a pointer checked by `out_ptr`.
///
/// # Safety
/// `p` came from `out_ptr` and points to writable memory for one `T`.
pub(crate) unsafe fn write_out<T>(p: *mut T, v: T) {
    // SAFETY: the caller's contract; `write` does not read or drop the old value.
    unsafe { p.write(v) }
}

fn null(what: &str) -> Failure {
    Failure::new(
        houle_status::HOULE_ERR_NULL_ARGUMENT,
        format!("{what} is NULL"),
    )
}

/// A NUL-terminated C string as UTF-8 text.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string that stays alive for `'a`.
pub(crate) unsafe fn arg_str<'a>(p: *const c_char, what: &str) -> Outcome<&'a str> {
    if p.is_null() {
        return Err(null(what));
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's contract.
    let c = unsafe { CStr::from_ptr(p) };
    c.to_str().map_err(|e| {
        Failure::new(
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            format!(
                "{what} is not valid UTF-8 (invalid byte at offset {})",
                e.valid_up_to()
            ),
        )
    })
}

/// Copies `src` into the host's buffer `dst` of `len` elements.
///
/// # Safety
/// `dst` is NULL or points to `len` writable elements.
pub(crate) unsafe fn copy_to_buffer<T: Copy>(
    src: &[T],
    dst: *mut T,
    len: i64,
    what: &str,
    layout: &str,
) -> Outcome<()> {
    let dst = out_ptr(dst, what)?;
    if len < 0 {
        return Err(Failure::new(
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            format!("len = {len}: a buffer length cannot be negative"),
        ));
    }
    if (len as u64) < src.len() as u64 {
        return Err(Failure::new(
            houle_status::HOULE_ERR_BUFFER_TOO_SHORT,
            format!(
                "{what} has room for {len} values (len), {} are needed ({layout})",
                src.len()
            ),
        ));
    }
    // SAFETY: `dst` is non-NULL, aligned, and holds at least `src.len()` elements by the
    // caller's contract; the host's buffer cannot overlap the engine's fresh copy.
    unsafe { std::ptr::copy_nonoverlapping(src.as_ptr(), dst, src.len()) };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn last_error() -> String {
        // SAFETY: last_error_ptr never returns NULL and the string lives until the next failure.
        unsafe { CStr::from_ptr(last_error_ptr()) }
            .to_string_lossy()
            .into_owned()
    }

    #[test]
    fn a_panic_becomes_a_status_and_a_message() {
        let s = boundary("houle_test", || panic!("boom {}", 42));
        assert_eq!(s, houle_status::HOULE_ERR_PANIC);
        let m = last_error();
        assert!(
            m.starts_with("houle_test: internal error (panic): boom 42"),
            "{m}"
        );
    }

    #[test]
    fn success_keeps_the_last_message() {
        let _ = boundary("houle_a", || {
            Err(Failure::new(houle_status::HOULE_ERR_SCENE, "bad"))
        });
        assert_eq!(boundary("houle_b", || Ok(())), houle_status::HOULE_OK);
        assert_eq!(last_error(), "houle_a: bad");
    }

    #[test]
    fn the_message_is_per_thread() {
        set_last_error("main thread");
        std::thread::spawn(|| assert_eq!(last_error(), ""))
            .join()
            .unwrap();
        assert_eq!(last_error(), "main thread");
    }

    #[test]
    fn interior_nul_is_escaped() {
        set_last_error("a\0b");
        assert_eq!(last_error(), "a\\0b");
    }

    #[test]
    fn engine_errors_map_to_distinct_statuses() {
        use houle_status::*;
        let cases = [
            (HouleError::Scene("x".into()), HOULE_ERR_SCENE),
            (HouleError::Io("x".into()), HOULE_ERR_IO),
            (HouleError::Unstable("x".into()), HOULE_ERR_UNSTABLE),
            (
                HouleError::InvalidArgument("x".into()),
                HOULE_ERR_INVALID_ARGUMENT,
            ),
            (HouleError::Parallel("x".into()), HOULE_ERR_MPI),
        ];
        for (e, s) in cases {
            assert_eq!(status_of(&e), s);
            assert_eq!(Failure::from(e.clone()).message, e.to_string());
        }
    }

    #[test]
    fn buffers_are_checked() {
        let src = [1.0, 2.0, 3.0];
        let mut dst = [0.0; 2];
        // SAFETY: dst holds 2 elements.
        let r = unsafe { copy_to_buffer(&src, dst.as_mut_ptr(), 2, "xy", "n * dim") };
        assert_eq!(
            r.unwrap_err().status,
            houle_status::HOULE_ERR_BUFFER_TOO_SHORT
        );
        assert_eq!(dst, [0.0, 0.0]);
        // SAFETY: a negative length is rejected before any write.
        let r = unsafe { copy_to_buffer(&src, dst.as_mut_ptr(), -1, "xy", "n * dim") };
        assert_eq!(
            r.unwrap_err().status,
            houle_status::HOULE_ERR_INVALID_ARGUMENT
        );
        let mut big = [9.0; 4];
        // SAFETY: big holds 4 elements.
        unsafe { copy_to_buffer(&src, big.as_mut_ptr(), 4, "xy", "n * dim") }.unwrap();
        assert_eq!(big, [1.0, 2.0, 3.0, 9.0]);
    }
}
