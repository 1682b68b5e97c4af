//! `houle reflect DIR/probes.csv --method mansard-funke --gauges g_3,g_4,g_6 --frequency 1.224
//! --window 10,20 [--positions x1,x2,x3 --depth h] [--json]`: incident and reflected wave
//! heights and the reflection coefficient from gauge records (houle::analysis::reflection).

use houle::analysis::{reflection, waves};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Method {
    /// Two gauges, exact (Goda & Suzuki 1976).
    GodaSuzuki,
    /// Three gauges, least squares (Mansard & Funke 1980).
    MansardFunke,
    /// The seed's envelope of nodes and antinodes: three or more gauges spanning half a
    /// wavelength.
    Envelope,
}

/// `houle reflect`.
#[derive(clap::Args)]
#[command(
    after_help = "The gauges' positions and the depth come from --positions and \
    --depth or, when those are left out, from DIR/scene.toml next to the probes file (which \
    `houle run` writes): the x of each elevation gauge (arrays included) and the still-water depth (wavemaker.depth, or the top of the highest fluid box above the bottom); gravity \
    from the scene's fluid.gravity (else 9.81 m/s²)."
)]
pub struct ReflectArgs {
    /// A probes.csv written by `houle run` (a header `time,<names>`).
    probes: PathBuf,
    #[arg(long, value_enum)]
    method: Method,
    /// The gauges' columns, comma-separated, along +x (away from the wavemaker).
    #[arg(long, value_delimiter = ',', required = true)]
    gauges: Vec<String>,
    /// The wave's frequency (Hz).
    #[arg(long, value_parser = super::positive)]
    frequency: f64,
    /// The analysed time window START,END (s): whole periods of the steady wave.
    #[arg(long, value_delimiter = ',', num_args = 1, required = true)]
    window: Vec<f64>,
    /// The gauges' x (m), in the order of --gauges.
    #[arg(long, value_delimiter = ',')]
    positions: Option<Vec<f64>>,
    /// The still-water depth (m).
    #[arg(long, value_parser = super::positive)]
    depth: Option<f64>,
    /// Print a JSON object (reflection_coefficient, incident_height, reflected_height, and
    /// incident_amplitude, reflected_amplitude: [re, im] of the complex amplitude A, m, with
    /// η = Re(A e^{iωt}), at x = 0 for mansard-funke, at the first gauge for goda-suzuki,
    /// phase 0 for envelope).
    #[arg(long)]
    json: bool,
}

/// The columns `names` of a probes.csv, over the rows with START <= time <= END; `flag`
/// names the option that gave them, in the messages.
pub fn records(
    path: &Path,
    flag: &str,
    names: &[String],
    window: (f64, f64),
) -> Result<(Vec<f64>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    if header.first() != Some(&"time") {
        return Err(format!(
            "{}: not a probes.csv (no `time` column first)",
            path.display()
        ));
    }
    let cols: Vec<usize> = names
        .iter()
        .map(|n| {
            header.iter().position(|h| h == n).ok_or(format!(
                "{flag}: no column `{n}` in {} (its columns: {})",
                path.display(),
                header[1..].join(", ")
            ))
        })
        .collect::<Result<_, _>>()?;
    let (mut t, mut eta) = (Vec::new(), vec![Vec::new(); names.len()]);
    for (i, line) in lines.enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{} line {}: {e}", path.display(), i + 2))?;
        if v.len() != header.len() {
            return Err(format!(
                "{} line {}: {} values for {} columns",
                path.display(),
                i + 2,
                v.len(),
                header.len()
            ));
        }
        if v[0] >= window.0 && v[0] <= window.1 {
            t.push(v[0]);
            for (e, &c) in eta.iter_mut().zip(&cols) {
                e.push(v[c]);
            }
        }
    }
    Ok((t, eta))
}

/// Positions (the gauges' elevation-probe x), depth and gravity from DIR/scene.toml.
fn from_scene(probes: &Path, names: &[String]) -> Result<(Vec<f64>, f64, f64), String> {
    let path = probes.with_file_name("scene.toml");
    let scene = houle::Scene::from_file(&path).map_err(|e| {
        format!(
            "--positions and --depth left out, and {} cannot be used: {e}",
            path.display()
        )
    })?;
    let columns = scene.probe_columns();
    let x = names
        .iter()
        .map(|n| {
            columns
                .iter()
                .find(|c| &c.name == n && c.kind == houle::scene::ProbeKind::Elevation)
                .map(|c| c.point[0])
                .ok_or(format!(
                    "--gauges: `{n}` is not an elevation gauge in {}",
                    path.display()
                ))
        })
        .collect::<Result<_, _>>()?;
    let g = scene.gravity_norm();
    let depth = scene.wave_depth();
    Ok((x, depth, g))
}

pub fn run(a: ReflectArgs) -> Result<(), String> {
    let &[start, end] = a.window.as_slice() else {
        return Err(format!("--window {:?}: needs START,END", a.window));
    };
    if start.is_nan() || end.is_nan() || start >= end {
        return Err(format!("--window {start},{end}: START must be before END"));
    }
    let need = match a.method {
        Method::GodaSuzuki => a.gauges.len() == 2,
        Method::MansardFunke => a.gauges.len() == 3,
        Method::Envelope => a.gauges.len() >= 3,
    };
    if !need {
        return Err(format!(
            "--gauges {}: {:?} takes {}",
            a.gauges.join(","),
            a.method,
            match a.method {
                Method::GodaSuzuki => "2 gauges",
                Method::MansardFunke => "3 gauges",
                Method::Envelope => "3 or more gauges",
            }
        ));
    }
    let (x, depth, g) = match (&a.positions, a.depth) {
        (Some(x), Some(h)) => (x.clone(), h, 9.81),
        (None, None) => from_scene(&a.probes, &a.gauges)?,
        _ => {
            return Err("--positions and --depth go together (or both from DIR/scene.toml)".into());
        }
    };
    if x.len() != a.gauges.len() || x.iter().any(|v| !v.is_finite()) {
        return Err(format!(
            "--positions {x:?}: needs one finite x per gauge ({})",
            a.gauges.len()
        ));
    }
    let (t, eta) = records(&a.probes, "--gauges", &a.gauges, (start, end))?;
    let omega = 2.0 * std::f64::consts::PI * a.frequency;
    if t.len() < 3 || t.last().unwrap_or(&start) - t[0] < 2.0 * std::f64::consts::PI / omega {
        return Err(format!(
            "--window {start},{end}: {} rows of {} fall in it; needs at least one wave period",
            t.len(),
            a.probes.display()
        ));
    }
    let amp: Vec<_> = eta
        .iter()
        .map(|e| reflection::harmonic(&t, e, omega))
        .collect::<Result<_, _>>()?;
    let k = waves::wavenumber(omega, depth, g);
    let method = match a.method {
        Method::GodaSuzuki => reflection::Method::GodaSuzuki,
        Method::MansardFunke => reflection::Method::MansardFunke,
        Method::Envelope => reflection::Method::Envelope,
    };
    let s = reflection::separate(method, &amp, &x, k)?;
    let l = 2.0 * std::f64::consts::PI / k;
    if a.json {
        say!(
            "{{\"method\": \"{:?}\", \"frequency\": {}, \"wavelength\": {l}, \"reflection_coefficient\": {}, \"incident_height\": {}, \"reflected_height\": {}, \"incident_amplitude\": [{}, {}], \"reflected_amplitude\": [{}, {}]}}",
            a.method,
            a.frequency,
            s.reflection_coefficient(),
            s.incident_height(),
            s.reflected_height(),
            s.incident.re,
            s.incident.im,
            s.reflected.re,
            s.reflected.im
        );
    } else {
        say!(
            "{:?} over {start}..{end} s ({} rows), f = {} Hz, L = {l:.4} m: incident height {:.6} m, reflected height {:.6} m, reflection coefficient {:.4}",
            a.method,
            t.len(),
            a.frequency,
            s.incident_height(),
            s.reflected_height(),
            s.reflection_coefficient()
        );
    }
    Ok(())
}
