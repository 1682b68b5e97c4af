//! Throughput benchmark of the engine (not a test: timings are printed, never asserted).
//!
//!   cargo bench --bench engine            # full: the seed's case to 2 s, a 100k-particle case
//!   HOULE_BENCH_QUICK=1 cargo bench --bench engine   # short runs, for a smoke check
//!   HOULE_BENCH_ONLY=inviscid cargo bench --bench engine   # only the cases whose name contains it
//!
//! For each case and thread count it prints particles, steps, wall time, particle-steps
//! per second, pair interactions per second (a pair interaction is one neighbour j inside
//! the support of particle i in one force evaluation) and the peak heap per fluid particle.

use houle::{Scene, Simulation};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Counts live and peak heap bytes.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            if new_size > layout.size() {
                let now = LIVE.fetch_add(new_size - layout.size(), Ordering::Relaxed) + new_size
                    - layout.size();
                PEAK.fetch_max(now, Ordering::Relaxed);
            } else {
                LIVE.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
            }
        }
        p
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

enum Until {
    Time(f64),
    Steps(u64),
}

fn case(name: &str, text: &str, until: &Until, threads: usize) {
    if let Ok(only) = std::env::var("HOULE_BENCH_ONLY")
        && !name.contains(&only)
    {
        return;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let scene = Scene::from_toml_str(text).unwrap();
        let base = LIVE.load(Ordering::Relaxed);
        PEAK.store(base, Ordering::Relaxed);
        let mut sim = Simulation::new(scene).unwrap();
        let n = sim.particle_count();
        let t0 = Instant::now();
        let result = match until {
            Until::Time(t) => sim.advance(*t),
            Until::Steps(s) => (0..*s).try_for_each(|_| sim.step().map(|_| ())),
        };
        let wall = t0.elapsed().as_secs_f64();
        let peak = PEAK.load(Ordering::Relaxed) - base;
        let st = sim.stats();
        let status = match result {
            Ok(()) => String::new(),
            Err(e) => format!("  FAILED: {e}"),
        };
        println!(
            "{name:<34} {threads:>2} {n:>8} {:>7} {:>9.3} {:>8.3} {:>10.2} {:>10.1} {:>8.1}{status}",
            st.steps,
            sim.time(),
            wall,
            n as f64 * st.steps as f64 / wall / 1e6,
            st.pair_interactions as f64 / wall / 1e6,
            peak as f64 / n as f64,
        );
    });
}

fn main() {
    let quick = std::env::var_os("HOULE_BENCH_QUICK").is_some();
    let root = env!("CARGO_MANIFEST_DIR");
    let dam = std::fs::read_to_string(format!("{root}/scenes/dam_break.toml")).unwrap();
    // 100,000 particles: dx = 0.012 / sqrt(20) gives 447 x 223 = 99,681 fluid particles
    let big = dam.replace("dx = 0.012", "dx = 0.0026833");
    // the seed's scheme alone: no viscosity, no diffusion, the seed's mirror ghost pressure
    let seed = dam
        .replace("viscosity = { artificial = 0.02 }", "viscosity = \"none\"")
        .replace(
            "density_diffusion = { delta = 0.1 }",
            "density_diffusion = \"none\"",
        )
        .replace(
            "ghost_pressure = \"hydrostatic\"",
            "ghost_pressure = \"mirror\"",
        );
    let dsph = dam
        .replace("kernel = \"gaussian\"", "kernel = \"wendland\"")
        .replace("h_over_dx = 1.33", "h_over_dx = 1.41")
        .replace("integrator = \"rk2\"", "integrator = \"verlet\"");
    println!(
        "houle {} — pair loop: {}",
        env!("CARGO_PKG_VERSION"),
        if houle::terms::simd_available() {
            "AVX2"
        } else {
            "portable"
        }
    );
    println!(
        "{:<34} {:>2} {:>8} {:>7} {:>9} {:>8} {:>10} {:>10} {:>8}",
        "case",
        "th",
        "particles",
        "steps",
        "t_sim(s)",
        "wall(s)",
        "Mpart-st/s",
        "Mpairs/s",
        "B/part"
    );
    let seed_until = if quick {
        Until::Time(0.05)
    } else {
        Until::Time(2.0)
    };
    let big_until = if quick {
        Until::Steps(5)
    } else {
        Until::Steps(200)
    };
    let dsph_until = if quick {
        Until::Time(0.05)
    } else {
        Until::Time(0.5)
    };
    for threads in [1, 2] {
        case("dam_break.toml (as shipped)", &dam, &seed_until, threads);
    }
    for threads in [1, 2] {
        case(
            "dam_break inviscid seed scheme",
            &seed,
            &seed_until,
            threads,
        );
    }
    for threads in [1, 2] {
        case("dam_break 100k particles", &big, &big_until, threads);
    }
    for threads in [1, 2] {
        case(
            "dam_break wendland 1.41 verlet",
            &dsph,
            &dsph_until,
            threads,
        );
    }
}
