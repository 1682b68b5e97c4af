//! `Simulation`: a 2D or 3D solver chosen at run time from the scene's `dim`.
//! This is the API the runner and the C layer use.

use crate::error::Result;
use crate::scene::Scene;
use crate::solver::{Solver, Stats};
use std::path::Path;

/// A solver of either dimension.
pub enum Simulation {
    D2(Solver<2>),
    D3(Solver<3>),
}

macro_rules! dispatch {
    ($self:expr, $s:ident => $e:expr) => {
        match $self {
            Simulation::D2($s) => $e,
            Simulation::D3($s) => $e,
        }
    };
}

fn flatten<const D: usize>(v: &[nalgebra::SVector<f64, D>]) -> Vec<f64> {
    v.iter().flat_map(|p| p.iter().copied()).collect()
}

impl Simulation {
    pub fn new(scene: Scene) -> Result<Simulation> {
        Ok(match scene.dim {
            3 => Simulation::D3(Solver::new(scene)?),
            _ => Simulation::D2(Solver::new(scene)?),
        })
    }
    pub fn from_file(path: impl AsRef<Path>) -> Result<Simulation> {
        Simulation::new(Scene::from_file(path)?)
    }
    pub fn from_toml_str(text: &str) -> Result<Simulation> {
        Simulation::new(Scene::from_toml_str(text)?)
    }
    pub fn dim(&self) -> usize {
        match self {
            Simulation::D2(_) => 2,
            Simulation::D3(_) => 3,
        }
    }
    pub fn scene(&self) -> &Scene {
        dispatch!(self, s => s.scene())
    }
    /// One adaptive step; returns dt (s).
    pub fn step(&mut self) -> Result<f64> {
        dispatch!(self, s => s.step())
    }
    /// One adaptive step of at most dt_max (s).
    pub fn step_limited(&mut self, dt_max: f64) -> Result<f64> {
        dispatch!(self, s => s.step_limited(dt_max))
    }
    /// Steps until t_end (s), landing on it exactly.
    pub fn advance(&mut self, t_end: f64) -> Result<()> {
        dispatch!(self, s => s.advance(t_end))
    }
    pub fn time(&self) -> f64 {
        dispatch!(self, s => s.time())
    }
    pub fn last_dt(&self) -> f64 {
        dispatch!(self, s => s.last_dt())
    }
    pub fn sound_speed(&self) -> f64 {
        dispatch!(self, s => s.sound_speed())
    }
    pub fn particle_count(&self) -> usize {
        dispatch!(self, s => s.particle_count())
    }
    /// Positions, `dim` values per particle, interleaved.
    pub fn positions(&self) -> Vec<f64> {
        dispatch!(self, s => flatten(s.positions()))
    }
    /// Velocities, `dim` values per particle, interleaved.
    pub fn velocities(&self) -> Vec<f64> {
        dispatch!(self, s => flatten(s.velocities()))
    }
    pub fn densities(&self) -> Vec<f64> {
        dispatch!(self, s => s.densities().to_vec())
    }
    pub fn pressures(&self) -> Vec<f64> {
        dispatch!(self, s => s.pressures())
    }
    pub fn ids(&self) -> Vec<u64> {
        dispatch!(self, s => s.ids().iter().map(|i| i >> crate::boundary::GHOST_BITS).collect())
    }
    pub fn stats(&self) -> Stats {
        dispatch!(self, s => s.stats())
    }
    /// Probe values at the current time, in scene order.
    pub fn probe_values(&self) -> Vec<f64> {
        dispatch!(self, s => s.probe_values())
    }
    pub fn probe_names(&self) -> Vec<String> {
        self.scene().probe.iter().map(|p| p.name.clone()).collect()
    }
    pub fn probe_index(&self, name: &str) -> Option<usize> {
        dispatch!(self, s => s.probe_index(name))
    }
    /// Whether an instability stopped the simulation.
    pub fn has_failed(&self) -> bool {
        dispatch!(self, s => s.failure().is_some())
    }
}
