//! Houle: weakly-compressible SPH for coastal engineering, with a C ABI.
//!
//! The physics follows Cherfils, Blonce, Pinon & Rivoalen (2010): truncated Gaussian kernel,
//! Tait equation of state, Runge–Kutta time stepping, mirror ghost particles on slip walls,
//! cell-list neighbour search. See docs/ARCHITECTURE.md.

pub mod analysis;
pub mod boundary;
pub mod capi;
pub mod checkpoint;
pub mod damping;
pub mod eos;
pub mod error;
pub mod guardrails;
pub mod kernel;
pub mod limits;
#[cfg(feature = "mpi")]
pub mod mpi_comm;
pub mod neighbors;
pub mod parallel;
pub mod probe;
pub mod scene;
pub mod simulation;
pub mod solver;
pub mod terms;
pub mod vorticity;
pub mod vtk;
pub mod wavemaker;
pub mod work;

pub use error::{HouleError, Result};
pub use scene::Scene;
pub use simulation::Simulation;
pub use solver::{ParallelStats, Solver, Stats};
