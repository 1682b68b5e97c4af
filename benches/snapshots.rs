//! The particle snapshot of 100,000 particles (the dam break of scenes/dam_break.toml at
//! dx = 0.0026833 m, 99,681 particles, after 2e-4 s): its size and write time as VTK XML PolyData (the
//! default, `.vtp`) and as legacy ASCII VTK (`.vtk`), alternating, five writes of each;
//! the median time is printed, never asserted. Then the vorticity field's cost: five
//! `Simulation::vorticity` calls (what a snapshot with "vorticity" among output.fields
//! adds) against five steps, alternating, medians.
//!
//!   cargo bench --bench snapshots

use houle::Simulation;
use std::time::Instant;

fn main() {
    let root = env!("CARGO_MANIFEST_DIR");
    let dam = std::fs::read_to_string(format!("{root}/scenes/dam_break.toml")).unwrap();
    let mut sim = Simulation::from_toml_str(&dam.replace("dx = 0.012", "dx = 0.0026833")).unwrap();
    // a few steps, so that the values are a run's, not the starting lattice's short decimals
    sim.advance(2e-4).unwrap();
    let dir = std::env::temp_dir().join(format!("houle_bench_snap_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (xml, legacy) = (dir.join("p.vtp"), dir.join("p.vtk"));
    let (mut tx, mut tl) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        let t = Instant::now();
        houle::vtk::write_vtp(&sim, &xml).unwrap();
        tx.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        houle::vtk::write_particles(&sim, &legacy).unwrap();
        tl.push(t.elapsed().as_secs_f64());
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let size = |p: &std::path::Path| std::fs::metadata(p).unwrap().len() as f64 / 1e6;
    println!("{} particles", sim.particle_count());
    println!(
        "xml (.vtp):    {:.2} MB, {:.4} s (median of 5)",
        size(&xml),
        median(&mut tx)
    );
    println!(
        "legacy (.vtk): {:.2} MB, {:.4} s (median of 5)",
        size(&legacy),
        median(&mut tl)
    );
    let _ = std::fs::remove_dir_all(&dir);
    let (mut tw, mut ts) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        let t = Instant::now();
        let w = sim.vorticity();
        tw.push(t.elapsed().as_secs_f64());
        assert_eq!(w.len(), sim.particle_count());
        let t = Instant::now();
        sim.step().unwrap();
        ts.push(t.elapsed().as_secs_f64());
    }
    let (w, st) = (median(&mut tw), median(&mut ts));
    println!(
        "vorticity: {w:.4} s against a step's {st:.4} s (medians of 5): {:.2} steps",
        w / st
    );
}
