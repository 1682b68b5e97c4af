//! The host for the study's analytic cases (tools/study.py): reads a scene, sets the
//! initial velocities of a flow with a known exact solution (Simulation::set_velocities,
//! the library side of houle_set_velocities), steps it to the scene's end time and writes
//! DIR/series.csv, one row per `--every` seconds, and DIR/work.toml (as `houle run`).
//!
//! - `--field standing_wave`: the first sloshing mode of the tank, the still depth the top
//!   of the fluid boxes, amplitude `--amplitude` (m); columns t, the mode's amplitude in the
//!   particle velocities (houle::analysis::standing_wave);
//! - `--field taylor_green`: the Taylor–Green vortex of velocity 1 m/s in the unit box,
//!   Re = 1/ν (numerics.viscosity.laminar); columns t, u_max, its exact value, the L1 error.
//!
//! cargo run --release --example study_host -- --field standing_wave --scene F --out DIR
//!     [--threads N] [--every 0.02] [--amplitude 0.01]

use clap::Parser;
use houle::Simulation;
use houle::analysis::standing_wave::{modal_amplitude, mode_velocities};
use houle::analysis::viscous_flows::{taylor_green_error, taylor_green_field};
use std::io::Write;
use std::path::PathBuf;

#[derive(Parser)]
struct Args {
    /// standing_wave or taylor_green
    #[arg(long)]
    field: String,
    #[arg(long)]
    scene: PathBuf,
    #[arg(long)]
    out: PathBuf,
    #[arg(long)]
    threads: Option<usize>,
    #[arg(long, default_value_t = 0.02)]
    every: f64,
    /// the standing wave's amplitude (m)
    #[arg(long, default_value_t = 0.01)]
    amplitude: f64,
}

/// The flow being followed: what it sets at the start and what each row reads.
enum Field {
    Standing(Basin),
    TaylorGreen { re: f64 },
}

/// The standing wave's basin: its left bottom corner, length, still depth, the wave's
/// amplitude and |g|.
struct Basin {
    origin: [f64; 2],
    length: f64,
    depth: f64,
    amplitude: f64,
    g: f64,
}

impl Basin {
    fn mode_at(&self, x: &[f64]) -> Vec<f64> {
        mode_velocities(
            x,
            self.origin,
            self.length,
            self.depth,
            self.amplitude,
            self.g,
        )
    }
}

impl Field {
    fn new(a: &Args, sim: &Simulation) -> Result<Field, String> {
        let s = sim.scene();
        match a.field.as_str() {
            "standing_wave" => {
                let (lo, hi) = (&s.tank.min, &s.tank.max);
                let top = s
                    .fluid_box
                    .iter()
                    .map(|b| b.max[1])
                    .fold(f64::MIN, f64::max);
                Ok(Field::Standing(Basin {
                    origin: [lo[0], lo[1]],
                    length: hi[0] - lo[0],
                    depth: top - lo[1],
                    amplitude: a.amplitude,
                    g: s.fluid.gravity.iter().map(|g| g * g).sum::<f64>().sqrt(),
                }))
            }
            "taylor_green" => {
                let nu = s
                    .numerics
                    .viscosity
                    .laminar
                    .ok_or("taylor_green needs a laminar viscosity")?;
                Ok(Field::TaylorGreen { re: 1.0 / nu })
            }
            f => Err(format!("--field {f}: standing_wave or taylor_green")),
        }
    }

    fn start(&self, sim: &mut Simulation) -> Result<(), String> {
        let x = sim.positions();
        let v = match self {
            Field::Standing(b) => b.mode_at(&x),
            Field::TaylorGreen { re } => taylor_green_field(&x, 0.0, 1.0, *re),
        };
        sim.set_velocities(&v).map_err(|e| e.to_string())
    }

    fn header(&self) -> &'static str {
        match self {
            Field::Standing(_) => "time,amplitude",
            Field::TaylorGreen { .. } => "time,umax,umax_exact,l1",
        }
    }

    fn row(&self, sim: &Simulation) -> String {
        let (x, v, t) = (sim.positions(), sim.velocities(), sim.time());
        match self {
            Field::Standing(b) => format!("{t},{}", modal_amplitude(&v, &b.mode_at(&x))),
            Field::TaylorGreen { re } => {
                let (umax, l1) = taylor_green_error(&x, &v, t, 1.0, *re);
                let exact = (-8.0 * std::f64::consts::PI.powi(2) * t / re).exp();
                format!("{t},{umax},{exact},{l1}")
            }
        }
    }
}

fn run(a: Args) -> Result<(), String> {
    if let Some(n) = a.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| e.to_string())?;
    }
    let mut sim = Simulation::from_file(&a.scene).map_err(|e| e.to_string())?;
    let field = Field::new(&a, &sim)?;
    field.start(&mut sim)?;
    std::fs::create_dir_all(&a.out).map_err(|e| e.to_string())?;
    let mut rows = vec![field.header().to_string(), field.row(&sim)];
    let end = sim.scene().end_time;
    let started = std::time::Instant::now();
    let mut k = 0u64;
    while sim.time() < end - 1e-12 {
        k += 1;
        sim.advance((k as f64 * a.every).min(end))
            .map_err(|e| e.to_string())?;
        rows.push(field.row(&sim));
    }
    let el = started.elapsed().as_secs_f64();
    let work = houle::work::Work::of(&sim, el).to_toml("study_host");
    let write = |name: &str, text: String| {
        std::fs::File::create(a.out.join(name))
            .and_then(|mut f| f.write_all(text.as_bytes()))
            .map_err(|e| format!("{name}: {e}"))
    };
    write("series.csv", rows.join("\n") + "\n")?;
    write("work.toml", work)
}

fn main() -> std::process::ExitCode {
    match run(Args::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("study_host: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
