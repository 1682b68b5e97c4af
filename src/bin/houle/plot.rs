//! `houle plot PROBES --out FILE.png [--columns a,b]`: the time series of a probes.csv as a
//! PNG (plotters, a pure-Rust bitmap backend; the labels use a TrueType font read at run
//! time: $HOULE_FONT, else DejaVu Sans where Debian's fonts-dejavu-core puts it).

use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// `houle plot`.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// A probes.csv written by `houle run` (a header `time,<names>`).
    probes: PathBuf,
    /// The PNG to write.
    #[arg(long)]
    out: PathBuf,
    /// The columns to draw, comma-separated (default: every column but time).
    #[arg(long, value_delimiter = ',')]
    columns: Option<Vec<String>>,
    /// Image width and height in pixels.
    #[arg(long, default_value_t = 1200, value_parser = clap::value_parser!(u32).range(200..=10000))]
    width: u32,
    #[arg(long, default_value_t = 700, value_parser = clap::value_parser!(u32).range(150..=10000))]
    height: u32,
}

/// Fonts tried when $HOULE_FONT is not set.
const FONTS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
];

pub(crate) fn register_font() -> Result<(), String> {
    let (path, bytes) = match std::env::var("HOULE_FONT") {
        Ok(p) => {
            let b = std::fs::read(&p).map_err(|e| format!("HOULE_FONT = {p}: cannot read: {e}"))?;
            (p, b)
        }
        Err(_) => FONTS
            .iter()
            .find_map(|p| std::fs::read(p).ok().map(|b| (p.to_string(), b)))
            .ok_or_else(|| {
                format!(
                    "no TrueType font for the labels: none of {FONTS:?}; install Debian's \
                     fonts-dejavu-core or set HOULE_FONT to a .ttf file"
                )
            })?,
    };
    // plotters keeps the font for the process: leak the bytes once
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
        .map_err(|_| format!("{path}: not a TrueType font plotters can read"))
}

/// The header and the rows of a probes CSV.
fn read(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| format!("{}: empty", path.display()))?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    if header.first().map(String::as_str) != Some("time") {
        return Err(format!(
            "{}: the header does not start with `time`",
            path.display()
        ));
    }
    let mut rows = Vec::new();
    for (i, l) in lines.enumerate() {
        let r: Result<Vec<f64>, _> = l.split(',').map(|v| v.trim().parse::<f64>()).collect();
        match r {
            Ok(r) if r.len() == header.len() => rows.push(r),
            _ => {
                return Err(format!(
                    "{}, line {}: not {} numbers",
                    path.display(),
                    i + 2,
                    header.len()
                ));
            }
        }
    }
    if rows.len() < 2 {
        return Err(format!(
            "{}: {} rows; a plot needs 2",
            path.display(),
            rows.len()
        ));
    }
    Ok((header, rows))
}

/// Draws columns of `probes` against time into the PNG `out`.
pub fn plot(
    probes: &Path,
    out: &Path,
    columns: Option<&[String]>,
    size: (u32, u32),
) -> Result<(), String> {
    let (header, rows) = read(probes)?;
    let picked: Vec<usize> = match columns {
        Some(names) => names
            .iter()
            .map(|n| {
                header
                    .iter()
                    .position(|h| h == n && n != "time")
                    .ok_or_else(|| format!("--columns: no column `{n}` in {}", probes.display()))
            })
            .collect::<Result<_, _>>()?,
        None => (1..header.len()).collect(),
    };
    if picked.is_empty() {
        return Err(format!("{}: no column to draw", probes.display()));
    }
    register_font()?;
    let (t0, t1) = (rows[0][0], rows[rows.len() - 1][0]);
    let finite = rows
        .iter()
        .flat_map(|r| picked.iter().map(move |&c| r[c]))
        .filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return Err(format!(
            "{}: the columns hold no finite value",
            probes.display()
        ));
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-12)
    };
    let err = |e: &dyn std::fmt::Display| format!("cannot draw {}: {e}", out.display());
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let title = probes.display().to_string();
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    for (k, &c) in picked.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(
                rows.iter()
                    .filter(|r| r[c].is_finite())
                    .map(|r| (r[0], r[c])),
                color.stroke_width(2),
            ))
            .map_err(|e| err(&e))?
            .label(header[c].clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

pub fn run(a: PlotArgs) -> Result<(), String> {
    plot(&a.probes, &a.out, a.columns.as_deref(), (a.width, a.height))?;
    say!("wrote {}", a.out.display());
    Ok(())
}
