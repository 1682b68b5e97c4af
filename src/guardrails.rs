//! Accuracy guardrails: settings that are valid but outside what the validations measured
//! to give an accurate answer (docs/SCENE.md, "Limits"). They give warnings, never change
//! the physics, and with `numerics.strict = true` they are errors. limits.rs holds what
//! protects the host (memory, a clock that moves); this file, what protects the answer.

use crate::scene::{IntegratorKind, KernelKind, ProbeKind, Scene};

/// Fewer particles than this across the water's depth (along gravity; fluid boxes stacked
/// or nested count as one body of water) is below the
/// coarsest resolution any validation ran at: the wave channel and the seed's plate at
/// depth/dx = 10 (docs/VALIDATION.md).
pub const MIN_PARTICLES_DEPTH: f64 = 10.0;

/// A step warns when more than `DENSITY_FRACTION` of the fluid particles have
/// |ρ/ρ0 − 1| above `DENSITY_VARIATION`: the weakly compressible model assumes density
/// variations of about 1 % (c0 ≥ 10 max |u|, Δρ/ρ0 ≈ (|u|/c0)², Monaghan 1994). Counting
/// a fraction of the particles, not the largest, keeps a few particles squeezed at an
/// impact (10–50 % at the dam break's wall) from warning on a flow that is otherwise sound.
pub const DENSITY_VARIATION: f64 = 0.01;
/// See `DENSITY_VARIATION`.
pub const DENSITY_FRACTION: f64 = 0.01;

/// The h/dx range in which a kernel's lattice sums were measured within the unit tests'
/// bounds (src/kernel/mod.rs, `h_over_dx_ranges_keep_the_lattice_sums`): below the lower
/// end the kernel no longer integrates to one on the particle lattice (nor reproduces a
/// linear field's gradient); above the upper end nothing was measured, and the cost grows
/// as (h/dx)^dim.
pub fn tested_h_over_dx(kind: KernelKind) -> (f64, f64) {
    match kind {
        KernelKind::Gaussian => (1.1, 2.5),
        KernelKind::Wendland => (1.3, 2.5),
        KernelKind::Cubic => (0.9, 2.5),
    }
}

/// The largest `numerics.cfl` at which an integrator ran every case measured soundly: the
/// seed's dam break through its impact (dx = 0.024, to 1 s; scripts/cfl_limits.sh,
/// docs/VALIDATION.md, "CFL limits") and the study's cases (docs/STUDY.md). The still tank
/// (scenes/hydrostatic.toml: α = 0.02, no density diffusion) sets RK2's and the
/// symplectic scheme's: their stability regions leave out the imaginary axis, so undamped
/// sound grows unless the step is small — sound at 0.4 (spurious speed 0.10 % of √(g d)),
/// 3 % of √(g d) at 0.45, −50 % density at 1.0 — where the dam break, with δ-SPH, ran at 1.
/// RK4's region holds the axis: sound at 1 everywhere. Verlet: 0.2 (the still tank stirs
/// to 0.9 % at 0.25 and 16 % at 0.3; the Martin & Moyce column fails at 0.35).
pub fn cfl_limit(kind: IntegratorKind) -> f64 {
    match kind {
        IntegratorKind::Rk4 => 1.0,
        IntegratorKind::Rk2 | IntegratorKind::Symplectic => 0.4,
        IntegratorKind::Verlet => 0.2,
    }
}

/// The guardrails checked when a simulation is created.
pub fn warnings(scene: &Scene) -> Vec<String> {
    let mut w = Vec::new();
    let n = &scene.numerics;
    let lim = cfl_limit(n.integrator);
    if n.cfl > lim {
        w.push(format!(
            "numerics.cfl = {}: above the measured stability limit {lim} of integrator \
             \"{}\" (scripts/cfl_limits.sh)",
            n.cfl,
            integrator_name(n.integrator)
        ));
    }
    let (lo, hi) = tested_h_over_dx(n.kernel);
    if n.h_over_dx < lo || n.h_over_dx > hi {
        w.push(format!(
            "numerics.h_over_dx = {}: outside the range [{lo}, {hi}] tested for kernel \
             \"{}\"",
            n.h_over_dx,
            kernel_name(n.kernel)
        ));
    }
    w.extend(depth_warnings(scene));
    w.extend(overlap_warnings(scene));
    w.extend(probe_warnings(scene));
    w.extend(plate_wall_warnings(scene));
    w
}

/// Plates closer to a tank wall than a kernel support: what lies between them is not
/// modelled. A plate's nodes are not mirrored across a wall (src/boundary/plates.rs), and
/// measured (docs/VALIDATION.md, "Plates: where the energy goes"): a block standing on the
/// bed squeezes particles into the corners at its feet (1,718 push-outs and 2,576 bed
/// reflections there in 3 s of waves), lifted 2 dx off the bed the particles under it fall
/// onto the bed (4,325 reflections in 3 s, all under the block).
fn plate_wall_warnings(scene: &Scene) -> Vec<String> {
    let support = kernel_support(scene);
    let mut w = Vec::new();
    for p in &scene.plate {
        for wall in &scene.tank.walls {
            let Some((a, max_side)) = wall.axis_side(scene.dim) else {
                continue;
            };
            let gap = if max_side {
                scene.tank.max[a] - p.max[a]
            } else {
                p.min[a] - scene.tank.min[a]
            };
            if gap < support {
                w.push(format!(
                    "plate {:?}: {gap:.4e} m from the {} wall, closer than the kernel support \
                     {support:.4e} m: the water between a plate and a wall is not modelled (a \
                     plate standing on the bed squeezes particles into its feet; 2 dx above it, \
                     the particles under it fall onto the bed)",
                    p.name,
                    wall.as_str()
                ));
            }
        }
    }
    w
}

/// Fluid boxes that overlap: the overlap is filled twice (twice the mass there; where the
/// two lattices coincide, two particles at each point, which then move as one).
fn overlap_warnings(scene: &Scene) -> Vec<String> {
    let b = &scene.fluid_box;
    let mut w = Vec::new();
    for j in 0..b.len() {
        for i in 0..j {
            let overlap =
                (0..scene.dim).all(|k| b[i].min[k].max(b[j].min[k]) < b[i].max[k].min(b[j].max[k]));
            if overlap {
                w.push(format!(
                    "fluid_box[{j}] overlaps fluid_box[{i}]: the overlap is filled twice (twice \
                     the mass there; where the two lattices coincide, two particles at each \
                     point, moving as one)"
                ));
            }
        }
    }
    w
}

/// The warning of a step whose density varies too much: `fraction` of the fluid particles
/// beyond `DENSITY_VARIATION` at time `t`.
pub fn density_warning(scene: &Scene, t: f64, fraction: f64) -> String {
    let c0 = match scene.fluid.sound_speed {
        Some(c) => format!("fluid.sound_speed = {c} m/s"),
        None => format!(
            "fluid.sound_speed_factor = {} (c0 = {:.4} m/s)",
            scene.fluid.sound_speed_factor,
            scene.sound_speed()
        ),
    };
    format!(
        "at t = {t:.6} s, {:.2} % of the fluid particles have |ρ/ρ0 − 1| above {} % (more \
         than {} %): the sound speed {c0} is too small for the flow (Δρ/ρ0 ≈ (|u|/c0)²); \
         raise it",
        100.0 * fraction,
        100.0 * DENSITY_VARIATION,
        100.0 * DENSITY_FRACTION,
    )
}

/// Fluid boxes in water with fewer than MIN_PARTICLES_DEPTH particles across its depth.
fn depth_warnings(scene: &Scene) -> Vec<String> {
    let g = &scene.fluid.gravity;
    // the axis gravity acts along (the largest component); none without gravity
    let Some(axis) = (0..g.len())
        .filter(|&k| g[k] != 0.0)
        .max_by(|&a, &b| g[a].abs().total_cmp(&g[b].abs()))
    else {
        return Vec::new();
    };
    let dx = scene.numerics.dx;
    let names = ["x", "y", "z"];
    let boxes = &scene.fluid_box;
    (0..boxes.len())
        .filter_map(|b| {
            let (lo, hi) = water_column(scene, axis, b);
            let across = (hi - lo) / dx;
            (across < MIN_PARTICLES_DEPTH).then(|| {
                format!(
                    "fluid_box[{b}]: {across:.1} particles across the water's depth along {} \
                     (numerics.dx = {dx}); fewer than {MIN_PARTICLES_DEPTH} is below every \
                     validated resolution",
                    names[axis]
                )
            })
        })
        .collect()
}

/// The extent along `axis` of the water that fluid box `b` belongs to: the union of the
/// boxes over its footprint (overlapping it across `axis`) that overlap or touch it and
/// each other along `axis` (boxes stacked into one body of water).
fn water_column(scene: &Scene, axis: usize, b: usize) -> (f64, f64) {
    let boxes = &scene.fluid_box;
    let tol = 0.5 * scene.numerics.dx;
    let over = |i: usize| {
        (0..scene.dim)
            .filter(|&k| k != axis)
            .all(|k| boxes[b].min[k].max(boxes[i].min[k]) < boxes[b].max[k].min(boxes[i].max[k]))
    };
    let (mut lo, mut hi) = (boxes[b].min[axis], boxes[b].max[axis]);
    loop {
        let mut grew = false;
        for (i, o) in boxes.iter().enumerate() {
            if over(i) && o.min[axis] <= hi + tol && o.max[axis] >= lo - tol {
                if o.min[axis] < lo {
                    lo = o.min[axis];
                    grew = true;
                }
                if o.max[axis] > hi {
                    hi = o.max[axis];
                    grew = true;
                }
            }
        }
        if !grew {
            return (lo, hi);
        }
    }
}

/// The scene's kernel support radius (m).
fn kernel_support(scene: &Scene) -> f64 {
    let n = &scene.numerics;
    crate::kernel::Kernel::new(n.kernel, n.h_over_dx * n.dx, scene.dim).support()
}

/// Probes at points where no fluid will ever be: more than a kernel support outside the
/// tank, or inside a plate deeper than a kernel support. They read 0 throughout.
fn probe_warnings(scene: &Scene) -> Vec<String> {
    let d = scene.dim;
    let s = kernel_support(scene);
    let t = &scene.tank;
    let mut w = Vec::new();
    for (k, p) in scene.probe.iter().enumerate() {
        let Some(pos) = &p.position else { continue };
        // a 3D elevation probe names the horizontal point only
        let axes = match p.kind {
            ProbeKind::Pressure | ProbeKind::Velocity | ProbeKind::Vorticity => d,
            ProbeKind::Elevation => d - 1,
            _ => continue,
        };
        let outside = (0..axes).any(|a| pos[a] < t.min[a] - s || pos[a] > t.max[a] + s);
        if outside {
            w.push(format!(
                "probe[{k}] ({}): position {pos:?} lies more than a kernel support ({s:.4e} m) \
                 outside the tank {:?}..{:?}; no fluid will ever be there (it reads 0)",
                p.name, t.min, t.max
            ));
            continue;
        }
        if axes == d
            && let Some(pl) = scene
                .plate
                .iter()
                .find(|pl| (0..d).all(|a| pos[a] > pl.min[a] + s && pos[a] < pl.max[a] - s))
        {
            w.push(format!(
                "probe[{k}] ({}): position {pos:?} lies inside plate {:?} deeper than a kernel \
                 support ({s:.4e} m); no fluid will ever be there (it reads 0)",
                p.name, pl.name
            ));
        }
    }
    w
}

fn integrator_name(k: IntegratorKind) -> &'static str {
    match k {
        IntegratorKind::Rk2 => "rk2",
        IntegratorKind::Rk4 => "rk4",
        IntegratorKind::Symplectic => "symplectic",
        IntegratorKind::Verlet => "verlet",
    }
}

fn kernel_name(k: KernelKind) -> &'static str {
    match k {
        KernelKind::Gaussian => "gaussian",
        KernelKind::Wendland => "wendland",
        KernelKind::Cubic => "cubic",
    }
}
