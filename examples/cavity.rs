//! The lid-driven cavity (issue 13): a unit square of water with no-slip walls, the lid
//! (top) moving at U = 1 m/s, Re = U · 1 / ν; stepped to `--end` seconds. The velocity
//! probes sample u along the vertical centreline x = 0.5 and v along the horizontal one
//! y = 0.5 (`--samples` points each); the extrema, refined by a parabola through the
//! three samples around each, are compared with Ghia, Ghia & Shin (1982), Tables I–II:
//! at Re = 100, u_min = −0.21090 at y = 0.4531, v_max = 0.17527 at x = 0.2344,
//! v_min = −0.24533 at x = 0.8047; at Re = 1000 (`--re 1000`) with their Re = 1000 values
//! (`GHIA_RE1000`).
//!
//! cargo run --release --example cavity -- --n 100 [--re 100] [--end 20] [--c0 10]
//!     [--kernel gaussian] [--h-over-dx 1.33] [--pb 0] [--shift A] [--every 1] [--out profiles.csv]

use clap::Parser;
use houle::Simulation;
use houle::analysis::viscous_flows::{GHIA_RE100, GHIA_RE1000, extremum};

#[derive(Parser)]
struct Args {
    /// particles along each side
    #[arg(long)]
    n: usize,
    #[arg(long, default_value_t = 100.0)]
    re: f64,
    #[arg(long, default_value_t = 20.0)]
    end: f64,
    /// speed of sound in units of U
    #[arg(long, default_value_t = 10.0)]
    c0: f64,
    #[arg(long, default_value = "gaussian")]
    kernel: String,
    #[arg(long, default_value_t = 1.33)]
    h_over_dx: f64,
    /// background pressure in units of ρ0 U²
    #[arg(long, default_value_t = 0.0)]
    pb: f64,
    /// particle shifting coefficient A (0: none)
    #[arg(long, default_value_t = 0.0)]
    shift: f64,
    /// density diffusion δ (0: none)
    #[arg(long, default_value_t = 0.1)]
    delta: f64,
    #[arg(long, default_value_t = 1.0)]
    every: f64,
    #[arg(long, default_value_t = 65)]
    samples: usize,
    /// the final centreline profiles (s, u(0.5, s), v(s, 0.5))
    #[arg(long)]
    out: Option<std::path::PathBuf>,
}

fn main() {
    let a = Args::parse();
    let dx = 1.0 / a.n as f64;
    let nu = 1.0 / a.re;
    let m = a.samples;
    let pos = |k: usize| (k as f64 + 0.5) / m as f64;
    let mut probes = String::new();
    for k in 0..m {
        probes += &format!(
            "[[probe]]\nname = \"c{k}\"\nkind = \"velocity\"\nposition = [0.5, {}]\n\
             [[probe]]\nname = \"r{k}\"\nkind = \"velocity\"\nposition = [{}, 0.5]\n",
            pos(k),
            pos(k)
        );
    }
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
viscosity = {{ laminar = {nu} }}
density_diffusion = {diffusion}
{shifting}
[tank]
min = [0.0, 0.0]
max = [1.0, 1.0]
walls = ["left", "right", "bottom", "top"]
wall_condition = "no_slip"
wall_velocity = {{ top = [1.0, 0.0] }}
[[fluid_box]]
min = [0.0, 0.0]
max = [1.0, 1.0]
{probes}"#,
        end = a.end,
        c0 = a.c0,
        pb = a.pb * 1000.0,
        kernel = a.kernel,
        hdx = a.h_over_dx,
    );
    let mut sim = Simulation::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}"));
    let ghia = if a.re == 1000.0 {
        GHIA_RE1000
    } else {
        GHIA_RE100
    };
    let t0 = std::time::Instant::now();
    let s: Vec<f64> = (0..m).map(pos).collect();
    let mut k = 0;
    loop {
        k += 1;
        let t = (k as f64 * a.every).min(a.end);
        sim.advance(t).unwrap_or_else(|e| panic!("{e}"));
        let p = sim.probe_values();
        // columns: c{k}_u, c{k}_v, r{k}_u, r{k}_v for each k
        let u: Vec<f64> = (0..m).map(|k| p[4 * k]).collect();
        let v: Vec<f64> = (0..m).map(|k| p[4 * k + 3]).collect();
        let (yu, umin) = extremum(&s, &u, true);
        let (xv1, vmax) = extremum(&s, &v, false);
        let (xv2, vmin) = extremum(&s, &v, true);
        let pct = |x: f64, r: f64| 100.0 * (x / r - 1.0);
        eprintln!(
            "n = {} t = {t:.2}: u_min {umin:.5} at y {yu:.4} ({:+.2} %), v_max {vmax:.5} at x \
             {xv1:.4} ({:+.2} %), v_min {vmin:.5} at x {xv2:.4} ({:+.2} %) [{} steps, {:.0} s]",
            a.n,
            pct(umin, ghia[0].1),
            pct(vmax, ghia[1].1),
            pct(vmin, ghia[2].1),
            sim.stats().steps,
            t0.elapsed().as_secs_f64()
        );
        if t >= a.end {
            if let Some(out) = &a.out {
                let mut text = String::from("s,u_x05,v_y05\n");
                for k in 0..m {
                    text += &format!("{},{},{}\n", s[k], u[k], v[k]);
                }
                std::fs::write(out, text).unwrap();
            }
            break;
        }
    }
}
