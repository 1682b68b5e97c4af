//! `houle plot-field SNAPSHOT --field NAME --out FILE.png`: the particles of a 2D snapshot
//! (`.vtp`, or the `.pvtp` of an MPI run) coloured by one of its fields, with a colour bar
//! and the plates (DIR/plates.vtp next to the snapshot) drawn over them. A field that takes
//! both signs (the vorticity, a velocity component) gets a diverging map, white at zero
//! and symmetric about it; one of one sign a sequential map. A vector field is drawn by
//! its magnitude.

use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// `houle plot-field`.
#[derive(clap::Args)]
pub struct PlotFieldArgs {
    /// A snapshot written by `houle run`: DIR/particles_NNNNNN.vtp, or the .pvtp of an MPI
    /// run (its pieces are read).
    snapshot: PathBuf,
    /// The point array to colour the particles by (`vorticity`, `pressure`, ...).
    #[arg(long)]
    field: String,
    /// The PNG to write.
    #[arg(long)]
    out: PathBuf,
    /// The colour scale's limits LO,HI (default: ±the 99th percentile of |value| over the
    /// particles drawn for a field of both signs, else its 1st to 99th percentile: a few
    /// splashing particles do not set the scale; beyond it the colours saturate).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    range: Option<Vec<f64>>,
    /// The region drawn, X0,X1,Y0,Y1 in metres (default: every particle).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    window: Option<Vec<f64>>,
    /// Image width in pixels (the height follows the region's aspect).
    #[arg(long, default_value_t = 1600, value_parser = clap::value_parser!(u32).range(300..=10000))]
    width: u32,
}

/// A snapshot's particles as drawn.
struct Particles {
    /// (x, y, value): the field's value, or a vector's magnitude
    pts: Vec<[f64; 3]>,
    /// the snapshot's `TimeValue`
    time: Option<f64>,
    /// the field's components
    comps: usize,
}

/// The particles of a snapshot (a .vtp, or the pieces of a .pvtp) with `field`.
fn read_particles(path: &Path, field: &str) -> Result<Particles, String> {
    let pieces = if path.extension().is_some_and(|e| e == "pvtp") {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let p: Vec<PathBuf> = text
            .split("<Piece Source=\"")
            .skip(1)
            .filter_map(|r| r.split('"').next())
            .map(|s| dir.join(s))
            .collect();
        if p.is_empty() {
            return Err(format!("{}: no <Piece Source=...>", path.display()));
        }
        p
    } else {
        vec![path.to_path_buf()]
    };
    let (mut pts, mut time, mut comps) = (Vec::new(), None, 0);
    for piece in &pieces {
        let snap = houle::vtk::read_vtp(piece).map_err(|e| e.to_string())?;
        let Some((_, k, values)) = snap.arrays.iter().find(|a| a.0 == field) else {
            let names: Vec<&str> = snap.arrays.iter().map(|a| a.0.as_str()).collect();
            return Err(format!(
                "--field {field}: {} has no such array (it has {names:?}; a snapshot holds \
                 the scene's output.fields)",
                piece.display()
            ));
        };
        time = time.or(snap.time);
        comps = *k;
        for (p, v) in snap.points.chunks(3).zip(values.chunks(*k)) {
            if p[2] != 0.0 {
                return Err(format!(
                    "{}: a 3D snapshot (z = {}); plot-field draws 2D ones",
                    piece.display(),
                    p[2]
                ));
            }
            let value = if *k == 1 {
                v[0]
            } else {
                v.iter().map(|c| c * c).sum::<f64>().sqrt()
            };
            pts.push([p[0], p[1], value]);
        }
    }
    Ok(Particles { pts, time, comps })
}

/// The plates' outlines of DIR/plates.vtp (4 corners each), if the file is there.
fn read_plates(snapshot: &Path) -> Result<Vec<Vec<(f64, f64)>>, String> {
    let path = snapshot
        .parent()
        .unwrap_or(Path::new("."))
        .join("plates.vtp");
    if !path.exists() {
        return Ok(Vec::new());
    }
    let v = houle::vtk::read_vtp(&path).map_err(|e| e.to_string())?;
    let corners: Vec<(f64, f64)> = v.points.chunks(3).map(|p| (p[0], p[1])).collect();
    Ok(corners.chunks(4).map(|c| c.to_vec()).collect())
}

/// A colour map by linear interpolation between anchors at equal spacing over 0..1.
fn colour(anchors: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (anchors.len() - 1) as f64;
    let k = (t.floor() as usize).min(anchors.len() - 2);
    let f = t - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (anchors[k], anchors[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Blue, white at the middle, red (the anchors of Moreland's "cool to warm", 2009).
const DIVERGING: [(u8, u8, u8); 5] = [
    (59, 76, 192),
    (141, 176, 254),
    (242, 242, 242),
    (244, 154, 123),
    (180, 4, 38),
];
/// Dark blue to yellow (viridis' anchors).
const SEQUENTIAL: [(u8, u8, u8); 5] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
];

/// The typical particle spacing: the median distance to the nearest other particle over a
/// sample of up to 200 particles.
fn spacing(pts: &[[f64; 3]]) -> f64 {
    let step = (pts.len() / 200).max(1);
    let mut d: Vec<f64> = pts
        .iter()
        .step_by(step)
        .map(|p| {
            pts.iter()
                .filter(|q| !std::ptr::eq(*q, p))
                .map(|q| (q[0] - p[0]).hypot(q[1] - p[1]))
                .fold(f64::INFINITY, f64::min)
        })
        .filter(|d| d.is_finite() && *d > 0.0)
        .collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(0.0)
}

/// Four significant digits.
fn fmt(v: f64) -> String {
    format!("{v:.4e}")
}

/// The region drawn: --window, else every particle's.
fn window(a: &PlotFieldArgs, pts: &[[f64; 3]]) -> Result<[f64; 4], String> {
    let [x0, x1, y0, y1] = match a.window.as_deref() {
        Some(&[x0, x1, y0, y1]) if x1 > x0 && y1 > y0 => return Ok([x0, x1, y0, y1]),
        Some(w) => {
            return Err(format!(
                "--window {w:?}: needs X0,X1,Y0,Y1 with X0 < X1, Y0 < Y1"
            ));
        }
        None => pts.iter().fold(
            [
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ],
            |[a, b, c, d], p| [a.min(p[0]), b.max(p[0]), c.min(p[1]), d.max(p[1])],
        ),
    };
    Ok(if x1 > x0 && y1 > y0 {
        [x0, x1, y0, y1]
    } else {
        [x0 - 0.5, x1 + 0.5, y0 - 0.5, y1 + 0.5]
    })
}

/// The colour scale's limits: --range, else from the percentiles of the values drawn.
fn scale(range: Option<&[f64]>, values: impl Iterator<Item = f64>) -> Result<(f64, f64), String> {
    let mut finite: Vec<f64> = values.filter(|v| v.is_finite()).collect();
    finite.sort_by(f64::total_cmp);
    let pct = |v: &[f64], q: f64| v.get(((v.len().max(1) - 1) as f64 * q) as usize).copied();
    let (lo, hi) = match (pct(&finite, 0.01), pct(&finite, 0.99)) {
        (Some(a), Some(b)) => (a, b),
        _ => (f64::NAN, f64::NAN),
    };
    let mut magnitude: Vec<f64> = finite.iter().map(|v| v.abs()).collect();
    magnitude.sort_by(f64::total_cmp);
    let m99 = pct(&magnitude, 0.99).unwrap_or(f64::NAN);
    Ok(match range {
        Some(&[l, h]) if h > l && l.is_finite() && h.is_finite() => (l, h),
        Some(r) => return Err(format!("--range {r:?}: needs LO,HI, finite, LO < HI")),
        None if !lo.is_finite() => (-1.0, 1.0),
        None if lo < 0.0 && hi > 0.0 => (-m99, m99),
        None if hi > lo => (lo, hi),
        None => (
            lo - 0.5 * lo.abs().max(1e-12),
            hi + 0.5 * hi.abs().max(1e-12),
        ),
    })
}

pub fn run(a: PlotFieldArgs) -> Result<(), String> {
    let p = read_particles(&a.snapshot, &a.field)?;
    if p.pts.is_empty() {
        return Err(format!("{}: no particles", a.snapshot.display()));
    }
    let plates = read_plates(&a.snapshot)?;
    let region = window(&a, &p.pts)?;
    let [x0, x1, y0, y1] = region;
    let shown: Vec<[f64; 3]> = p
        .pts
        .iter()
        .filter(|q| q[0] >= x0 && q[0] <= x1 && q[1] >= y0 && q[1] <= y1)
        .copied()
        .collect();
    let (lo, hi) = scale(a.range.as_deref(), shown.iter().map(|q| q[2]))?;
    let what = if p.comps > 1 {
        format!("|{}|", a.field)
    } else {
        a.field.clone()
    };
    draw(&a, &p, &what, &shown, &plates, region, (lo, hi))?;
    say!(
        "wrote {} ({} particles, {} from {} to {})",
        a.out.display(),
        shown.len(),
        what,
        fmt(lo),
        fmt(hi)
    );
    Ok(())
}

/// Draws the particles `shown` in `region` coloured over lo..hi (discs of half the
/// particle spacing), the plates, the colour bar.
fn draw(
    a: &PlotFieldArgs,
    p: &Particles,
    what: &str,
    shown: &[[f64; 3]],
    plates: &[Vec<(f64, f64)>],
    [x0, x1, y0, y1]: [f64; 4],
    (lo, hi): (f64, f64),
) -> Result<(), String> {
    let map: &[(u8, u8, u8)] = if lo < 0.0 && hi > 0.0 {
        &DIVERGING
    } else {
        &SEQUENTIAL
    };
    crate::plot::register_font()?;
    let bar = 150;
    let (plot_w, margin, top) = (a.width - bar, 70u32, 50u32);
    let px_per_m = (plot_w - 2 * margin) as f64 / (x1 - x0);
    let height = ((y1 - y0) * px_per_m) as u32 + top + margin;
    let height = height.clamp(250, 10000);
    let err = |e: &dyn std::fmt::Display| format!("cannot draw {}: {e}", a.out.display());
    let root = BitMapBackend::new(&a.out, (a.width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (left, right) = root.split_horizontally(plot_w);
    let title = match p.time {
        Some(t) => format!("{what} at t = {t:.4} s"),
        None => what.to_string(),
    };
    let mut chart = ChartBuilder::on(&left)
        .caption(title, ("sans-serif", 22))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    let radius = ((0.5 * spacing(&p.pts) * px_per_m).round() as i32).max(1);
    let t = |v: f64| (v - lo) / (hi - lo);
    chart
        .draw_series(
            shown
                .iter()
                .filter(|q| q[2].is_finite())
                .map(|q| Circle::new((q[0], q[1]), radius, colour(map, t(q[2])).filled())),
        )
        .map_err(|e| err(&e))?;
    for outline in plates {
        let grey = RGBColor(60, 60, 60).filled();
        chart
            .draw_series(std::iter::once(Polygon::new(outline.clone(), grey)))
            .map_err(|e| err(&e))?;
    }
    // the colour bar
    let mut bar = ChartBuilder::on(&right)
        .margin_top(60)
        .margin_bottom(60)
        .margin_right(70)
        .y_label_area_size(0)
        .right_y_label_area_size(60)
        .caption(what, ("sans-serif", 16))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| err(&e))?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| err(&e))?;
    let n = 200;
    bar.draw_series((0..n).map(|k| {
        let (a, b) = (
            lo + (hi - lo) * k as f64 / n as f64,
            lo + (hi - lo) * (k + 1) as f64 / n as f64,
        );
        Rectangle::new([(0.0, a), (1.0, b)], colour(map, t(0.5 * (a + b))).filled())
    }))
    .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}
