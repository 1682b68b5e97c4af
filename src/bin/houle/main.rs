//! The command line: `houle run SCENE.toml --out DIR` (the runner) and `houle reflect`
//! (reflection analysis of its probes); `houle --help` and each subcommand's --help.

use clap::{Parser, Subcommand};
use houle::Simulation;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// `println!` for the subcommands' results: a reader that closes the pipe early
/// (`houle plate-theory ... | head -1`) ends the output quietly instead of a panic; any other
/// failure to write is the command's error.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::stdout_line(format_args!($($arg)*))?
    };
}

/// Writes one line to stdout (see `say!`).
fn stdout_line(text: std::fmt::Arguments) -> Result<(), String> {
    match writeln!(std::io::stdout().lock(), "{text}") {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(format!("stdout: {e}")),
        _ => Ok(()),
    }
}

mod analysis_json;
mod paddle_theory;
mod plate_theory;
mod plot;
mod plot_field;
mod reflect;
mod schedule;
mod sea_state;
mod snapshots;
mod work;

/// Houle: weakly-compressible SPH for coastal engineering. Each subcommand has --help.
#[derive(Parser)]
#[command(name = "houle", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Steps a scene to its end time, writing the probes to DIR/probes.csv.
    ///
    /// DIR/probes.csv has a header `time,<probe names in scene order>` and one row per
    /// output.probe_interval, the last at the end time; DIR/warnings.txt lists valid but
    /// doubtful scene values (also printed); DIR/scene.toml is the scene as run;
    /// DIR/work.toml the run's particles, steps, pair interactions, mean neighbour count,
    /// threads and wall seconds; with output.vtk_interval, DIR/particles_NNNNNN.vtp are
    /// particle snapshots, indexed by time in DIR/particles.pvd (ParaView), the plates'
    /// outlines in DIR/plates.vtp (output.vtk_format = "legacy": particles_NNNNNN.vtk).
    Run(Args),
    /// Incident and reflected waves from the gauges of a probes.csv, at one frequency.
    ///
    /// Prints the incident and reflected heights and the reflection coefficient (--json:
    /// an object with reflection_coefficient, incident_height, reflected_height).
    Reflect(reflect::ReflectArgs),
    /// The significant height and peak period of an irregular sea at one gauge.
    ///
    /// On the bins of the paddle's periodic sea (every 1/duration Hz): Hs = 4 sqrt(m0) and
    /// Tp from the largest bin (--json: an object with significant_height, peak_period and
    /// the bins).
    SeaState(sea_state::SeaStateArgs),
    /// Draws the time series of a probes.csv into a PNG.
    ///
    /// Every column but time, or those of --columns, against time; the labels need a
    /// TrueType font ($HOULE_FONT, else DejaVu Sans of Debian's fonts-dejavu-core).
    Plot(plot::PlotArgs),
    /// A 2D snapshot's particles coloured by one field, as a PNG.
    ///
    /// SNAPSHOT is a .vtp of `houle run` (or the .pvtp of an MPI run); --field names one
    /// of its arrays (the scene's output.fields: vorticity, pressure, ...; a vector by its
    /// magnitude). A field of both signs gets a diverging colour map symmetric about zero,
    /// else a sequential one; the plates of DIR/plates.vtp are drawn in grey.
    PlotField(plot_field::PlotFieldArgs),
    /// Reflection and transmission of a thin submerged horizontal plate, linear theory.
    ///
    /// Prints the reflection and transmission coefficients (--json: an object with
    /// reflection_coefficient and transmission_coefficient, the moduli).
    PlateTheory(plate_theory::PlateTheoryArgs),
    /// The second-order piston paddle of a regular wave, wavemaker theory.
    ///
    /// Prints the free second harmonic a sinusoidal paddle emits, the full theory's and
    /// Madsen's corrections, and what Madsen's leaves (--json: an object).
    PaddleTheory(paddle_theory::PaddleTheoryArgs),
}

fn positive(v: &str) -> Result<f64, String> {
    v.parse::<f64>()
        .ok()
        .filter(|t| *t > 0.0 && t.is_finite())
        .ok_or(format!("{v}: not a positive number"))
}

/// `houle run`.
#[derive(clap::Args)]
#[command(
    after_help = "Threads: --threads, else HOULE_NUM_THREADS, else RAYON_NUM_THREADS, \
    else all cores. --mpi (a houle built with the Cargo feature mpi, started by mpirun) \
    decomposes the scene over MPI_COMM_WORLD; rank 0 writes probes.csv (bitwise the serial \
    file), each rank its particles to particles_NNNNNN_rankR.vtp and rank 0 \
    particles_NNNNNN.pvtp over them (.vtk with output.vtk_format = \"legacy\")."
)]
struct Args {
    /// The scene file (TOML; docs/SCENE.md). Not with --restart.
    #[arg(required_unless_present = "restart", conflicts_with = "restart")]
    scene: Option<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Continue the run of this checkpoint bit for bit (the scene comes from it);
    /// DIR/probes.csv keeps its rows before the checkpoint's time and goes on, so that it
    /// equals the file of a run that was never stopped.
    #[arg(long, value_name = "CHECKPOINT")]
    restart: Option<PathBuf>,
    /// Worker threads.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    threads: Option<u64>,
    /// Stop at T seconds instead of the scene's end_time.
    #[arg(long, value_name = "T", value_parser = positive)]
    end_time: Option<f64>,
    /// Write DIR/checkpoint.houle (atomically: a run killed while writing keeps the
    /// previous one) at the first probe row at or after every multiple of C seconds, and at
    /// the end.
    #[arg(long, value_name = "C", value_parser = positive)]
    checkpoint_interval: Option<f64>,
    /// No progress bar and no summary (warnings are still printed).
    #[arg(long)]
    quiet: bool,
    /// Decompose over the ranks of MPI_COMM_WORLD (under mpirun).
    #[arg(long)]
    mpi: bool,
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

/// Whether `ok` holds on every rank (a failure on one rank stops all of them together);
/// the error is the local one, or `other` on the ranks where it did not happen.
fn agree(
    host: Option<&host::Host>,
    r: Result<(), String>,
    other: impl FnOnce() -> String,
) -> Result<(), String> {
    let ok = host.map_or(r.is_ok(), |h| h.all(r.is_ok()));
    if ok {
        Ok(())
    } else {
        Err(r.err().unwrap_or_else(other))
    }
}

/// probes.csv, written by rank 0 only (every rank has the same values).
struct Probes {
    path: PathBuf,
    csv: Option<std::io::BufWriter<std::fs::File>>,
}

impl Probes {
    fn io(&self, e: std::io::Error) -> String {
        format!("cannot write {}: {e}", self.path.display())
    }

    /// Creates DIR/probes.csv with its header; on a restart at time `t`, keeps the rows
    /// of an existing file before `t` (a run killed after its checkpoint wrote more) and
    /// goes on after them.
    fn open(dir: &Path, sim: &Simulation, restart_at: Option<f64>) -> Result<Probes, String> {
        let path = dir.join("probes.csv");
        let mut header = String::from("time");
        for name in sim.probe_names() {
            header.push(',');
            header.push_str(&name);
        }
        let mut kept = Vec::new();
        if let Some(t) = restart_at
            && let Ok(old) = std::fs::read_to_string(&path)
        {
            let mut lines = old.lines();
            if lines.next() != Some(header.as_str()) {
                return Err(format!(
                    "{}: its header is not `{header}`: not this run's probes",
                    path.display()
                ));
            }
            // whole rows before t; a row cut short by a kill after the checkpoint, or any
            // later row, ends what is kept
            let columns = header.split(',').count();
            let before = |l: &&str| {
                let v: Vec<Option<f64>> = l.split(',').map(|x| x.parse::<f64>().ok()).collect();
                v.len() == columns && v.iter().all(Option::is_some) && v[0].is_some_and(|t0| t0 < t)
            };
            kept.extend(lines.take_while(before).map(str::to_string));
        }
        let mut p = Probes { path, csv: None };
        let f = std::fs::File::create(&p.path).map_err(|e| p.io(e))?;
        let mut w = std::io::BufWriter::new(f);
        writeln!(w, "{header}").map_err(|e| p.io(e))?;
        for l in kept {
            writeln!(w, "{l}").map_err(|e| p.io(e))?;
        }
        p.csv = Some(w);
        Ok(p)
    }

    /// Writes the row of `values` (the probes at the current time) on rank 0.
    fn row(&mut self, sim: &Simulation, values: Vec<f64>) -> Result<(), String> {
        let Some(csv) = self.csv.as_mut() else {
            return Ok(());
        };
        let mut line = format!("{}", sim.time());
        for v in values {
            line.push_str(&format!(",{v}"));
        }
        writeln!(csv, "{line}").map_err(|e| format!("cannot write {}: {e}", self.path.display()))
    }

    fn flush(&mut self) -> Result<(), String> {
        match self.csv.as_mut() {
            Some(w) => w
                .flush()
                .map_err(|e| format!("cannot write {}: {e}", self.path.display())),
            None => Ok(()),
        }
    }
}

/// Prints the simulation's warnings and writes DIR/warnings.txt and DIR/scene.toml (rank 0).
fn write_warnings(sim: &Simulation, dir: &Path) -> Result<(), String> {
    let warnings = sim.warnings();
    for w in warnings {
        eprintln!("houle: warning: {w}");
    }
    let text: String = warnings.iter().map(|w| format!("{w}\n")).collect();
    let path = dir.join("warnings.txt");
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    // the scene as run, for `houle reflect` and the record
    let path = dir.join("scene.toml");
    std::fs::write(&path, sim.scene().to_toml())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Prints the warnings that stepping added since the first `seen` (the guardrails measured
/// while stepping) and appends them to DIR/warnings.txt (rank 0; every rank has the same).
fn new_warnings(sim: &Simulation, dir: &Path, seen: &mut usize) -> Result<(), String> {
    let warnings = sim.warnings();
    if warnings.len() <= *seen {
        return Ok(());
    }
    let fresh = &warnings[*seen..];
    *seen = warnings.len();
    if sim.rank().0 != 0 {
        return Ok(());
    }
    for w in fresh {
        eprintln!("houle: warning: {w}");
    }
    let path = dir.join("warnings.txt");
    let text: String = fresh.iter().map(|w| format!("{w}\n")).collect();
    std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(&path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn create(args: &Args, host: Option<&host::Host>) -> Result<Simulation, String> {
    match (host, &args.scene, &args.restart) {
        (Some(h), Some(scene), _) => h.create(scene),
        (Some(h), None, Some(ckpt)) => h.load(ckpt),
        (None, Some(scene), _) => Simulation::from_file(scene).map_err(|e| e.to_string()),
        (None, None, Some(ckpt)) => Simulation::load(ckpt).map_err(|e| e.to_string()),
        (_, None, None) => unreachable!("parse requires a scene or a checkpoint"),
    }
}

fn run(args: Args) -> Result<(), String> {
    if let Some(n) = args.threads.map(|n| n as usize).or_else(threads_from_env) {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| e.to_string())?;
    }
    // the host (MPI) outlives the simulation: it is declared first, so dropped last
    let host = if args.mpi {
        Some(host::Host::init()?)
    } else {
        None
    };
    let host = host.as_ref();
    let mut sim = create(&args, host)?;
    let root = sim.rank().0 == 0;
    let end = args.end_time.unwrap_or(sim.scene().end_time);
    // a bounded loop: the rows (and snapshots) up to the end are counted before the first
    houle::limits::check_output(sim.scene(), end).map_err(|e| e.to_string())?;
    let made = std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()));
    agree(host, made, || {
        "another rank could not create the output directory".into()
    })?;
    let local = if root {
        write_warnings(&sim, &args.out)
    } else {
        Ok(())
    };
    agree(host, local, || {
        "rank 0 could not write warnings.txt or scene.toml".into()
    })?;
    let restart_at = args.restart.as_ref().map(|_| sim.time());
    let opened = if root {
        Probes::open(&args.out, &sim, restart_at).map(Some)
    } else {
        Ok(None)
    };
    let mut probes = match opened {
        Ok(p) => p,
        Err(e) => return agree(host, Err(e), String::new),
    };
    agree(host, Ok(()), || "rank 0 could not write probes.csv".into())?;
    let started = Instant::now();
    let mut result = step_to_end(&args, host, &mut sim, probes.as_mut(), end);
    let el = started.elapsed().as_secs_f64();
    let flushed = probes.as_mut().map_or(Ok(()), Probes::flush);
    if let Err(e) = agree(host, flushed, || "rank 0 could not write probes.csv".into())
        && result.is_ok()
    {
        result = Err(e);
    }
    let wrote = work::write(&sim, host, el, &args.out).and(if root {
        analysis_json::write(&sim, &args.out)
    } else {
        Ok(())
    });
    if root && sim.scene().output.plot {
        // the probes are written; a plot that cannot be drawn is reported, the run stands
        let png = args.out.join("probes.png");
        if let Err(e) = plot::plot(&args.out.join("probes.csv"), &png, None, (1200, 700)) {
            eprintln!("houle: output.plot: {e}");
        }
    }
    if let Err(e) = agree(host, wrote, || {
        "rank 0 could not write work.toml or analysis.json".into()
    }) && result.is_ok()
    {
        result = Err(e);
    }
    if !args.quiet {
        work::summary(&sim, host, el, &args.out);
    }
    drop(sim);
    result
}

/// The main loop: rows, snapshots and checkpoints until the end time.
fn step_to_end(
    args: &Args,
    host: Option<&host::Host>,
    sim: &mut Simulation,
    mut probes: Option<&mut Probes>,
    end: f64,
) -> Result<(), String> {
    let (rank, _) = sim.rank();
    let bar = if args.quiet || rank != 0 {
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
    let mut plan = schedule::Schedule::new(sim, end, args.checkpoint_interval);
    let resumed = args.restart.as_ref().map(|_| sim.time());
    let mut snaps = match snapshots::Snapshots::new(sim, &args.out, resumed) {
        Ok(s) => s,
        Err(e) => return agree(host, Err(e), String::new),
    };
    agree(host, Ok(()), || {
        "rank 0 could not read particles.pvd".into()
    })?;
    agree(host, snaps.outlines(sim), || {
        "rank 0 could not write plates.vtp".into()
    })?;
    let mut seen = sim.warnings().len();
    loop {
        let (t, last) = plan.next_row();
        let stepped = sim.advance(t).map_err(|e| e.to_string());
        let wrote = new_warnings(sim, &args.out, &mut seen);
        agree(host, wrote, || "rank 0 could not write warnings.txt".into())?;
        stepped?;
        // collective: every rank samples, rank 0 writes
        let values = sim.probe_values();
        let wrote = probes.as_deref_mut().map_or(Ok(()), |p| p.row(sim, values));
        agree(host, wrote, || "rank 0 could not write probes.csv".into())?;
        if let Some(n) = plan.snapshot_due(t) {
            agree(host, snaps.piece(sim, n), || {
                "another rank could not write its VTK file".into()
            })?;
            agree(host, snaps.index(sim, n), || {
                "rank 0 could not write the .pvtp or particles.pvd".into()
            })?;
        }
        if plan.checkpoint_due(t, last) {
            // the rows up to this checkpoint are on disk before it
            let flushed = probes.as_deref_mut().map_or(Ok(()), Probes::flush);
            agree(host, flushed, || "rank 0 could not write probes.csv".into())?;
            sim.save(args.out.join("checkpoint.houle"))
                .map_err(|e| e.to_string())?;
        }
        let el = started.elapsed().as_secs_f64().max(1e-9);
        bar.set_position((sim.time() * 1000.0) as u64);
        bar.set_message(format!(
            "{:.3} s, {:.0} steps/s",
            sim.time(),
            sim.stats().steps as f64 / el
        ));
        if last {
            break;
        }
    }
    bar.finish_and_clear();
    Ok(())
}

/// The runner as an MPI host (`--mpi`).
#[cfg(feature = "mpi")]
mod host {
    use houle::Simulation;
    use mpi::collective::SystemOperation;
    use mpi::traits::*;

    pub struct Host {
        world: mpi::topology::SimpleCommunicator,
        _universe: mpi::environment::Universe,
    }

    impl Host {
        pub fn init() -> Result<Host, String> {
            let (universe, _) = mpi::initialize_with_threading(mpi::Threading::Serialized)
                .ok_or("MPI was already initialised")?;
            let world = universe.world();
            Ok(Host {
                world,
                _universe: universe,
            })
        }
        pub fn create(&self, scene: &std::path::Path) -> Result<Simulation, String> {
            // SAFETY: the handle of a live communicator.
            let fcomm = unsafe { mpi::ffi::RSMPI_Comm_c2f(self.world.as_raw()) };
            Simulation::from_file_mpi(scene, fcomm as i32).map_err(|e| e.to_string())
        }
        pub fn load(&self, checkpoint: &std::path::Path) -> Result<Simulation, String> {
            // SAFETY: the handle of a live communicator.
            let fcomm = unsafe { mpi::ffi::RSMPI_Comm_c2f(self.world.as_raw()) };
            Simulation::load_mpi(checkpoint, fcomm as i32).map_err(|e| e.to_string())
        }
        pub fn all(&self, ok: bool) -> bool {
            let mut out = 0i32;
            self.world
                .all_reduce_into(&(ok as i32), &mut out, SystemOperation::min());
            out == 1
        }
        pub fn sum(&self, v: u64) -> u64 {
            let mut out = 0u64;
            self.world
                .all_reduce_into(&v, &mut out, SystemOperation::sum());
            out
        }
    }
}

#[cfg(not(feature = "mpi"))]
mod host {
    use houle::Simulation;

    pub struct Host;

    impl Host {
        pub fn init() -> Result<Host, String> {
            Err(
                "--mpi: this houle was built without MPI (cargo build --release --features mpi)"
                    .into(),
            )
        }
        pub fn create(&self, _: &std::path::Path) -> Result<Simulation, String> {
            unreachable!("init fails without MPI")
        }
        pub fn load(&self, _: &std::path::Path) -> Result<Simulation, String> {
            unreachable!("init fails without MPI")
        }
        pub fn all(&self, ok: bool) -> bool {
            ok
        }
        pub fn sum(&self, v: u64) -> u64 {
            v
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help, --version
            // a closed pipe (`houle --help | head`) is not a failure
            let _ = write!(std::io::stdout().lock(), "{}", e.render());
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let text = e.render().to_string();
            eprint!("houle: {}", text.strip_prefix("error: ").unwrap_or(&text));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Run(args) => run(args),
        Command::Reflect(args) => reflect::run(args),
        Command::SeaState(args) => sea_state::run(args),
        Command::Plot(args) => plot::run(args),
        Command::PlotField(args) => plot_field::run(args),
        Command::PlateTheory(args) => plate_theory::run(args),
        Command::PaddleTheory(args) => paddle_theory::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("houle: {e}");
            ExitCode::FAILURE
        }
    }
}
