//! Particle snapshots for ParaView and VisIt: VTK XML PolyData (`.vtp`, binary appended
//! data; `xml`), tied into a time series by a `.pvd` collection and, under MPI, one `.pvtp`
//! per snapshot over the ranks' pieces; legacy ASCII VTK on request (`legacy`). `read`
//! reads the `.vtp` files back (tests, `houle` tools).

mod legacy;
mod read;
mod xml;

pub use legacy::write_particles;
pub use read::{Vtp, read_vtp};
pub use xml::{Collection, write_outlines, write_pvtp, write_vtp};

use crate::scene::SnapshotField;
use crate::simulation::Simulation;

/// One per-particle array of a snapshot: 1 or 3 components per particle.
pub(crate) struct Column {
    pub name: &'static str,
    pub components: usize,
    pub data: Data,
}

pub(crate) enum Data {
    F64(Vec<f64>),
    /// ids, connectivity and offsets: a run holds at most 2^30 particles (src/limits.rs)
    I32(Vec<i32>),
}

/// The VTK type of a field's values.
fn vtk_type(f: SnapshotField) -> &'static str {
    if f == SnapshotField::Id {
        "Int32"
    } else {
        "Float64"
    }
}

/// Pads `d` components per particle to 3 (VTK's points and vectors are 3D).
fn pad3(buf: &[f64], d: usize) -> Vec<f64> {
    let n = buf.len() / d.max(1);
    let mut o = vec![0.0; 3 * n];
    for i in 0..n {
        o[3 * i..3 * i + d].copy_from_slice(&buf[i * d..i * d + d]);
    }
    o
}

/// The positions (padded to 3D) and the fields the scene asked for, in its order.
pub(crate) fn columns(sim: &Simulation, fields: &[SnapshotField]) -> (Vec<f64>, Vec<Column>) {
    let d = sim.dim();
    let cols = fields
        .iter()
        .map(|f| {
            let data = match f {
                SnapshotField::Velocity => Data::F64(pad3(&sim.velocities(), d)),
                SnapshotField::Density => Data::F64(sim.densities()),
                SnapshotField::Pressure => Data::F64(sim.pressures()),
                SnapshotField::Id => Data::I32(sim.ids().iter().map(|&i| i as i32).collect()),
                SnapshotField::Vorticity => Data::F64(sim.vorticity()),
            };
            Column {
                name: f.name(),
                components: f.components(d),
                data,
            }
        })
        .collect();
    (pad3(&sim.positions(), d), cols)
}
