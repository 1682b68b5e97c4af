//! `houle sea-state DIR/probes.csv --gauge g_0 --window 4,64 [--duration 60 --band 0.625,3.125]
//! [--json]`: the significant height and the peak period of an irregular sea at one gauge,
//! on the frequency bins of the paddle's periodic sea (houle::analysis::sea_state).

use houle::analysis::sea_state;
use houle::scene::{MotionKind, WavemakerSpec};
use houle::wavemaker::jonswap_components;
use std::path::{Path, PathBuf};

/// `houle sea-state`.
#[derive(clap::Args)]
#[command(
    after_help = "--duration and --band, when left out, and the target Hs and Tp printed \
    beside the measured ones come from DIR/scene.toml next to the probes file (which `houle \
    run` writes): its irregular wavemaker's duration, min_frequency and max_frequency (by \
    default 0.5 / peak_period and 2.5 / peak_period), significant_height and peak_period \
    (with a --band narrower than the sea's, the target Hs is that of the sea's components \
    in the band). \
    The window should span one duration, from after the ramp and the slowest components' \
    travel to the gauge: the sea repeats every duration seconds, so each component then \
    falls on one bin."
)]
pub struct SeaStateArgs {
    /// A probes.csv written by `houle run` (a header `time,<names>`).
    probes: PathBuf,
    /// The elevation gauge's column.
    #[arg(long)]
    gauge: String,
    /// The analysed time window START,END (s): one duration of the sea.
    #[arg(long, value_delimiter = ',', num_args = 1, required = true)]
    window: Vec<f64>,
    /// The sea's repetition period (s): the bins are every 1/duration Hz.
    #[arg(long, value_parser = super::positive)]
    duration: Option<f64>,
    /// The band LO,HI (Hz) whose bins make up the sea.
    #[arg(long, value_delimiter = ',', num_args = 1)]
    band: Option<Vec<f64>>,
    /// Print a JSON object (significant_height, peak_period, target_significant_height — over
    /// the band — and target_peak_period when the scene has them, bins: [[frequency,
    /// amplitude], ...]).
    #[arg(long)]
    json: bool,
}

/// The irregular wavemaker of DIR/scene.toml, if it can be read and has one.
fn scene_sea(probes: &Path) -> Result<WavemakerSpec, String> {
    let path = probes.with_file_name("scene.toml");
    let scene = houle::Scene::from_file(&path)
        .map_err(|e| format!("{} cannot be used: {e}", path.display()))?;
    match scene.wavemaker {
        Some(w) if w.motion == MotionKind::Irregular => Ok(w),
        _ => Err(format!(
            "{} has no [wavemaker] with motion = \"irregular\"",
            path.display()
        )),
    }
}

/// The target (Hs, Tp) of the scene's sea over the analysed band: the whole sea's Hs when
/// the band's bins (every 1/duration Hz) hold all of its components, else that of the
/// components they hold (a band narrower than the sea is compared with its share).
fn band_target(w: &WavemakerSpec, duration: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    let (hs, tp) = w.significant_height.zip(w.peak_period)?;
    let (sea_lo, sea_hi) = w.band();
    let comps = jonswap_components(hs, tp, w.jonswap_gamma(), w.duration?, sea_lo, sea_hi);
    // the bins of analysis::sea_state: k / duration for k from ceil(lo T) to floor(hi T)
    let (first, last) = ((lo * duration).ceil(), (hi * duration).floor());
    let inside = |f: f64| (first..=last).contains(&(f * duration).round());
    if comps.iter().all(|&(f, _)| inside(f)) {
        return Some((hs, tp));
    }
    let m0: f64 = comps
        .iter()
        .filter(|&&(f, _)| inside(f))
        .map(|(_, a)| a * a / 2.0)
        .sum();
    Some((4.0 * m0.sqrt(), tp))
}

pub fn run(a: SeaStateArgs) -> Result<(), String> {
    let &[start, end] = a.window.as_slice() else {
        return Err(format!("--window {:?}: needs START,END", a.window));
    };
    if start.is_nan() || end.is_nan() || start >= end {
        return Err(format!("--window {start},{end}: START must be before END"));
    }
    let band = match &a.band {
        Some(b) => match *b.as_slice() {
            [lo, hi] if 0.0 < lo && lo < hi && hi.is_finite() => Some((lo, hi)),
            [lo, hi] => return Err(format!("--band {lo},{hi}: needs 0 < LO < HI (Hz)")),
            _ => return Err(format!("--band {b:?}: needs LO,HI")),
        },
        None => None,
    };
    // the scene is needed only for what the command line leaves out
    let sea = if a.duration.is_none() || band.is_none() {
        Some(scene_sea(&a.probes).map_err(|e| format!("--duration or --band left out: {e}"))?)
    } else {
        scene_sea(&a.probes).ok()
    };
    let duration = a
        .duration
        .or(sea.as_ref().and_then(|w| w.duration))
        .ok_or("--duration: needed (the scene gives none)")?;
    let (lo, hi) = match (band, &sea) {
        (Some(b), _) => b,
        (None, Some(w)) => w.band(),
        (None, None) => return Err("--band: needed (the scene gives none)".into()),
    };
    let gauge = std::slice::from_ref(&a.gauge);
    let (t, eta) = super::reflect::records(&a.probes, "--gauge", gauge, (start, end))?;
    let s = sea_state::sea_state(&t, &eta[0], duration, lo, hi)
        .map_err(|e| format!("--window {start},{end}: {e}"))?;
    let target = sea.as_ref().and_then(|w| band_target(w, duration, lo, hi));
    if a.json {
        let bins: Vec<String> = s.bins.iter().map(|(f, a)| format!("[{f}, {a}]")).collect();
        let target = target.map_or(String::new(), |(hs, tp)| {
            format!(", \"target_significant_height\": {hs}, \"target_peak_period\": {tp}")
        });
        say!(
            "{{\"gauge\": \"{}\", \"duration\": {duration}, \"band\": [{lo}, {hi}], \"significant_height\": {}, \"peak_period\": {}{target}, \"bins\": [{}]}}",
            a.gauge,
            s.significant_height,
            s.peak_period,
            bins.join(", ")
        );
    } else {
        let target = target.map_or(String::new(), |(hs, tp)| {
            // to the µm, without trailing zeros (the scene's 0.02 prints as 0.02)
            let shown = format!("{hs:.6}");
            format!(
                " (target {} m, {:+.2} %; {tp} s)",
                shown.trim_end_matches('0').trim_end_matches('.'),
                100.0 * (s.significant_height / hs - 1.0)
            )
        });
        say!(
            "{} over {start}..{end} s ({} rows), bins every {:.4} Hz over [{lo}, {hi}] Hz: Hs = {:.6} m, Tp = {:.4} s{target}",
            a.gauge,
            t.len(),
            1.0 / duration,
            s.significant_height,
            s.peak_period
        );
    }
    Ok(())
}
