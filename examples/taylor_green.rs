//! The 2D Taylor–Green vortex (issue 13), started by the host: a doubly periodic unit box
//! of still water whose velocities the host sets to u = U sin 2πx cos 2πy,
//! v = −U cos 2πx sin 2πy (Simulation::set_velocities, the library side of
//! houle_set_velocities), then stepped to `--end`. Writes one row per `--every` seconds:
//! t, the largest |u| and its exact value U e^{−8π²t/Re}, and the L1 velocity error
//! Σ|u − u_exact| / Σ|u_exact| over every particle.
//!
//! cargo run --release --example taylor_green -- --n 100 [--kernel gaussian]
//!     [--h-over-dx 1.33] [--re 100] [--end 2] [--every 0.1] [--c0 10] [--out tg.csv]
//!     [--delta 0.1] [--integrator rk2] [--pb 0] [--shift A]
//!
//! scripts/viscous_validation.sh runs the resolutions and kernels of docs/VALIDATION.md.

use clap::Parser;
use houle::Simulation;
use houle::analysis::viscous_flows::{taylor_green_error, taylor_green_field};
use std::io::Write;

#[derive(Parser)]
struct Args {
    /// particles along each side
    #[arg(long)]
    n: usize,
    #[arg(long, default_value = "gaussian")]
    kernel: String,
    #[arg(long, default_value_t = 1.33)]
    h_over_dx: f64,
    #[arg(long, default_value_t = 100.0)]
    re: f64,
    #[arg(long, default_value_t = 2.0)]
    end: f64,
    #[arg(long, default_value_t = 0.1)]
    every: f64,
    /// speed of sound in units of U
    #[arg(long, default_value_t = 10.0)]
    c0: f64,
    /// density diffusion δ (0: none)
    #[arg(long, default_value_t = 0.1)]
    delta: f64,
    #[arg(long, default_value = "rk2")]
    integrator: String,
    /// particle shifting coefficient A (0: none)
    #[arg(long, default_value_t = 0.0)]
    shift: f64,
    /// background pressure in units of ρ0 U² (0: none)
    #[arg(long, default_value_t = 0.0)]
    pb: f64,
    #[arg(long)]
    out: Option<std::path::PathBuf>,
}

fn main() {
    let a = Args::parse();
    let u = 1.0;
    let nu = u / a.re;
    let dx = 1.0 / a.n as f64;
    let diffusion = if a.delta > 0.0 {
        format!("{{ delta = {} }}", a.delta)
    } else {
        "\"none\"".into()
    };
    let shifting = if a.shift > 0.0 {
        format!("shifting = {{ coefficient = {} }}", a.shift)
    } else {
        String::new()
    };
    let text = format!(
        r#"dim = 2
end_time = {end}
[fluid]
gravity = [0.0, 0.0]
sound_speed = {c0}
background_pressure = {pb}
[numerics]
dx = {dx}
kernel = "{kernel}"
h_over_dx = {hdx}
integrator = "{integrator}"
viscosity = {{ laminar = {nu} }}
density_diffusion = {diffusion}
{shifting}
[tank]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = ["x", "y"]
[[fluid_box]]
min = [0.0, 0.0]
max = [1.0, 1.0]
"#,
        end = a.end,
        c0 = a.c0 * u,
        pb = a.pb * 1000.0 * u * u,
        kernel = a.kernel,
        hdx = a.h_over_dx,
        integrator = a.integrator,
    );
    let mut sim = Simulation::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}"));
    let uv = taylor_green_field(&sim.positions(), 0.0, u, a.re);
    sim.set_velocities(&uv).unwrap();
    let mut out: Box<dyn Write> = match &a.out {
        Some(p) => Box::new(std::fs::File::create(p).unwrap()),
        None => Box::new(std::io::stdout()),
    };
    writeln!(out, "t,umax,umax_exact,l1").unwrap();
    let t0 = std::time::Instant::now();
    let mut k = 0;
    loop {
        let t = sim.time();
        let (umax, l1) = taylor_green_error(&sim.positions(), &sim.velocities(), t, u, a.re);
        let exact = u * (-8.0 * std::f64::consts::PI.powi(2) * t / a.re).exp();
        writeln!(out, "{t},{umax},{exact},{l1}").unwrap();
        if t >= a.end - 1e-12 {
            eprintln!(
                "n = {} {} h/dx = {}: t = {t:.3} u_max = {umax:.5} (exact {exact:.5}, {:+.2} %), \
                 L1 = {:.4}, {} steps, {:.1} s",
                a.n,
                a.kernel,
                a.h_over_dx,
                100.0 * (umax / exact - 1.0),
                l1,
                sim.stats().steps,
                t0.elapsed().as_secs_f64()
            );
            break;
        }
        k += 1;
        sim.advance((k as f64 * a.every).min(a.end)).unwrap();
    }
}
