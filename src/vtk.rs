//! Particle snapshots as legacy VTK polydata files (readable by ParaView and VisIt).

use crate::error::{HouleError, Result};
use crate::simulation::Simulation;
use std::io::Write;
use std::path::Path;

/// Writes positions (padded to 3D), velocity, density and pressure of every particle.
pub fn write_particles(sim: &Simulation, path: &Path) -> Result<()> {
    let io = |e: std::io::Error| HouleError::Io(format!("cannot write {}: {e}", path.display()));
    let f = std::fs::File::create(path).map_err(io)?;
    let mut w = std::io::BufWriter::new(f);
    let d = sim.dim();
    let n = sim.particle_count();
    let x = sim.positions();
    let v = sim.velocities();
    let rho = sim.densities();
    let p = sim.pressures();
    let ids = sim.ids();
    let pad = |buf: &[f64], i: usize| -> [f64; 3] {
        let mut o = [0.0; 3];
        o[..d].copy_from_slice(&buf[i * d..i * d + d]);
        o
    };
    (|| -> std::io::Result<()> {
        writeln!(w, "# vtk DataFile Version 3.0")?;
        writeln!(w, "houle particles t = {}", sim.time())?;
        writeln!(w, "ASCII\nDATASET POLYDATA\nPOINTS {n} double")?;
        for i in 0..n {
            let [a, b, c] = pad(&x, i);
            writeln!(w, "{a} {b} {c}")?;
        }
        writeln!(w, "VERTICES {n} {}", 2 * n)?;
        for i in 0..n {
            writeln!(w, "1 {i}")?;
        }
        writeln!(w, "POINT_DATA {n}\nVECTORS velocity double")?;
        for i in 0..n {
            let [a, b, c] = pad(&v, i);
            writeln!(w, "{a} {b} {c}")?;
        }
        writeln!(w, "SCALARS density double 1\nLOOKUP_TABLE default")?;
        for r in &rho {
            writeln!(w, "{r}")?;
        }
        writeln!(w, "SCALARS pressure double 1\nLOOKUP_TABLE default")?;
        for q in &p {
            writeln!(w, "{q}")?;
        }
        writeln!(w, "SCALARS id double 1\nLOOKUP_TABLE default")?;
        for id in &ids {
            writeln!(w, "{id}")?;
        }
        w.flush()
    })()
    .map_err(io)
}
