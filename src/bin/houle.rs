//! The command-line runner: `houle run SCENE.toml --out DIR`.

use houle::Simulation;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: houle run SCENE.toml --out DIR [--threads N] [--end-time T] [--quiet]

Steps the scene to end_time (or T) and writes DIR/probes.csv: a header
`time,<probe names in scene order>` and one row per output.probe_interval.
When the scene sets output.vtk_interval, DIR/particles_NNNNNN.vtk snapshots are written too.
Threads: --threads, else HOULE_NUM_THREADS, else RAYON_NUM_THREADS, else all cores.";

struct Args {
    scene: PathBuf,
    out: PathBuf,
    threads: Option<usize>,
    end_time: Option<f64>,
    quiet: bool,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let mut it = args.iter();
    match it.next().map(String::as_str) {
        Some("run") => {}
        Some("-h") | Some("--help") | None => return Err(USAGE.into()),
        Some(other) => return Err(format!("unknown command `{other}`\n{USAGE}")),
    }
    let mut scene = None;
    let mut out = None;
    let mut threads = None;
    let mut end_time = None;
    let mut quiet = false;
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or(format!("{name} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--out" => out = Some(PathBuf::from(value("--out")?)),
            "--threads" => {
                let v = value("--threads")?;
                threads = Some(
                    v.parse::<usize>()
                        .ok()
                        .filter(|n| *n > 0)
                        .ok_or(format!("--threads {v}: not a positive integer"))?,
                );
            }
            "--end-time" => {
                let v = value("--end-time")?;
                end_time = Some(
                    v.parse::<f64>()
                        .ok()
                        .filter(|t| *t > 0.0 && t.is_finite())
                        .ok_or(format!("--end-time {v}: not a positive number"))?,
                );
            }
            "--quiet" => quiet = true,
            "-h" | "--help" => return Err(USAGE.into()),
            s if s.starts_with('-') => return Err(format!("unknown option `{s}`\n{USAGE}")),
            s => {
                if scene.is_some() {
                    return Err(format!("unexpected argument `{s}`\n{USAGE}"));
                }
                scene = Some(PathBuf::from(s));
            }
        }
    }
    Ok(Args {
        scene: scene.ok_or(format!("missing SCENE.toml\n{USAGE}"))?,
        out: out.ok_or(format!("missing --out DIR\n{USAGE}"))?,
        threads,
        end_time,
        quiet,
    })
}

fn threads_from_env() -> Option<usize> {
    ["HOULE_NUM_THREADS", "RAYON_NUM_THREADS"]
        .iter()
        .find_map(|k| {
            std::env::var(k)
                .ok()
                .and_then(|v| v.parse::<usize>().ok())
                .filter(|n| *n > 0)
        })
}

fn run(args: Args) -> Result<(), String> {
    if let Some(n) = args.threads.or_else(threads_from_env) {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| e.to_string())?;
    }
    let mut sim = Simulation::from_file(&args.scene).map_err(|e| e.to_string())?;
    let end = args.end_time.unwrap_or(sim.scene().end_time);
    let interval = sim.scene().output.probe_interval;
    let vtk = sim.scene().output.vtk_interval;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let csv_path = args.out.join("probes.csv");
    let f = std::fs::File::create(&csv_path)
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    let mut csv = std::io::BufWriter::new(f);
    let io = |e: std::io::Error| format!("cannot write {}: {e}", csv_path.display());
    write!(csv, "time").map_err(io)?;
    for name in sim.probe_names() {
        write!(csv, ",{name}").map_err(io)?;
    }
    writeln!(csv).map_err(io)?;

    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new((end * 1000.0).ceil() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} t = {msg} ETA {eta}")
            .map_err(|e| e.to_string())?
            .progress_chars("=> "),
    );
    let started = Instant::now();
    let mut k: u64 = 0;
    let mut next_vtk = 0;
    let write_row =
        |sim: &Simulation, csv: &mut std::io::BufWriter<std::fs::File>| -> Result<(), String> {
            write!(csv, "{}", sim.time()).map_err(io)?;
            for v in sim.probe_values() {
                write!(csv, ",{v}").map_err(io)?;
            }
            writeln!(csv).map_err(io)
        };
    let mut result = Ok(());
    loop {
        let t = k as f64 * interval;
        if t > end * (1.0 + 1e-12) {
            break;
        }
        if let Err(e) = sim.advance(t) {
            result = Err(e.to_string());
            break;
        }
        write_row(&sim, &mut csv)?;
        if let Some(dv) = vtk
            && t + 1e-12 >= next_vtk as f64 * dv
        {
            let path = args.out.join(format!("particles_{next_vtk:06}.vtk"));
            houle::vtk::write_particles(&sim, &path).map_err(|e| e.to_string())?;
            next_vtk += 1;
        }
        let el = started.elapsed().as_secs_f64().max(1e-9);
        bar.set_position((sim.time() * 1000.0) as u64);
        bar.set_message(format!(
            "{:.3} s, {:.0} steps/s",
            sim.time(),
            sim.stats().steps as f64 / el
        ));
        k += 1;
    }
    csv.flush().map_err(io)?;
    bar.finish_and_clear();
    let st = sim.stats();
    let el = started.elapsed().as_secs_f64();
    if !args.quiet {
        eprintln!(
            "houle: {} particles, t = {:.4} s, {} steps, {} wall reflections, {:.1} s wall, {:.2e} pair interactions/s; wrote {}",
            sim.particle_count(),
            sim.time(),
            st.steps,
            st.wall_reflections,
            el,
            st.pair_interactions as f64 / el.max(1e-9),
            csv_path.display()
        );
    }
    result
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match parse(&args).and_then(run) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("houle: {e}");
            ExitCode::FAILURE
        }
    }
}
