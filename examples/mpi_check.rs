//! An MPI host written in Rust, for the decomposition tests (tests/mpi.rs) and the MPI
//! benchmark: runs a scene serially (`--serial`, no MPI at all) or on the ranks of
//! MPI_COMM_WORLD, and writes on rank 0 one line per step with a fingerprint of the whole
//! particle state (every rank's particles), the probe values and the slab balance, then
//! every particle's state sorted by id. Two runs agree bit for bit iff the files are equal.
//!
//! mpi_check SCENE --out FILE [--serial] [--end-time T] [--rebalance N] [--slabs X1,X2,...]
//!           [--probe-every N] [--timing] [--steps N] [--shift DX]
//!
//! --timing skips the fingerprints and probes (for the benchmark, scripts/bench_mpi.sh);
//! --steps stops after N steps; --shift moves every particle DX along x before the first
//! step (Simulation::set_positions, the host placing the particles).

use houle::{Scene, Simulation};
use mpi::collective::SystemOperation;
use mpi::traits::*;
use std::fmt::Write as _;
use std::io::Write as _;
use std::time::Instant;

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Order-independent fingerprint of (id, x, v, rho) of the local particles.
fn fingerprint(sim: &Simulation) -> u64 {
    let d = sim.dim();
    let (ids, x, v, rho) = (
        sim.ids(),
        sim.positions(),
        sim.velocities(),
        sim.densities(),
    );
    let mut sum = 0u64;
    for i in 0..ids.len() {
        let mut h = splitmix(ids[i]);
        for k in 0..d {
            h = splitmix(h ^ x[d * i + k].to_bits());
            h = splitmix(h ^ v[d * i + k].to_bits());
        }
        h = splitmix(h ^ rho[i].to_bits());
        sum = sum.wrapping_add(h);
    }
    sum
}

struct Args {
    scene: String,
    out: String,
    serial: bool,
    end_time: Option<f64>,
    rebalance: Option<u32>,
    slabs: Option<Vec<f64>>,
    probe_every: u64,
    timing: bool,
    steps: Option<u64>,
    shift: Option<f64>,
}

fn parse() -> Args {
    let mut a = Args {
        scene: String::new(),
        out: String::new(),
        serial: false,
        end_time: None,
        rebalance: None,
        slabs: None,
        probe_every: 1,
        timing: false,
        steps: None,
        shift: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(s) = it.next() {
        let mut val = || it.next().expect("missing value");
        match s.as_str() {
            "--out" => a.out = val(),
            "--serial" => a.serial = true,
            "--timing" => a.timing = true,
            "--end-time" => a.end_time = Some(val().parse().expect("end time")),
            "--rebalance" => a.rebalance = Some(val().parse().expect("rebalance")),
            "--probe-every" => a.probe_every = val().parse().expect("probe-every"),
            "--steps" => a.steps = Some(val().parse().expect("steps")),
            "--shift" => a.shift = Some(val().parse().expect("shift")),
            "--slabs" => {
                a.slabs = Some(val().split(',').map(|v| v.parse().expect("slab")).collect())
            }
            _ if a.scene.is_empty() => a.scene = s,
            _ => panic!("unknown argument {s}"),
        }
    }
    assert!(
        !a.scene.is_empty() && !a.out.is_empty(),
        "usage: see the file header"
    );
    a
}

fn main() {
    let args = parse();
    let mut scene = Scene::from_file(&args.scene).expect("scene");
    if let Some(t) = args.end_time {
        scene.end_time = t;
    }
    if let Some(n) = args.rebalance {
        scene.parallel.rebalance_interval = n;
    }
    let end = scene.end_time;
    // the universe must outlive the simulation (destroy before MPI_Finalize)
    let universe;
    let world;
    let mut sim;
    if args.serial {
        sim = Simulation::new(scene).expect("create");
        world = None;
        universe = None;
    } else {
        let (u, _) = mpi::initialize_with_threading(mpi::Threading::Serialized).expect("MPI init");
        let w = u.world();
        // SAFETY: reading the handle of a live communicator.
        let fcomm = unsafe { mpi::ffi::RSMPI_Comm_c2f(w.as_raw()) };
        sim = Simulation::from_scene_mpi(scene, fcomm as i32).expect("create (MPI)");
        world = Some(w);
        universe = Some(u);
    }
    let (rank, size) = sim.rank();
    if let (Some(slabs), Some(_)) = (&args.slabs, &world) {
        assert_eq!(slabs.len(), size + 1, "--slabs needs ranks + 1 bounds");
        sim.set_slab(slabs[rank], slabs[rank + 1])
            .expect("set_slab");
    }
    if let Some(dx) = args.shift {
        // the host moves every particle dx along x (set_positions: some into another slab)
        let d = sim.dim();
        let x: Vec<f64> = sim
            .positions()
            .into_iter()
            .enumerate()
            .map(|(i, c)| if i % d == 0 { c + dx } else { c })
            .collect();
        sim.set_positions(&x).expect("set_positions");
    }
    let sum_u64 = |v: u64| -> u64 {
        match &world {
            Some(w) => {
                let mut out = 0u64;
                w.all_reduce_into(&v, &mut out, SystemOperation::sum());
                out
            }
            None => v,
        }
    };
    let counts = |n: u64| -> Vec<u64> {
        match &world {
            Some(w) => {
                let mut out = vec![0u64; size];
                w.all_gather_into(&n, &mut out[..]);
                out
            }
            None => vec![n],
        }
    };
    let mut log = String::new();
    let t0 = Instant::now();
    let mut rebalances = 0;
    let mut worst_after_rebalance: f64 = 1.0;
    let mut step = 0u64;
    while sim.time() < end && args.steps.is_none_or(|n| step < n) {
        let dt = sim.step_limited(end - sim.time()).expect("step");
        step += 1;
        if !args.timing {
            let fp = sum_u64(fingerprint(&sim));
            let total = sum_u64(sim.particle_count() as u64);
            let _ = write!(log, "{step} {:016x} {:016x} n={total}", dt.to_bits(), fp);
            if step.is_multiple_of(args.probe_every) {
                for v in sim.probe_values() {
                    let _ = write!(log, " {:016x}", v.to_bits());
                }
            }
            log.push('\n');
        }
        let ps = sim.parallel_stats();
        if ps.rebalances > rebalances {
            rebalances = ps.rebalances;
            let c = counts(sim.particle_count() as u64);
            let mean = c.iter().sum::<u64>() as f64 / size as f64;
            let max = *c.iter().max().unwrap() as f64;
            worst_after_rebalance = worst_after_rebalance.max(max / mean);
            if rank == 0 {
                eprintln!(
                    "rebalance at step {step}: counts {c:?}, max/mean {:.4}",
                    max / mean
                );
            }
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    // every particle, sorted by id, gathered on rank 0
    let d = sim.dim();
    let mut rows: Vec<(u64, Vec<u64>)> = Vec::new();
    {
        let (ids, x, v, rho) = (
            sim.ids(),
            sim.positions(),
            sim.velocities(),
            sim.densities(),
        );
        let mut mine: Vec<u64> = Vec::new();
        for i in 0..ids.len() {
            mine.push(ids[i]);
            mine.extend((0..d).map(|k| x[d * i + k].to_bits()));
            mine.extend((0..d).map(|k| v[d * i + k].to_bits()));
            mine.push(rho[i].to_bits());
        }
        let all: Vec<u64> = match &world {
            Some(w) => {
                let n = counts(mine.len() as u64);
                let mut all = vec![0u64; n.iter().sum::<u64>() as usize];
                let root = w.process_at_rank(0);
                if rank == 0 {
                    let counts: Vec<i32> = n.iter().map(|&c| c as i32).collect();
                    let displs: Vec<i32> = counts
                        .iter()
                        .scan(0, |acc, &c| {
                            let d = *acc;
                            *acc += c;
                            Some(d)
                        })
                        .collect();
                    let mut part =
                        mpi::datatype::PartitionMut::new(&mut all[..], &counts[..], &displs[..]);
                    root.gather_varcount_into_root(&mine[..], &mut part);
                } else {
                    root.gather_varcount_into(&mine[..]);
                }
                all
            }
            None => mine,
        };
        let w = 2 * d + 2;
        for r in all.chunks_exact(w) {
            rows.push((r[0], r[1..].to_vec()));
        }
        rows.sort_by_key(|r| r.0);
    }
    let ps = sim.parallel_stats();
    let stats = sim.stats();
    if rank == 0 {
        let mut f = std::fs::File::create(&args.out).expect("out file");
        f.write_all(log.as_bytes()).unwrap();
        for (id, r) in &rows {
            let hex: Vec<String> = r.iter().map(|w| format!("{w:016x}")).collect();
            writeln!(f, "p {id} {}", hex.join(" ")).unwrap();
        }
        eprintln!(
            "ranks {size} steps {step} particles {} wall {wall:.3} s rebalances {} \
             worst max/mean after rebalance {worst_after_rebalance:.4}",
            rows.len(),
            ps.rebalances
        );
    }
    // per-rank decomposition figures, for the benchmark
    let line = format!(
        "rank {rank}: particles {} halo {} bytes_sent/step {:.0} exchange {:.3} s rebalance {:.3} s ({} rebalances) pairs {}",
        sim.particle_count(),
        ps.halo_particles,
        ps.bytes_sent as f64 / step.max(1) as f64,
        ps.exchange_seconds,
        ps.rebalance_seconds,
        ps.rebalances,
        stats.pair_interactions
    );
    eprintln!("{line}");
    drop(sim);
    drop(world);
    drop(universe);
}
