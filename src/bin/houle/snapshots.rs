//! The particle snapshots of `houle run` (`output.vtk_interval`): with the default
//! `output.vtk_format = "xml"`, DIR/particles_NNNNNN.vtp (under MPI each rank's piece
//! particles_NNNNNN_rankR.vtp and rank 0's particles_NNNNNN.pvtp over them), the time
//! series DIR/particles.pvd rewritten after each snapshot, and the plates' outlines
//! DIR/plates.vtp; with `"legacy"`, ASCII particles_NNNNNN[_rankR].vtk only.

use houle::Simulation;
use houle::scene::VtkFormat;
use houle::vtk::{self, Collection};
use std::path::{Path, PathBuf};

pub struct Snapshots {
    out: PathBuf,
    format: VtkFormat,
    /// rank 0's time series (empty on the other ranks)
    series: Collection,
}

impl Snapshots {
    /// A restart at time `t` (`resumed`) continues DIR/particles.pvd with its entries
    /// before `t`; an existing file that cannot be read is an error (on rank 0).
    pub fn new(sim: &Simulation, out: &Path, resumed: Option<f64>) -> Result<Snapshots, String> {
        let format = sim.scene().output.vtk_format;
        let root = sim.rank().0 == 0;
        let xml = format == VtkFormat::Xml && sim.scene().output.vtk_interval.is_some();
        let series = match resumed {
            Some(t) if root && xml => {
                Collection::resume(&out.join("particles.pvd"), t).map_err(|e| e.to_string())?
            }
            _ => Collection::default(),
        };
        Ok(Snapshots {
            out: out.to_path_buf(),
            format,
            series,
        })
    }

    /// DIR/plates.vtp (rank 0, XML snapshots of a scene with plates).
    pub fn outlines(&self, sim: &Simulation) -> Result<(), String> {
        let s = sim.scene();
        if sim.rank().0 != 0
            || self.format != VtkFormat::Xml
            || s.output.vtk_interval.is_none()
            || s.plate.is_empty()
        {
            return Ok(());
        }
        vtk::write_outlines(sim, &self.out.join("plates.vtp")).map_err(|e| e.to_string())
    }

    /// This rank's file of snapshot `n`.
    pub fn piece(&self, sim: &Simulation, n: u64) -> Result<(), String> {
        let (rank, ranks) = sim.rank();
        let ext = match self.format {
            VtkFormat::Xml => "vtp",
            VtkFormat::Legacy => "vtk",
        };
        let name = if ranks > 1 {
            format!("particles_{n:06}_rank{rank}.{ext}")
        } else {
            format!("particles_{n:06}.{ext}")
        };
        let path = self.out.join(name);
        match self.format {
            VtkFormat::Xml => vtk::write_vtp(sim, &path),
            VtkFormat::Legacy => vtk::write_particles(sim, &path),
        }
        .map_err(|e| e.to_string())
    }

    /// Rank 0, once every rank wrote its piece of snapshot `n`: the `.pvtp` (MPI) and the
    /// time series.
    pub fn index(&mut self, sim: &Simulation, n: u64) -> Result<(), String> {
        let (rank, ranks) = sim.rank();
        if rank != 0 || self.format != VtkFormat::Xml {
            return Ok(());
        }
        let file = if ranks > 1 {
            let pieces: Vec<String> = (0..ranks)
                .map(|r| format!("particles_{n:06}_rank{r}.vtp"))
                .collect();
            let name = format!("particles_{n:06}.pvtp");
            vtk::write_pvtp(
                &self.out.join(&name),
                sim.dim(),
                &sim.scene().output.fields,
                &pieces,
            )
            .map_err(|e| e.to_string())?;
            name
        } else {
            format!("particles_{n:06}.vtp")
        };
        self.series
            .push(&self.out.join("particles.pvd"), sim.time(), file)
            .map_err(|e| e.to_string())
    }
}
