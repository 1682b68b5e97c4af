//! The symmetric pair loop against a brute-force gather (`check`).
use super::*;
use crate::boundary::Walls;
use crate::kernel::Kernel;
use crate::parallel::Halo;
use crate::scene::{KernelKind, Scene};

/// xorshift, so tests need no extra crate
fn rng(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// The symmetric loop (portable and, where the CPU has it, AVX2) against a brute-force
/// gather of the seed's forms over every slot, on a perturbed cloud filling a tank with
/// walls on every side (ghosts along walls and in corners), random velocities and
/// densities, with every combination of the artificial viscosity, the laminar viscosity,
/// the density diffusion and the shifting's concentration gradient.
fn check<const D: usize>(seed0: u64) {
    check_with::<D>(seed0, false)
}

/// `check`, or with `plate` a thin plate across the middle of the tank (2D: pairs cut by
/// it drop out; the brute force asks `Neighborhood::weight` of every pair).
fn check_with<const D: usize>(seed0: u64, plate: bool) {
    // the cube's side: 0.2 m in 3D (10³ particles: the brute force is quadratic, 0.3 m took
    // 30 s), 0.3 m in 2D; 992 of the 3D cube's 1000 particles are within a support of a wall
    let side: f64 = if D == 3 { 0.2 } else { 0.3 };
    let walls = if D == 2 {
        r#"["left", "right", "bottom", "top"]"#
    } else {
        r#"["left", "right", "bottom", "top", "front", "back"]"#
    };
    let vec = |v: f64| vec![v; D];
    let text = format!(
        "dim = {D}\nend_time = 1.0\n[fluid]\ngravity = {:?}\nreference_depth = 0.3\n\
         [numerics]\ndx = 0.02\nviscosity = {{ artificial = 0.05 }}\n\
         density_diffusion = {{ delta = 0.1 }}\n[tank]\nmin = {:?}\nmax = {:?}\n\
         walls = {walls}\nwall_condition = {{ bottom = \"no_slip\", top = \"no_slip\" }}\n\
         wall_velocity = {{ top = {:?} }}\n[[fluid_box]]\nmin = {:?}\nmax = {:?}\n{}",
        {
            let mut g = vec(0.0);
            g[D - 1] = -9.81;
            g
        },
        vec(0.0),
        vec(side),
        {
            let mut u = vec(0.0);
            u[0] = 0.7;
            u
        },
        vec(0.0),
        vec(side),
        if plate {
            "[[plate]]\nname = \"p\"\nmin = [0.08, 0.14]\nmax = [0.2, 0.16]\n"
        } else {
            ""
        }
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let scene_h = Scene::from_toml_str(&text.replace(
        "density_diffusion = { delta = 0.1 }",
        "density_diffusion = { delta = 0.1, form = \"fourtakas\" }",
    ))
    .unwrap();
    assert!(scene_h.numerics.density_diffusion.hydrostatic());
    let dx = 0.02;
    let h = 1.33 * dx;
    let kernel = Kernel::new(KernelKind::Gaussian, h, D);
    let support = kernel.support();
    let c0 = scene.sound_speed();
    let eos = Tait::new(1000.0, c0, scene.fluid.eos_exponent);
    let walls_m = Walls::<D>::from_scene(&scene, support);
    let walls_h = Walls::<D>::from_scene(&scene_h, support);
    let kg = Vect::<D>::from_column_slice(&scene_h.hydrostatic_density_gradient());
    let mass = 1000.0 * dx.powi(D as i32);
    let mut seed = seed0;
    let n_side = (side / dx).round() as usize;
    let mut x = Vec::new();
    let mut v = Vec::new();
    let mut rho = Vec::new();
    let mut id = Vec::new();
    let total = n_side.pow(D as u32);
    for c in 0..total {
        let mut p = Vect::<D>::zeros();
        let mut rem = c;
        for k in 0..D {
            let ik = rem % n_side;
            rem /= n_side;
            p[k] = (ik as f64 + 0.5 + 0.3 * (rng(&mut seed) - 0.5)) * dx;
        }
        if plate
            && p[0] > 0.08 - 0.3 * dx
            && p[0] < 0.2 + 0.3 * dx
            && p[1] > 0.14 - 0.3 * dx
            && p[1] < 0.16 + 0.3 * dx
        {
            continue;
        }
        x.push(p);
        v.push(Vect::<D>::from_fn(|_, _| rng(&mut seed) - 0.5));
        rho.push(1000.0 * (1.0 + 0.01 * (rng(&mut seed) - 0.5)));
        // storage order unrelated to the id order
        id.push(((c * 7919) % total) as u64 * 64);
    }
    let mut lo = [0.0; D];
    let mut hi = [0.0; D];
    for k in 0..D {
        lo[k] = -support;
        hi[k] = side + support;
    }
    const NU: f64 = 0.05;
    for combo in 0..32u32 {
        let (visc, lam, diff) = (combo & 1 != 0, combo & 2 != 0, combo & 4 != 0);
        let shift = combo & 8 != 0;
        // the Fourtakas form of the diffusion (only with it)
        let hydro = combo & 16 != 0;
        if hydro && !diff {
            continue;
        }
        let walls = if hydro { &walls_h } else { &walls_m };
        let pp = PairParams::<D> {
            table: GradTable::new(&kernel),
            s2: support * support,
            h,
            c0,
            mass,
            alpha: if visc { 0.05 } else { 0.0 },
            nu: if lam { NU } else { 0.0 },
            delta: if diff { 0.1 } else { 0.0 },
            hydrostatic: if hydro { kg } else { Vect::<D>::zeros() },
            shifting: if shift { 2.0 } else { 0.0 },
            plates: plate,
            eos,
            gravity: Vect::<D>::from_fn(|k, _| if k == D - 1 { -9.81 } else { 0.0 }),
        };
        let mut nb = Neighborhood::new(Grid::<D>::new(lo, hi, support), visc || diff, lam);
        nb.build(walls, mass, &eos, &x, &v, &rho, &id, &Halo::default());
        assert!(nb.ghost_count() > 0);
        // brute force: every slot, the seed's forms written plainly
        let vs = monaghan1992_viscosity::scale(mass, pp.alpha, c0);
        let ds = molteni2009_diffusion::scale(pp.delta, h, c0);
        let mut want = Vec::new();
        let mut scale = Vec::new();
        let mut pairs = 0u64;
        for i in 0..x.len() {
            let pi = eos.pressure(rho[i]);
            let mut a = Vect::<D>::zeros();
            let mut a_abs = 0.0;
            let mut d = 0.0;
            let mut d_abs = 0.0;
            let mut gc = Vect::<D>::zeros();
            let mut gc_abs = 0.0;
            for s in 0..nb.len() {
                if s == nb.slot_of[i] as usize {
                    continue;
                }
                let src = nb.source(s);
                let r = x[i] - src.x;
                let r2 = r.norm_squared();
                let wt = nb.weight(nb.slot_of[i] as usize, s);
                if r2 >= pp.s2 || wt == 0.0 {
                    continue;
                }
                pairs += 1;
                let f = pp.table.eval(r2) * wt;
                let dv = v[i] - src.v;
                let mut ta = -(pi + src.p) * src.vol * f / rho[i] * r;
                if visc {
                    let rho_j = src.rho;
                    let mu =
                        monaghan1992_viscosity::pair(h, &dv, &r, r2, 0.01 * h * h, rho[i], rho_j);
                    ta += vs * f * mu * r;
                }
                if lam {
                    // Morris et al. (1997): m_j (μ_i + μ_j) F r² u_ij / (ρ_i ρ_j (r² + η²))
                    // with m_j = ρ_j V_j and μ = ρ0 ν
                    let two_mu = 2.0 * 1000.0 * NU;
                    let eta2 = 0.01 * h * h;
                    // the viscous velocity: a no-slip ghost's 2 U - u
                    let dvv = v[i] - src.vv;
                    ta += (src.vol * two_mu * f * r2 / (rho[i] * (r2 + eta2))) * dvv;
                }
                let mut td = rho[i] * src.vol * f * dv.dot(&r);
                if diff {
                    // Fourtakas: (ρ_j − ρ_i) + (ρ0 g / c0²)·r_ij
                    let rho_i = if hydro { rho[i] - kg.dot(&r) } else { rho[i] };
                    td += ds * molteni2009_diffusion::pair(rho_i, src.rho, f, src.vol);
                }
                gc += src.vol * f * r;
                gc_abs += (src.vol * f * r).norm();
                a += ta;
                a_abs += ta.norm();
                d += td;
                d_abs += td.abs();
            }
            want.push((a + pp.gravity, d, gc));
            scale.push((a_abs + 9.81, d_abs + 1e-300, gc_abs + 1e-300));
        }
        let mut variants: Vec<ForceFn<D>> = vec![if plate {
            // the portable loop with every term, and the scene's choice below
            forces::<D, pair::With<true, true, true, true, true, true>, false>
        } else if hydro {
            match (visc, lam, shift) {
                (false, false, false) => {
                    forces::<D, pair::With<false, false, true, false, true>, false>
                }
                (true, false, false) => {
                    forces::<D, pair::With<true, false, true, false, true>, false>
                }
                (false, true, false) => {
                    forces::<D, pair::With<false, true, true, false, true>, false>
                }
                (true, true, false) => {
                    forces::<D, pair::With<true, true, true, false, true>, false>
                }
                (false, false, true) => {
                    forces::<D, pair::With<false, false, true, true, true>, false>
                }
                (true, false, true) => {
                    forces::<D, pair::With<true, false, true, true, true>, false>
                }
                (false, true, true) => {
                    forces::<D, pair::With<false, true, true, true, true>, false>
                }
                (true, true, true) => forces::<D, pair::With<true, true, true, true, true>, false>,
            }
        } else if shift {
            match (visc, lam, diff) {
                (false, false, false) => forces::<D, pair::With<false, false, false, true>, false>,
                (true, false, false) => forces::<D, pair::With<true, false, false, true>, false>,
                (false, true, false) => forces::<D, pair::With<false, true, false, true>, false>,
                (true, true, false) => forces::<D, pair::With<true, true, false, true>, false>,
                (false, false, true) => forces::<D, pair::With<false, false, true, true>, false>,
                (true, false, true) => forces::<D, pair::With<true, false, true, true>, false>,
                (false, true, true) => forces::<D, pair::With<false, true, true, true>, false>,
                (true, true, true) => forces::<D, pair::With<true, true, true, true>, false>,
            }
        } else {
            match (visc, lam, diff) {
                (false, false, false) => forces::<D, pair::With<false, false, false>, false>,
                (true, false, false) => forces::<D, pair::With<true, false, false>, false>,
                (false, true, false) => forces::<D, pair::With<false, true, false>, false>,
                (true, true, false) => forces::<D, pair::With<true, true, false>, false>,
                (false, false, true) => forces::<D, pair::With<false, false, true>, false>,
                (true, false, true) => forces::<D, pair::With<true, false, true>, false>,
                (false, true, true) => forces::<D, pair::With<false, true, true>, false>,
                (true, true, true) => forces::<D, pair::With<true, true, true>, false>,
            }
        }];
        if plate && !(visc && lam && diff && shift && hydro) {
            variants.clear();
        }
        if simd_available() || plate {
            variants.push(select::<D>(&pp));
        }
        for (vi, force) in variants.into_iter().enumerate() {
            for threads in [1, 3] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let got_pairs = pool.install(|| force(&pp, &mut nb, &rho));
                assert_eq!(
                    got_pairs, pairs,
                    "D = {D} visc {visc} lam {lam} diff {diff} variant {vi}"
                );
                let dr = nb.derivs();
                for i in 0..x.len() {
                    let (a, d, gc) = want[i];
                    let (sa, sd, sg) = scale[i];
                    let ea = (dr.acc(i) - a).norm() / sa;
                    let ed = (dr.drho(i) - d).abs() / sd;
                    if shift {
                        let eg = (dr.concentration_gradient(i) - gc).norm() / sg;
                        assert!(eg < 1e-12, "D = {D} combo {combo} particle {i}: grad C");
                    }
                    assert!(
                        ea < 1e-12 && ed < 1e-12,
                        "D = {D} visc {visc} lam {lam} diff {diff} variant {vi} threads {threads} \
                         particle {i}: acc {:?} vs {:?}, drho {} vs {d}",
                        dr.acc(i),
                        a,
                        dr.drho(i)
                    );
                }
            }
        }
    }
}

#[test]
fn symmetric_loop_equals_brute_force_2d() {
    check::<2>(0x2545_F491_4F6C_DD1D);
}

#[test]
fn symmetric_loop_equals_brute_force_with_a_plate() {
    check_with::<2>(0x1234_5678_9ABC_DEF1, true);
}

#[test]
fn symmetric_loop_equals_brute_force_3d() {
    check::<3>(0x9E37_79B9_7F4A_7C15);
}

/// The plates' nodes complete the support of the particles around a plate: on the
/// hydrostatic lattice of tests/data/plate_still_tank.toml (a plate one dx thick), the
/// pressure acceleration of every particle within two dx of the plate, its corners and
/// the tips included, equals that of the particle at the same depth far from it, to
/// 2e-3 g (measured: 1.3e-3 g; the lattice's own imbalance, the same everywhere, is up to
/// 1.0e-2 g).
#[test]
fn plate_nodes_complete_the_support_at_the_corners() {
    let text = std::fs::read_to_string("tests/data/plate_still_tank.toml").unwrap();
    let scene = Scene::from_toml_str(&text).unwrap();
    let dx = scene.numerics.dx;
    let kernel = Kernel::new(KernelKind::Wendland, 1.5 * dx, 2);
    let support = kernel.support();
    let eos = Tait::new(1000.0, scene.sound_speed(), scene.fluid.eos_exponent);
    let walls = Walls::<2>::from_scene(&scene, support);
    let mass = 1000.0 * dx * dx;
    let (b0, b1) = ([0.3, 0.14], [0.55, 0.15]);
    let (mut x, mut v, mut rho, mut id) = (vec![], vec![], vec![], vec![]);
    for i in 0..80 {
        for j in 0..20 {
            let p = Vect::<2>::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            if p[0] > b0[0] && p[0] < b1[0] && p[1] > b0[1] && p[1] < b1[1] {
                continue;
            }
            x.push(p);
            v.push(Vect::<2>::zeros());
            rho.push(eos.density(1000.0 * 9.81 * (0.2 - p[1])));
            id.push((x.len() as u64) << 6);
        }
    }
    let grid = Grid::<2>::new([-support; 2], [0.8 + support, 0.3 + support], support);
    let mut nb = Neighborhood::new(grid, true, false);
    nb.build(&walls, mass, &eos, &x, &v, &rho, &id, &Halo::default());
    nb.fill_plate_nodes(&walls, &kernel, &eos, mass);
    let table = GradTable::new(&kernel);
    // −(1/ρ_i) Σ_j (p_i + p_j) V_j w_ij ∇W_ij + g, by brute force
    let acc = |i: usize| {
        let si = nb.slot_of[i] as usize;
        let pi = eos.pressure(rho[i]);
        let mut a = Vect::<2>::new(0.0, -9.81);
        for s in (0..nb.len()).filter(|&s| s != si) {
            let src = nb.source(s);
            let r = x[i] - src.x;
            let (r2, w) = (r.norm_squared(), nb.weight(si, s));
            if r2 < support * support && w > 0.0 {
                a -= (pi + src.p) * src.vol * table.eval(r2) * w / rho[i] * r;
            }
        }
        a
    };
    let far = |y: f64| {
        let i = x
            .iter()
            .position(|p| (p[0] - 0.105).abs() < 1e-9 && (p[1] - y).abs() < 1e-9)
            .unwrap();
        acc(i)
    };
    let (mut worst, mut open, mut n) = (0.0f64, 0.0f64, 0);
    for (i, p) in x.iter().enumerate() {
        let dxp = (b0[0] - p[0]).max(p[0] - b1[0]).max(0.0);
        let dyp = (b0[1] - p[1]).max(p[1] - b1[1]).max(0.0);
        if dxp.hypot(dyp) < 2.0 * dx {
            let (a, a0) = (acc(i), far(p[1]));
            worst = worst.max((a - a0).norm());
            open = open.max(a0.norm());
            n += 1;
        }
    }
    assert!(n > 100, "{n} particles near the plate");
    assert!(
        open < 1.2e-2 * 9.81,
        "the lattice's own imbalance {open} m/s²"
    );
    println!(
        "{n} particles near the plate: worst difference {:.2e} g, open water {:.2e} g",
        worst / 9.81,
        open / 9.81
    );
    assert!(worst < 2e-3 * 9.81, "worst difference {worst} m/s²");
}
