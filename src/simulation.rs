//! `Simulation`: a 2D or 3D solver chosen at run time from the scene's `dim`.
//! This is the API the runner and the C layer use.

use crate::error::Result;
use crate::scene::Scene;
use crate::solver::{ParallelStats, Solver, Stats};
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
    /// Creates a simulation decomposed over the ranks of the communicator whose Fortran
    /// handle is `fcomm` (collective; Cargo feature `mpi`). Every rank reads `path` itself;
    /// if any rank cannot read or parse it, or the ranks read different scenes, every rank
    /// gets an error.
    #[cfg(feature = "mpi")]
    pub fn from_file_mpi(path: impl AsRef<Path>, fcomm: i32) -> Result<Simulation> {
        let local = Scene::read_file(path);
        Self::create_mpi(fcomm, local)
    }

    /// As `from_file_mpi`, from the text of a scene.
    #[cfg(feature = "mpi")]
    pub fn from_toml_str_mpi(text: &str, fcomm: i32) -> Result<Simulation> {
        Self::create_mpi(
            fcomm,
            Scene::from_toml_str(text).map(|s| (text.to_string(), s)),
        )
    }

    /// As `from_file_mpi`, from a scene built by the host (collective; the scenes must be
    /// equal on every rank).
    #[cfg(feature = "mpi")]
    pub fn from_scene_mpi(scene: Scene, fcomm: i32) -> Result<Simulation> {
        Self::create_mpi(
            fcomm,
            Ok::<_, crate::HouleError>((format!("{scene:?}"), scene)),
        )
    }

    /// The collective part of every MPI constructor: duplicates the communicator, then
    /// agrees over the ranks on the outcome of each rank's own reading of the scene
    /// (`local`, with the text it came from), so that every rank fails if one does.
    #[cfg(feature = "mpi")]
    pub fn create_mpi<E: From<crate::HouleError>>(
        fcomm: i32,
        local: std::result::Result<(String, Scene), E>,
    ) -> std::result::Result<Simulation, E> {
        use crate::HouleError;
        use crate::parallel::Comm;
        let comm = crate::mpi_comm::MpiComm::from_fortran(fcomm)?;
        let local = local.and_then(|(text, scene)| match scene.validate() {
            Ok(()) => Ok((text, scene)),
            Err(e) => Err(E::from(e)),
        });
        let (failed, hash) = match &local {
            Ok((text, _)) => (0u64, fnv1a(text.as_bytes())),
            Err(_) => (1, 0),
        };
        let all = comm.all_gather_u64(&[failed, hash]);
        let p = comm.size();
        let bad: Vec<String> = (0..p)
            .filter(|&r| all[2 * r] != 0)
            .map(|r| r.to_string())
            .collect();
        if !bad.is_empty() {
            return Err(match local {
                Err(e) => e,
                Ok(_) => E::from(HouleError::Parallel(format!(
                    "the scene could not be read or is invalid on rank(s) {} of {p} (each rank \
                     reads the scene itself: it must exist and be the same on every rank)",
                    bad.join(", ")
                ))),
            });
        }
        let Ok((_, scene)) = local else {
            unreachable!("a failed rank returned above")
        };
        if (0..p).any(|r| all[2 * r + 1] != hash) {
            let differ: Vec<String> = (0..p)
                .filter(|&r| all[2 * r + 1] != all[1])
                .map(|r| r.to_string())
                .collect();
            return Err(E::from(HouleError::Parallel(format!(
                "the ranks read different scenes: rank(s) {} differ from rank 0",
                differ.join(", ")
            ))));
        }
        let comm: Box<dyn Comm + Send> = Box::new(comm);
        Ok(match scene.dim {
            3 => Simulation::D3(Solver::with_comm(scene, comm).map_err(E::from)?),
            _ => Simulation::D2(Solver::with_comm(scene, comm).map_err(E::from)?),
        })
    }

    /// Sets this rank's particles' velocities (dim values per particle, in `ids` order;
    /// collective); see `Solver::set_velocities`.
    pub fn set_velocities(&mut self, uv: &[f64]) -> Result<()> {
        dispatch!(self, s => s.set_velocities(uv))
    }

    /// Sets this rank's particles' positions (dim values per particle, in `ids` order;
    /// collective); see `Solver::set_positions`.
    pub fn set_positions(&mut self, x: &[f64]) -> Result<()> {
        dispatch!(self, s => s.set_positions(x))
    }

    /// The piston's displacement from rest (m) and velocity (m/s) now, or None without a
    /// wavemaker.
    pub fn wavemaker_motion(&self) -> Option<(f64, f64)> {
        dispatch!(self, s => s.wavemaker_motion())
    }

    /// Sets the host-driven paddle for the next step (`motion = "host"`; collective); see
    /// `Solver::set_wavemaker`.
    pub fn set_wavemaker(&mut self, displacement: f64, velocity: f64) -> Result<()> {
        dispatch!(self, s => s.set_wavemaker(displacement, velocity))
    }

    /// The in-run reflection analysis `name` from its samples so far.
    pub fn reflection(&self, name: &str) -> Result<crate::solver::Reflection> {
        dispatch!(self, s => s.reflection(name))
    }

    /// Writes a checkpoint of the simulation to `path`, atomically (collective: rank 0
    /// writes every rank's particles; docs/EMBEDDING.md, "Checkpoint and restart").
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        dispatch!(self, s => s.save(path.as_ref()))
    }

    /// A simulation that continues the checkpoint at `path` bit for bit (serial).
    pub fn load(path: impl AsRef<Path>) -> Result<Simulation> {
        let c = crate::checkpoint::Checkpoint::read(path.as_ref())?;
        Simulation::from_checkpoint(&c, Box::new(crate::parallel::Serial))
    }

    fn from_checkpoint(
        c: &crate::checkpoint::Checkpoint,
        comm: Box<dyn crate::parallel::Comm + Send>,
    ) -> Result<Simulation> {
        Ok(match c.dim {
            3 => Simulation::D3(Solver::from_checkpoint(c, comm)?),
            _ => Simulation::D2(Solver::from_checkpoint(c, comm)?),
        })
    }

    /// As `load`, decomposed over the ranks of the communicator whose Fortran handle is
    /// `fcomm` (collective; Cargo feature `mpi`), whatever the number of ranks that wrote
    /// it. Every rank reads the file itself; if one cannot, or the ranks read different
    /// files, every rank gets an error.
    #[cfg(feature = "mpi")]
    pub fn load_mpi(path: impl AsRef<Path>, fcomm: i32) -> Result<Simulation> {
        Self::load_mpi_from(fcomm, crate::checkpoint::Checkpoint::read(path.as_ref()))
    }

    /// The collective part of `load_mpi`: agrees over the ranks on each rank's own reading
    /// of the checkpoint (`local`; an argument error on one rank is a failed reading), so
    /// that every rank fails if one does.
    #[cfg(feature = "mpi")]
    pub fn load_mpi_from<E: From<crate::HouleError>>(
        fcomm: i32,
        local: std::result::Result<crate::checkpoint::Checkpoint, E>,
    ) -> std::result::Result<Simulation, E> {
        use crate::HouleError;
        use crate::parallel::Comm;
        let comm = crate::mpi_comm::MpiComm::from_fortran(fcomm)?;
        let fingerprint = local.as_ref().map_or(0, |c| {
            fnv1a(c.scene.as_bytes()) ^ c.time.to_bits() ^ (c.ids.len() as u64).rotate_left(17)
        });
        let all = comm.all_gather_u64(&[local.is_err() as u64, fingerprint]);
        let p = comm.size();
        let bad: Vec<String> = (0..p)
            .filter(|&r| all[2 * r] != 0)
            .map(|r| r.to_string())
            .collect();
        let c = match local {
            Err(e) => return Err(e),
            Ok(_) if !bad.is_empty() => {
                return Err(E::from(HouleError::Parallel(format!(
                    "the checkpoint could not be read on rank(s) {} of {p} (each rank reads it \
                     itself: it must be on a file system every rank sees)",
                    bad.join(", ")
                ))));
            }
            Ok(c) => c,
        };
        if (0..p).any(|r| all[2 * r + 1] != fingerprint) {
            return Err(E::from(HouleError::Parallel(
                "the ranks read different checkpoints".into(),
            )));
        }
        Ok(Simulation::from_checkpoint(&c, Box::new(comm))?)
    }

    /// This rank and the number of ranks ((0, 1) when serial).
    pub fn rank(&self) -> (usize, usize) {
        dispatch!(self, s => s.rank())
    }
    /// This rank's slab (x_lo, x_hi).
    pub fn slab(&self) -> (f64, f64) {
        dispatch!(self, s => s.slab())
    }
    /// All slab bounds, ranks + 1 values.
    pub fn slab_bounds(&self) -> Vec<f64> {
        dispatch!(self, s => s.slab_bounds().to_vec())
    }
    /// Imposes this rank's slab (collective); see `Solver::set_slab`.
    pub fn set_slab(&mut self, x_lo: f64, x_hi: f64) -> Result<()> {
        dispatch!(self, s => s.set_slab(x_lo, x_hi))
    }
    pub fn parallel_stats(&self) -> ParallelStats {
        dispatch!(self, s => s.parallel_stats())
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
    /// The vorticity ω = ∇ × u of the fluid particles (src/vorticity.rs; 1/s): 1 value per
    /// particle in 2D (ω_z), 3 in 3D, in the order of `positions`. Computed on each call
    /// (a pass over the neighbours); collective on several ranks.
    pub fn vorticity(&self) -> Vec<f64> {
        dispatch!(self, s => s.vorticity())
    }
    pub fn ids(&self) -> Vec<u64> {
        dispatch!(self, s => s.ids().iter().map(|i| i >> crate::boundary::GHOST_BITS).collect())
    }
    /// Warnings about valid but doubtful scene values, found at creation (docs/SCENE.md,
    /// "Limits"); they never change the physics.
    pub fn warnings(&self) -> &[String] {
        dispatch!(self, s => s.warnings())
    }
    pub fn stats(&self) -> Stats {
        dispatch!(self, s => s.stats())
    }
    /// Probe values at the current time, in scene order.
    pub fn probe_values(&self) -> Vec<f64> {
        dispatch!(self, s => s.probe_values())
    }
    /// The names of the probes' columns (an array of gauges and a velocity probe give
    /// several), in the order of `probe_values`.
    pub fn probe_names(&self) -> Vec<String> {
        dispatch!(self, s => s.probe_names())
    }
    pub fn probe_index(&self, name: &str) -> Option<usize> {
        dispatch!(self, s => s.probe_index(name))
    }
    /// The names of the scene's plates, in scene order.
    pub fn plate_names(&self) -> Vec<String> {
        dispatch!(self, s => s.scene().plate.iter().map(|p| p.name.clone()).collect())
    }
    /// The force (x, y, z; z = 0 in 2D, N per metre of span: the pressure's and, on a
    /// no-slip plate, the viscous stress's) and its moment about
    /// the plate's centre (N·m/m) on the plate called `name` at the current time, or None
    /// when the scene has no such plate. Collective on several ranks.
    pub fn plate_force(&self, name: &str) -> Option<([f64; 3], f64)> {
        dispatch!(self, s => s.plate_index(name).map(|k| {
            let l = s.plate_force(k);
            ([l[0], l[1], 0.0], l[2])
        }))
    }
    /// The force on the plate called `name` in its two parts, pressure and viscous (x, y, z;
    /// z = 0 in 2D; N/m), each with its moment about the plate's centre (N·m/m); the viscous
    /// part is zero on a slip plate. None when the scene has no such plate. Collective.
    pub fn plate_force_parts(&self, name: &str) -> Option<[([f64; 3], f64); 2]> {
        dispatch!(self, s => s.plate_index(name).map(|k| {
            s.plate_force_parts(k).map(|l| ([l[0], l[1], 0.0], l[2]))
        }))
    }
    /// Whether an instability stopped the simulation.
    pub fn has_failed(&self) -> bool {
        dispatch!(self, s => s.failure().is_some())
    }
}

/// FNV-1a, 64 bits: a cheap fingerprint to check that every rank read the same scene.
#[cfg(feature = "mpi")]
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}
