//! Post-processing and references, independent of the solver: linear wave theory
//! (`waves`) and the separation of incident and reflected waves from gauge records
//! (`reflection`). Everything here is a plain function of numbers, unit-tested alone.

pub mod plate_theory;
pub mod reflection;
pub mod sea_state;
pub mod standing_wave;
pub mod viscous_flows;
pub mod waves;
