//! VTK XML files (the "VTK File Formats" of the VTK User's Guide, XML section): PolyData
//! (`.vtp`) with every array in one appended raw block (little-endian, each array preceded
//! by its length in bytes as a UInt64), the parallel `.pvtp` that names the ranks' pieces,
//! and the `.pvd` collection that indexes snapshots by simulation time.

use super::{Column, Data, columns, vtk_type};
use crate::error::{HouleError, Result};
use crate::scene::SnapshotField;
use crate::simulation::Simulation;
use std::io::Write;
use std::path::Path;

const HEAD: &str = "<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" \
                    byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";

fn head(kind: &str) -> String {
    HEAD.replace("{}", kind)
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> HouleError + '_ {
    move |e| HouleError::Io(format!("cannot write {}: {e}", path.display()))
}

/// Writes `bytes` to `path` through a temporary file renamed over it, so that a reader
/// (ParaView following a run) never sees half a file.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".part");
    let tmp = path.with_file_name(name);
    let f = std::fs::File::create(&tmp).map_err(io_err(&tmp))?;
    let mut w = std::io::BufWriter::new(f);
    w.write_all(bytes)
        .and_then(|_| w.flush())
        .map_err(io_err(&tmp))?;
    drop(w);
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

fn type_name(d: &Data) -> &'static str {
    match d {
        Data::F64(_) => "Float64",
        Data::I32(_) => "Int32",
    }
}

fn bytes_of(d: &Data) -> Vec<u8> {
    match d {
        Data::F64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
        Data::I32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
    }
}

/// The XML of a PolyData file of points with one vertex each, the columns `cols` appended.
fn polydata(t: f64, x: Vec<f64>, cols: Vec<Column>) -> Vec<u8> {
    let n = x.len() / 3;
    let mut xml = head("PolyData");
    let mut blob: Vec<u8> = Vec::new();
    let push = |blob: &mut Vec<u8>, data: &Data| -> usize {
        let at = blob.len();
        let b = bytes_of(data);
        blob.extend_from_slice(&(b.len() as u64).to_le_bytes());
        blob.extend_from_slice(&b);
        at
    };
    xml.push_str(&format!(
        "<PolyData>\n<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" \
         NumberOfTuples=\"1\" format=\"ascii\">{t:e}</DataArray>\n</FieldData>\n\
         <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n<PointData>\n"
    ));
    for c in &cols {
        let at = push(&mut blob, &c.data);
        xml.push_str(&format!(
            "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" \
             format=\"appended\" offset=\"{at}\"/>\n",
            type_name(&c.data),
            c.name,
            c.components
        ));
    }
    let at = push(&mut blob, &Data::F64(x));
    xml.push_str(&format!(
        "</PointData>\n<Points>\n<DataArray type=\"Float64\" Name=\"Points\" \
         NumberOfComponents=\"3\" format=\"appended\" offset=\"{at}\"/>\n</Points>\n<Verts>\n"
    ));
    let conn = push(&mut blob, &Data::I32((0..n as i32).collect()));
    let offs = push(&mut blob, &Data::I32((1..=n as i32).collect()));
    xml.push_str(&format!(
        "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" \
         offset=\"{conn}\"/>\n<DataArray type=\"Int32\" Name=\"offsets\" \
         format=\"appended\" offset=\"{offs}\"/>\n</Verts>\n</Piece>\n</PolyData>\n\
         <AppendedData encoding=\"raw\">\n_"
    ));
    let mut out = xml.into_bytes();
    out.extend_from_slice(&blob);
    out.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
    out
}

/// Writes this rank's particles as a `.vtp`: the positions (padded to 3D), one vertex per
/// particle, the scene's `output.fields`, and the time as the `TimeValue` field data.
pub fn write_vtp(sim: &Simulation, path: &Path) -> Result<()> {
    let (x, cols) = columns(sim, &sim.scene().output.fields);
    write_atomic(path, &polydata(sim.time(), x, cols))
}

/// Writes the `.pvtp` that ties the ranks' `.vtp` pieces (`pieces`: file names relative to
/// the `.pvtp`'s folder) into one dataset with the scene's `fields`.
pub fn write_pvtp(
    path: &Path,
    dim: usize,
    fields: &[SnapshotField],
    pieces: &[String],
) -> Result<()> {
    let mut xml = head("PPolyData");
    xml.push_str("<PPolyData GhostLevel=\"0\">\n<PPointData>\n");
    for &f in fields {
        let (ty, k) = (vtk_type(f), f.components(dim));
        xml.push_str(&format!(
            "<PDataArray type=\"{ty}\" Name=\"{}\" NumberOfComponents=\"{k}\"/>\n",
            f.name()
        ));
    }
    xml.push_str(
        "</PPointData>\n<PPoints>\n<PDataArray type=\"Float64\" Name=\"Points\" \
         NumberOfComponents=\"3\"/>\n</PPoints>\n",
    );
    for p in pieces {
        xml.push_str(&format!("<Piece Source=\"{}\"/>\n", escape(p)));
    }
    xml.push_str("</PPolyData>\n</VTKFile>\n");
    write_atomic(path, xml.as_bytes())
}

/// Writes the outlines of the scene's plates (closed polygons, one per plate, at z = 0 in
/// 2D) as a `.vtp` with a cell array `plate` (the plate's index in `[[plate]]`).
pub fn write_outlines(sim: &Simulation, path: &Path) -> Result<()> {
    let plates = &sim.scene().plate;
    let mut pts: Vec<f64> = Vec::new();
    for p in plates {
        let (a, b) = (&p.min, &p.max);
        for (x, y) in [(a[0], a[1]), (b[0], a[1]), (b[0], b[1]), (a[0], b[1])] {
            pts.extend_from_slice(&[x, y, 0.0]);
        }
    }
    let m = plates.len();
    let mut xml = head("PolyData");
    let mut blob: Vec<u8> = Vec::new();
    let mut offsets = Vec::new();
    for d in [
        Data::F64(pts),
        Data::I32((0..4 * m as i32).collect()),
        Data::I32((1..=m as i32).map(|k| 4 * k).collect()),
        Data::I32((0..m as i32).collect()),
    ] {
        offsets.push(blob.len());
        let b = bytes_of(&d);
        blob.extend_from_slice(&(b.len() as u64).to_le_bytes());
        blob.extend_from_slice(&b);
    }
    xml.push_str(&format!(
        "<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"{m}\">\n<CellData>\n<DataArray type=\"Int32\" \
         Name=\"plate\" format=\"appended\" offset=\"{}\"/>\n</CellData>\n<Points>\n\
         <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" \
         format=\"appended\" offset=\"{}\"/>\n</Points>\n<Polys>\n<DataArray type=\"Int32\" \
         Name=\"connectivity\" format=\"appended\" offset=\"{}\"/>\n<DataArray \
         type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"{}\"/>\n</Polys>\n\
         </Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_",
        4 * m,
        offsets[3],
        offsets[0],
        offsets[1],
        offsets[2]
    ));
    let mut out = xml.into_bytes();
    out.extend_from_slice(&blob);
    out.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
    write_atomic(path, &out)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn unescape(s: &str) -> String {
    s.replace("&quot;", "\"")
        .replace("&gt;", ">")
        .replace("&lt;", "<")
        .replace("&amp;", "&")
}

/// The `.pvd` time series: the snapshots written so far, rewritten whole after each one
/// (a run stopped at any point leaves a complete collection).
#[derive(Debug, Default)]
pub struct Collection {
    entries: Vec<(f64, String)>,
}

impl Collection {
    /// The collection at `path` as far as it lists snapshots before time `t` (a restart
    /// continues the series it resumes, and rewrites the snapshot at its own time); empty
    /// when there is no file, an error when there is one that cannot be read.
    pub fn resume(path: &Path, t: f64) -> Result<Collection> {
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
            Err(e) => {
                return Err(HouleError::Io(format!(
                    "cannot read {} to continue it: {e}",
                    path.display()
                )));
            }
        };
        let attr = |line: &str, key: &str| -> Option<String> {
            let at = line.find(&format!("{key}=\""))? + key.len() + 2;
            let end = line[at..].find('"')?;
            Some(line[at..at + end].to_string())
        };
        let entries = text
            .lines()
            .filter(|l| l.contains("<DataSet"))
            .filter_map(|l| {
                let ts: f64 = attr(l, "timestep")?.parse().ok()?;
                let file = unescape(&attr(l, "file")?);
                (ts < t - 1e-12).then_some((ts, file))
            })
            .collect();
        Ok(Collection { entries })
    }

    /// Adds the snapshot `file` (relative to the `.pvd`'s folder) at time `t` and rewrites
    /// the collection at `path`.
    pub fn push(&mut self, path: &Path, t: f64, file: String) -> Result<()> {
        self.entries.push((t, file));
        let mut xml = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" \
             byte_order=\"LittleEndian\">\n<Collection>\n",
        );
        for (t, f) in &self.entries {
            xml.push_str(&format!(
                "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                escape(f)
            ));
        }
        xml.push_str("</Collection>\n</VTKFile>\n");
        write_atomic(path, xml.as_bytes())
    }

    /// The snapshots listed: (time, file).
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }
}
