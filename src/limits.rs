//! What a scene or a host may ask for: the memory a scene needs, checked before anything
//! is allocated, and the bounds that keep the clock moving. A Rust allocation failure
//! aborts the process (it is not a panic, no `catch_unwind` stops it), so every buffer
//! whose size a scene controls is sized here first (docs/SCENE.md, "Limits").

use crate::error::{HouleError, Result};
use crate::kernel::Kernel;
use crate::scene::{IntegratorKind, Scene};
use std::sync::atomic::{AtomicU64, Ordering};

/// Smallest accepted `numerics.cfl`: below it a run takes over 2·10⁵ times the steps of
/// the default 0.2, and at 1e-320 the step cannot move the clock at all.
pub const MIN_CFL: f64 = 1e-6;
/// A step fails when the solver's own dt falls below this fraction of h / c0 (the
/// acoustic time across a smoothing length): a collapsing time step, not a slow run
/// (with cfl >= MIN_CFL the acoustic limit alone stays 500 times above it while |u| < c0).
pub const DT_COLLAPSE: f64 = 1e-9;
/// Most rows of probes.csv over a run (end_time / probe_interval).
pub const MAX_PROBE_ROWS: f64 = 1e9;
/// Most particle snapshots over a run (end_time / vtk_interval): each is a file.
pub const MAX_SNAPSHOTS: f64 = 1e6;
/// A warning when a run needs more steps than this (end_time · c0 / (cfl · h), a lower bound).
pub const WARN_STEPS: f64 = 1e7;
/// An error when it needs more than this: 10¹² steps take over 11 days even at 1 µs each.
pub const MAX_STEPS: f64 = 1e12;
/// A warning when probes.csv gets more rows than this.
pub const WARN_PROBE_ROWS: f64 = 1e7;
/// A warning when |g| lies outside this range (m/s²; Earth: 9.81).
pub const WARN_GRAVITY: (f64, f64) = (0.1, 100.0);
/// Hard bounds of the index types: cells and slots (fluid + halo + ghosts) are u32.
const MAX_CELLS: f64 = (u32::MAX - 2) as f64;
const MAX_PARTICLES: f64 = (1u64 << 30) as f64;

/// 0: no override (then HOULE_MEMORY_LIMIT, then the physical memory).
static MEMORY_LIMIT: AtomicU64 = AtomicU64::new(0);

/// Sets the memory a simulation may plan to use, in bytes, for the simulations created
/// afterwards in this process (None: back to HOULE_MEMORY_LIMIT, else the physical memory).
pub fn set_memory_limit(bytes: Option<u64>) {
    MEMORY_LIMIT.store(bytes.unwrap_or(0), Ordering::Relaxed);
}

/// The memory limit in bytes and where it comes from.
pub fn memory_limit() -> Result<(u64, &'static str)> {
    let set = MEMORY_LIMIT.load(Ordering::Relaxed);
    if set > 0 {
        return Ok((set, "houle::limits::set_memory_limit"));
    }
    if let Ok(v) = std::env::var("HOULE_MEMORY_LIMIT") {
        return parse_size(&v)
            .map(|b| (b, "HOULE_MEMORY_LIMIT"))
            .ok_or_else(|| {
                HouleError::InvalidArgument(format!(
                    "HOULE_MEMORY_LIMIT = {v:?}: not a size in bytes (e.g. 4000000000, 512M, 8G)"
                ))
            });
    }
    Ok((physical_memory(), "the physical memory"))
}

/// "123", "512K", "512M", "8G", "1T" (powers of 1024 for the suffixes); > 0.
fn parse_size(s: &str) -> Option<u64> {
    let s = s.trim();
    let (num, mult) = match s.chars().last()?.to_ascii_uppercase() {
        'K' => (&s[..s.len() - 1], 1u64 << 10),
        'M' => (&s[..s.len() - 1], 1 << 20),
        'G' => (&s[..s.len() - 1], 1 << 30),
        'T' => (&s[..s.len() - 1], 1 << 40),
        _ => (s, 1),
    };
    num.trim()
        .parse::<u64>()
        .ok()
        .and_then(|n| n.checked_mul(mult))
        .filter(|&b| b > 0)
}

fn physical_memory() -> u64 {
    // SAFETY: sysconf has no preconditions.
    let (pages, size) = unsafe {
        (
            libc::sysconf(libc::_SC_PHYS_PAGES),
            libc::sysconf(libc::_SC_PAGESIZE),
        )
    };
    if pages > 0 && size > 0 {
        (pages as u64).saturating_mul(size as u64)
    } else {
        u64::MAX
    }
}

/// Particles of a fluid box along one axis (the lattice rule of the solver).
pub fn lattice_count(extent: f64, dx: f64) -> f64 {
    let r = extent / dx;
    let n = if (r - r.round()).abs() < 1e-6 {
        r.round()
    } else {
        r.floor()
    };
    n.max(1.0)
}

/// Sizes a scene implies, counted in f64 so that nothing overflows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    pub particles: f64,
    pub cells: f64,
    /// Planned bytes: particle state, neighbour data, cell grid.
    pub bytes: f64,
}

/// Bytes per fluid particle: the state and its work copy (a third for RK4's
/// accumulator), the id, and 1.5 slots of neighbour data (ghosts near walls, the halo) with
/// their accumulators, keys and slot indices; about 226 B in 2D with RK2 (measured: 198,
/// docs/BENCHMARKS.md).
fn bytes_per_particle(d: usize, integrator: IntegratorKind) -> f64 {
    let state = 8.0 * (2 * d + 1) as f64;
    let copies = if integrator == IntegratorKind::Rk4 {
        3.0
    } else {
        2.0
    };
    let slot = 8.0 * (2 * d + 3) as f64 + 8.0 * (d + 1) as f64 + 12.0;
    copies * state + 8.0 + 1.5 * slot
}

impl Footprint {
    /// The footprint of a validated scene.
    pub fn of(scene: &Scene) -> Footprint {
        let d = scene.dim;
        let n = &scene.numerics;
        let support = Kernel::support_factor(n.kernel) * n.h_over_dx * n.dx;
        let particles: f64 = scene
            .fluid_box
            .iter()
            .map(|b| {
                (0..d)
                    .map(|k| lattice_count(b.max[k] - b.min[k], n.dx))
                    .product::<f64>()
            })
            .sum();
        // the grid covers the tank plus one support on each side, plus a padding cell
        let cells: f64 = (0..d)
            .map(|k| {
                let extent = scene.tank.max[k] - scene.tank.min[k] + 2.0 * support;
                (extent / support).ceil().max(1.0) + 2.0
            })
            .product();
        let bytes = particles * bytes_per_particle(d, n.integrator) + 4.0 * cells;
        Footprint {
            particles,
            cells,
            bytes,
        }
    }
}

/// A number as a person reads it: plain, or in exponent form when very small or large.
pub fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn gib(b: f64) -> String {
    if b >= (1u64 << 30) as f64 {
        format!("{:.1} GiB", b / (1u64 << 30) as f64)
    } else {
        format!("{:.1} MiB", b / (1u64 << 20) as f64)
    }
}

/// Refuses a scene whose particles or cell grid cannot be held, before anything is
/// allocated; the error names the keys, their values and the size they would need.
pub fn check_memory(scene: &Scene) -> Result<Footprint> {
    let f = Footprint::of(scene);
    let n = &scene.numerics;
    let support = Kernel::support_factor(n.kernel) * n.h_over_dx * n.dx;
    let grid = || {
        format!(
            "tank.min = {:?}, tank.max = {:?} with cells of one kernel support ({support:.4} m \
             from numerics.dx = {}) give {:.3e} cells ({})",
            scene.tank.min,
            scene.tank.max,
            n.dx,
            f.cells,
            gib(4.0 * f.cells)
        )
    };
    let boxes = || {
        format!(
            "numerics.dx = {} fills the fluid boxes with {:.3e} particles",
            n.dx, f.particles
        )
    };
    if f.cells > MAX_CELLS {
        return Err(HouleError::Scene(format!(
            "{}: more than the {MAX_CELLS:.3e} a grid can index; shrink the tank",
            grid()
        )));
    }
    if f.particles > MAX_PARTICLES {
        return Err(HouleError::Scene(format!(
            "{}: more than the {MAX_PARTICLES:.3e} a simulation can index",
            boxes()
        )));
    }
    let (limit, from) = memory_limit()?;
    if f.bytes > limit as f64 {
        return Err(HouleError::Scene(format!(
            "the scene needs about {} ({}; {}); the limit is {} \
             ({from}; HOULE_MEMORY_LIMIT sets it)",
            gib(f.bytes),
            grid(),
            boxes(),
            gib(limit as f64)
        )));
    }
    Ok(f)
}

/// A vector of `n` elements, or a Scene error naming `what` when it cannot be allocated.
pub fn try_vec<T>(n: usize, what: &str) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|e| {
        HouleError::Scene(format!(
            "cannot allocate {what} ({n} elements of {} B): {e}",
            std::mem::size_of::<T>()
        ))
    })?;
    Ok(v)
}

/// Warnings for values that are valid but probably not meant (docs/SCENE.md, "Limits"):
/// a run over `end` seconds.
pub fn warnings(scene: &Scene, end: f64) -> Vec<String> {
    let mut w = Vec::new();
    let g = scene.gravity_norm();
    if scene.fluid.sound_speed.is_some() {
        if g != 0.0 && (g < WARN_GRAVITY.0 || g > WARN_GRAVITY.1) {
            w.push(format!(
                "fluid.gravity = {:?}: |g| = {g:.4e} m/s² is outside [{}, {}] (Earth: 9.81)",
                scene.fluid.gravity, WARN_GRAVITY.0, WARN_GRAVITY.1,
            ));
        }
    } else if g < WARN_GRAVITY.0 || g > WARN_GRAVITY.1 {
        w.push(format!(
            "fluid.gravity = {:?}: |g| = {g:.4e} m/s² is outside [{}, {}] (Earth: 9.81); it sets \
             c0 = {:.4e} m/s and the time step with it",
            scene.fluid.gravity,
            WARN_GRAVITY.0,
            WARN_GRAVITY.1,
            scene.sound_speed()
        ));
    }
    let n = &scene.numerics;
    let t = &scene.tank;
    let no_slip = t
        .walls
        .iter()
        .any(|w| t.wall_condition.of(*w) == crate::scene::WallCondition::NoSlip);
    if no_slip && n.viscosity.laminar.is_none() {
        w.push(
            "tank.wall_condition: no-slip walls act through the laminar viscosity \
             (numerics.viscosity.laminar); without it they are slip walls"
                .to_string(),
        );
    }
    if n.shifting.is_some() {
        let t = &scene.tank;
        let open: Vec<&str> = [
            crate::scene::WallName::Left,
            crate::scene::WallName::Right,
            crate::scene::WallName::Bottom,
            crate::scene::WallName::Top,
            crate::scene::WallName::Front,
            crate::scene::WallName::Back,
        ]
        .into_iter()
        .filter_map(|w| {
            let (axis, _) = w.axis_side(scene.dim)?;
            let periodic = t.periodic.iter().any(|a| a.index() == axis);
            (!periodic && !t.walls.contains(&w)).then_some(w.as_str())
        })
        .collect();
        if !open.is_empty() {
            w.push(format!(
                "numerics.shifting: the tank's faces {open:?} are open (a free surface?); \
                 shifting pulls the particles of a free surface into the fluid"
            ));
        }
    }
    let h = n.h_over_dx * n.dx;
    let c0 = scene.sound_speed();
    let steps = steps_to(scene, end);
    if steps > WARN_STEPS {
        w.push(format!(
            "the run to t = {} s needs at least {steps:.3e} steps (dt <= numerics.cfl · h / c0 \
             = {} · {h:.4e} m / {c0:.4e} m/s); check numerics.cfl, fluid.gravity, \
             fluid.sound_speed_factor and end_time",
            num(end),
            num(n.cfl)
        ));
    }
    w.extend(lattice_warnings(scene));
    let rows = end / scene.output.probe_interval;
    if rows > WARN_PROBE_ROWS {
        w.push(format!(
            "output.probe_interval = {}: probes.csv gets {rows:.3e} rows up to t = {} s",
            num(scene.output.probe_interval),
            num(end)
        ));
    }
    w
}

/// Geometry that does not fit the particle lattice (spacing dx, from each fluid box's min):
/// a fluid box whose extent is not a whole number of dx (the lattice fills fewer rows: the
/// water stands lower than the scene says), and a plate face inside a fluid box off the
/// lattice's cell boundaries (the first fluid row stands between dx/2 and 3dx/2 from the
/// face instead of dx/2: the plate acts thicker). Measured on the seed's plate at dx =
/// 0.0070711: the depth 0.198 m instead of 0.2, the plate's faces 1.3 dx from the fluid
/// (docs/VALIDATION.md, "Plates: the reflection curve").
fn lattice_warnings(scene: &Scene) -> Vec<String> {
    const AXES: [&str; 3] = ["x", "y", "z"];
    let dx = scene.numerics.dx;
    let off = |r: f64| (r - r.round()).abs();
    let mut w = Vec::new();
    for (i, b) in scene.fluid_box.iter().enumerate() {
        for (a, (&lo, &hi)) in b.min.iter().zip(&b.max).enumerate() {
            let r = (hi - lo) / dx;
            if off(r) > 1e-6 {
                let n = lattice_count(hi - lo, dx);
                w.push(format!(
                    "fluid_box {}: its extent along {} ({} m) is {r:.3} dx (numerics.dx = {}): \
                     the lattice fills {n} rows, {} m",
                    i + 1,
                    AXES[a],
                    num(hi - lo),
                    num(dx),
                    num((n * dx * 1e9).round() / 1e9)
                ));
            }
        }
    }
    for p in &scene.plate {
        for (a, (&lo, &hi)) in p.min.iter().zip(&p.max).enumerate() {
            // the fluid lies below a min face and above a max face
            for (c, above) in [(lo, false), (hi, true)] {
                let inside = scene.fluid_box.iter().enumerate().find(|(_, b)| {
                    b.min.len() > a && c > b.min[a] + 1e-9 * dx && c < b.max[a] - 1e-9 * dx
                });
                let Some((i, b)) = inside else { continue };
                let r = (c - b.min[a]) / dx;
                if off(r) <= 0.01 {
                    continue;
                }
                // rows at (j + 1/2) dx, none closer than dx/2 to the face at (k + f) dx
                let f = r - r.floor();
                let gap = if above { 1.5 - f } else { 0.5 + f };
                w.push(format!(
                    "plate {:?}: its face {} = {} is off the particle lattice of fluid_box {} \
                     (numerics.dx = {}): the first fluid row beside it stands {gap:.2} dx from \
                     the face instead of 0.5",
                    p.name,
                    AXES[a],
                    num(c),
                    i + 1,
                    num(dx),
                ));
            }
        }
    }
    w
}

/// At least this many steps to reach `end`: dt <= cfl · h / c0.
pub fn steps_to(scene: &Scene, end: f64) -> f64 {
    let n = &scene.numerics;
    end * scene.sound_speed() / (n.cfl * n.h_over_dx * n.dx)
}

/// Refuses a run to `end` that needs more than MAX_STEPS steps, or output intervals that
/// would take an unbounded number of rows or files.
pub fn check_output(scene: &Scene, end: f64) -> Result<()> {
    let steps = steps_to(scene, end);
    if steps > MAX_STEPS {
        return Err(HouleError::Scene(format!(
            "a run to t = {} s needs at least {steps:.3e} steps (at most {MAX_STEPS:.0e}): \
             c0 = {:.4e} m/s from {}, with numerics.cfl = {} and numerics.dx = {}",
            num(end),
            scene.sound_speed(),
            scene.sound_speed_keys(),
            num(scene.numerics.cfl),
            num(scene.numerics.dx)
        )));
    }
    let o = &scene.output;
    let rows = end / o.probe_interval;
    if rows > MAX_PROBE_ROWS {
        return Err(HouleError::Scene(format!(
            "output.probe_interval = {}: a run to t = {} s would write {rows:.3e} rows of \
             probes.csv (at most {MAX_PROBE_ROWS:.0e})",
            num(o.probe_interval),
            num(end)
        )));
    }
    if let Some(v) = o.vtk_interval {
        let files = end / v;
        if files > MAX_SNAPSHOTS {
            return Err(HouleError::Scene(format!(
                "output.vtk_interval = {}: a run to t = {} s would write {files:.3e} \
                 particle snapshots (at most {MAX_SNAPSHOTS:.0e})",
                num(v),
                num(end)
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("4096"), Some(4096));
        assert_eq!(parse_size("512M"), Some(512 << 20));
        assert_eq!(parse_size(" 8g "), Some(8 << 30));
        assert_eq!(parse_size("0"), None);
        assert_eq!(parse_size("lots"), None);
        assert_eq!(parse_size("99999999999T"), None);
    }

    /// The seed's plate channel fits the lattice at dx = 0.005 (no warning) but not at
    /// 0.0070711 (the depth and all four faces) nor, for the plate's ends, at 0.01.
    #[test]
    fn geometry_off_the_lattice_is_a_warning() {
        let text = include_str!("../scenes/plate_channel.toml");
        let at = |dx: &str| {
            let t = text.replacen("\ndx = 0.005\n", &format!("\ndx = {dx}\n"), 1);
            lattice_warnings(&Scene::from_toml_str(&t).unwrap())
        };
        assert!(at("0.005").is_empty(), "{:?}", at("0.005"));
        let w = at("0.0070711");
        assert_eq!(w.len(), 6, "{w:?}");
        assert!(
            w[1].contains("along y (0.2 m) is 28.284 dx") && w[1].contains("28 rows, 0.1979908 m"),
            "{}",
            w[1]
        );
        assert!(
            w[4].contains("face y = 0.14") && w[4].contains("1.30 dx"),
            "{}",
            w[4]
        );
        let w = at("0.01");
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w.iter()
                .all(|m| m.contains("face x = ") && m.contains("1.00 dx")),
            "{w:?}"
        );
    }

    #[test]
    fn the_physical_memory_is_known() {
        let m = physical_memory();
        assert!(m > (1 << 28) && m < u64::MAX, "{m}");
    }
}
