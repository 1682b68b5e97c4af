//! The one error type of the crate. Every fallible public function returns it;
//! the C layer maps each variant to a `houle_status`.

use std::fmt;

/// What went wrong, with a message meant for a person.
#[derive(Debug, Clone, PartialEq)]
pub enum HouleError {
    /// The scene is malformed or describes something impossible; the message names the key.
    Scene(String),
    /// A file could not be read or written.
    Io(String),
    /// The simulation became unstable; the state stays at the last good step.
    Unstable(String),
    /// An argument passed to the API is out of range.
    InvalidArgument(String),
    /// The decomposition layer failed (MPI).
    Parallel(String),
}

impl fmt::Display for HouleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HouleError::Scene(m) => write!(f, "scene error: {m}"),
            HouleError::Io(m) => write!(f, "I/O error: {m}"),
            HouleError::Unstable(m) => write!(f, "unstable: {m}"),
            HouleError::InvalidArgument(m) => write!(f, "invalid argument: {m}"),
            HouleError::Parallel(m) => write!(f, "parallel error: {m}"),
        }
    }
}

impl std::error::Error for HouleError {}

pub type Result<T> = std::result::Result<T, HouleError>;
