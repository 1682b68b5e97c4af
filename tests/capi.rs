//! The C ABI driven from Rust (the same calls a C host makes), so that `cargo test` alone
//! covers the boundary; the C and Fortran tests under tests/c and tests/fortran run in ctest.

use houle::capi::*;
use std::ffi::{CStr, CString, c_char};
use std::ptr;

const SCENE: &str = r#"
dim = 2
end_time = 1.0
[fluid]
gravity = [0.0, -9.81]
reference_depth = 0.2
[numerics]
dx = 0.05
[tank]
min = [0.0, 0.0]
max = [1.0, 0.5]
walls = ["left", "right", "bottom"]
[[fluid_box]]
min = [0.0, 0.0]
max = [0.2, 0.2]
[[probe]]
name = "p1"
kind = "pressure"
position = [1.0, 0.05]
[[probe]]
name = "front"
kind = "front"
"#;

fn message() -> String {
    // SAFETY: never NULL, valid until the next failure on this thread.
    unsafe { CStr::from_ptr(houle_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

fn create(text: &str) -> Result<*mut houle_sim, (houle_status, String)> {
    let c = CString::new(text).unwrap();
    let mut sim = ptr::null_mut();
    // SAFETY: valid string and out-pointer.
    match unsafe { houle_create_from_toml(c.as_ptr(), &mut sim) } {
        houle_status::HOULE_OK => Ok(sim),
        s => Err((s, message())),
    }
}

#[test]
fn a_host_loop_through_the_c_abi() {
    let sim = create(SCENE).unwrap();
    unsafe {
        let mut n = 0i64;
        assert_eq!(houle_particle_count(sim, &mut n), houle_status::HOULE_OK);
        assert_eq!(n, 16);
        let name = c"front";
        let mut i = -1;
        assert_eq!(
            houle_probe_index(sim, name.as_ptr(), &mut i),
            houle_status::HOULE_OK
        );
        assert_eq!(i, 1);
        for k in 1..=5 {
            let t = k as f64 * 0.002;
            assert_eq!(houle_advance(sim, t), houle_status::HOULE_OK);
            let mut now = -1.0;
            assert_eq!(houle_time(sim, &mut now), houle_status::HOULE_OK);
            assert_eq!(now, t);
            let (mut by_name, mut by_index) = (0.0, 0.0);
            assert_eq!(
                houle_probe(sim, name.as_ptr(), &mut by_name),
                houle_status::HOULE_OK
            );
            assert_eq!(
                houle_probe_by_index(sim, i, &mut by_index),
                houle_status::HOULE_OK
            );
            assert_eq!(by_name, by_index);
            assert!(by_name > 0.17);
        }
        let mut xy = vec![f64::NAN; 32];
        assert_eq!(
            houle_get_positions(sim, xy.as_mut_ptr(), 32),
            houle_status::HOULE_OK
        );
        assert!(xy.iter().all(|x| x.is_finite()));
        let mut buf = [0 as c_char; 8];
        assert_eq!(
            houle_probe_name(sim, 0, buf.as_mut_ptr(), 8),
            houle_status::HOULE_OK
        );
        assert_eq!(CStr::from_ptr(buf.as_ptr()).to_str().unwrap(), "p1");
        houle_destroy(sim);
    }
}

#[test]
fn bad_input_gives_a_status_and_a_message() {
    let (s, m) = create("dim = = 2").unwrap_err();
    assert_eq!(s, houle_status::HOULE_ERR_SCENE);
    assert!(m.contains("TOML parse error"), "{m}");
    let (s, m) = create(&SCENE.replace("dx = 0.05", "dx = -1.0")).unwrap_err();
    assert_eq!(s, houle_status::HOULE_ERR_SCENE);
    assert!(m.contains("numerics.dx = -1"), "{m}");
    unsafe {
        let mut sim = ptr::null_mut();
        let path = c"/nonexistent/scene.toml";
        assert_eq!(
            houle_create(path.as_ptr(), &mut sim),
            houle_status::HOULE_ERR_IO
        );
        assert!(sim.is_null());
        assert!(message().contains("/nonexistent/scene.toml"));
        assert_eq!(
            houle_create(path.as_ptr(), ptr::null_mut()),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        assert_eq!(message(), "houle_create: out is NULL");
        let mut t = -1.0;
        assert_eq!(
            houle_time(ptr::null(), &mut t),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        assert_eq!(t, -1.0);
        houle_destroy(ptr::null_mut());

        let sim = create(SCENE).unwrap();
        let mut v = -1.0;
        assert_eq!(
            houle_probe(sim, c"p9".as_ptr(), &mut v),
            houle_status::HOULE_ERR_NOT_FOUND
        );
        assert!(message().contains("`p9`") && message().contains("p1, front"));
        let mut short = [7.0; 31];
        assert_eq!(
            houle_get_positions(sim, short.as_mut_ptr(), 31),
            houle_status::HOULE_ERR_BUFFER_TOO_SHORT
        );
        assert!(short.iter().all(|x| *x == 7.0));
        houle_destroy(sim);

        let sim =
            create(&SCENE.replace("dx = 0.05", "dx = 0.05\ndensity_drift_limit = 1e-12")).unwrap();
        let mut dt = -1.0;
        assert_eq!(houle_step(sim, &mut dt), houle_status::HOULE_ERR_UNSTABLE);
        assert_eq!(houle_step(sim, &mut dt), houle_status::HOULE_ERR_UNSTABLE);
        assert!(message().contains("failed earlier"), "{}", message());
        assert_eq!(dt, -1.0);
        houle_destroy(sim);
    }
}

#[test]
fn handles_and_messages_are_independent_across_threads() {
    let workers: Vec<_> = (0..3)
        .map(|k| {
            std::thread::spawn(move || {
                let sim = create(SCENE).unwrap();
                unsafe {
                    assert_eq!(
                        houle_advance(sim, 0.001 * (k + 1) as f64),
                        houle_status::HOULE_OK
                    );
                    let mut v = 0.0;
                    let bad = CString::new(format!("nope{k}")).unwrap();
                    assert_eq!(
                        houle_probe(sim, bad.as_ptr(), &mut v),
                        houle_status::HOULE_ERR_NOT_FOUND
                    );
                    // each thread sees its own last message
                    assert!(message().contains(&format!("`nope{k}`")), "{}", message());
                    houle_destroy(sim);
                }
            })
        })
        .collect();
    for w in workers {
        w.join().unwrap();
    }
}

/// houle_set_positions: a host places the particles (here the column moved 0.1 m right,
/// its first row on the bed); a position outside the tank, NaN, a wrong length or NULL is
/// refused and changes nothing.
#[test]
fn a_host_sets_the_positions() {
    let sim = create(SCENE).unwrap();
    unsafe {
        let mut n = 0i64;
        houle_particle_count(sim, &mut n);
        let mut x = vec![0.0; 2 * n as usize];
        houle_get_positions(sim, x.as_mut_ptr(), 2 * n);
        let moved: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, &c)| if i % 2 == 0 { c + 0.1 } else { c - 0.025 })
            .collect();
        assert_eq!(
            houle_set_positions(sim, moved.as_ptr(), 2 * n),
            houle_status::HOULE_OK
        );
        let mut back = vec![0.0; 2 * n as usize];
        houle_get_positions(sim, back.as_mut_ptr(), 2 * n);
        assert_eq!(back, moved);
        let mut front = 0.0;
        houle_probe(sim, c"front".as_ptr(), &mut front);
        assert_eq!(front, 0.275);
        let refused = |x: &[f64], len: i64, status: houle_status, says: &str| {
            assert_eq!(houle_set_positions(sim, x.as_ptr(), len), status);
            assert!(message().contains(says), "{}", message());
        };
        let mut bad = moved.clone();
        bad[7] = -1e-12;
        refused(
            &bad,
            2 * n,
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            "x[6..8]",
        );
        assert!(message().contains("outside the tank along axis 1 ([0, 0.5])"));
        bad[7] = f64::NAN;
        refused(
            &bad,
            2 * n,
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            "not a finite",
        );
        bad[7] = 0.0;
        bad[6] = 1.0 + 1e-9;
        refused(
            &bad,
            2 * n,
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            "axis 0",
        );
        refused(
            &moved,
            2 * n - 1,
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            "it needs 32",
        );
        refused(
            &moved,
            -1,
            houle_status::HOULE_ERR_INVALID_ARGUMENT,
            "len = -1",
        );
        assert_eq!(
            houle_set_positions(sim, ptr::null(), 2 * n),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        houle_get_positions(sim, back.as_mut_ptr(), 2 * n);
        assert_eq!(back, moved);
        assert_eq!(houle_advance(sim, 0.01), houle_status::HOULE_OK);
        houle_destroy(sim);
    }
}

/// houle_set_velocities: a host starts the flow; bad values change nothing.
#[test]
fn a_host_sets_the_velocities() {
    let sim = create(SCENE).unwrap();
    unsafe {
        let mut n = 0i64;
        houle_particle_count(sim, &mut n);
        let uv: Vec<f64> = (0..2 * n)
            .map(|i| if i % 2 == 0 { 0.1 } else { -0.05 })
            .collect();
        assert_eq!(
            houle_set_velocities(sim, uv.as_ptr(), 2 * n),
            houle_status::HOULE_OK
        );
        let mut back = vec![0.0; 2 * n as usize];
        houle_get_velocities(sim, back.as_mut_ptr(), 2 * n);
        assert_eq!(back, uv);
        // wrong length, NaN, negative length, NULL: refused, velocities unchanged
        assert_eq!(
            houle_set_velocities(sim, uv.as_ptr(), 2 * n - 1),
            houle_status::HOULE_ERR_INVALID_ARGUMENT
        );
        assert!(message().contains("it needs 32"), "{}", message());
        let mut bad = uv.clone();
        bad[5] = f64::NAN;
        assert_eq!(
            houle_set_velocities(sim, bad.as_ptr(), 2 * n),
            houle_status::HOULE_ERR_INVALID_ARGUMENT
        );
        assert!(
            message().contains("uv[5] = NaN") && message().contains("component 1"),
            "{}",
            message()
        );
        assert_eq!(
            houle_set_velocities(sim, uv.as_ptr(), -1),
            houle_status::HOULE_ERR_INVALID_ARGUMENT
        );
        assert_eq!(
            houle_set_velocities(sim, ptr::null(), 2 * n),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        houle_get_velocities(sim, back.as_mut_ptr(), 2 * n);
        assert_eq!(back, uv);
        // the flow goes on from there: the front moves right at 0.1 m/s at first
        let mut front0 = 0.0;
        houle_probe(sim, c"front".as_ptr(), &mut front0);
        assert_eq!(houle_advance(sim, 0.01), houle_status::HOULE_OK);
        let mut front1 = 0.0;
        houle_probe(sim, c"front".as_ptr(), &mut front1);
        assert!(front1 - front0 > 0.0009, "{front0} -> {front1}");
        houle_destroy(sim);
    }
}

/// houle_set_wavemaker / houle_get_wavemaker / houle_reflection through the C ABI: the
/// outputs are written only on success, NULLs and bad values are refused with a message.
#[test]
fn the_wavemaker_and_the_reflection_through_the_c_abi() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/wave_channel_host.toml"
    ))
    .unwrap()
    .replace(
        "[output]",
        "[[analysis]]\nname = \"R\"\nkind = \"reflection\"\nmethod = \"goda-suzuki\"\n\
         gauges = [\"g_0\", \"g_1\"]\nfrequency = 1.5\nwindow = [0.0, 1.0]\n[output]",
    );
    let sim = create(&text).unwrap();
    unsafe {
        let (mut x, mut u) = (7.0, 7.0);
        assert_eq!(
            houle_get_wavemaker(sim, &mut x, &mut u),
            houle_status::HOULE_OK
        );
        assert_eq!((x, u), (0.0, 0.0));
        let mut dt = 0.0;
        assert_eq!(
            houle_step(sim, &mut dt),
            houle_status::HOULE_ERR_INVALID_ARGUMENT
        );
        assert!(message().contains("houle_set_wavemaker"), "{}", message());
        assert_eq!(
            houle_set_wavemaker(sim, f64::NAN, 0.0),
            houle_status::HOULE_ERR_INVALID_ARGUMENT
        );
        assert!(message().contains("finite"), "{}", message());
        assert_eq!(
            houle_set_wavemaker(sim, 0.002, 0.02),
            houle_status::HOULE_OK
        );
        assert_eq!(houle_step(sim, &mut dt), houle_status::HOULE_OK);
        assert_eq!(
            houle_get_wavemaker(sim, &mut x, &mut u),
            houle_status::HOULE_OK
        );
        assert_eq!((x, u), (0.002 + 0.02 * dt, 0.02));
        assert_eq!(
            houle_get_wavemaker(sim, ptr::null_mut(), &mut u),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        let (mut kr, mut hi, mut hr) = (-1.0, -1.0, -1.0);
        assert_eq!(
            houle_reflection(sim, c"R".as_ptr(), &mut kr, &mut hi, &mut hr),
            houle_status::HOULE_ERR_INVALID_ARGUMENT
        );
        assert!(message().contains("at least one period"), "{}", message());
        assert_eq!((kr, hi, hr), (-1.0, -1.0, -1.0));
        assert_eq!(
            houle_reflection(sim, c"nope".as_ptr(), &mut kr, &mut hi, &mut hr),
            houle_status::HOULE_ERR_INVALID_ARGUMENT
        );
        assert!(message().contains("no analysis \"nope\""), "{}", message());
        assert_eq!(
            houle_reflection(sim, ptr::null(), &mut kr, &mut hi, &mut hr),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        // a paddle at rest for a second: still water, a finite (tiny) wave
        while {
            let mut t = 0.0;
            houle_time(sim, &mut t);
            t < 1.0
        } {
            assert_eq!(houle_set_wavemaker(sim, 0.0, 0.0), houle_status::HOULE_OK);
            assert_eq!(
                houle_step_limited(sim, 0.05, &mut dt),
                houle_status::HOULE_OK
            );
        }
        assert_eq!(
            houle_reflection(sim, c"R".as_ptr(), &mut kr, &mut hi, &mut hr),
            houle_status::HOULE_OK,
            "{}",
            message()
        );
        assert!(kr.is_finite() && hi >= 0.0 && hr >= 0.0);
        houle_destroy(sim);
    }
}

/// houle_plate_force_parts on the no-slip plate of tests/data/stokes_plate.toml: the
/// parts are the library's, and they sum to houle_plate_force's force; bad input refused.
#[test]
fn a_plate_force_in_parts_through_the_c_abi() {
    let text = std::fs::read_to_string("tests/data/stokes_plate.toml").unwrap();
    let sim = create(&text).unwrap();
    let mut rust = houle::Simulation::from_toml_str(&text).unwrap();
    rust.advance(0.001).unwrap();
    let [(want_p, _), (want_v, _)] = rust.plate_force_parts("plate").unwrap();
    unsafe {
        assert_eq!(
            houle_advance(sim, 0.001),
            houle_status::HOULE_OK,
            "{}",
            message()
        );
        let (mut p, mut v) = ([7.0f64; 3], [7.0f64; 3]);
        assert_eq!(
            houle_plate_force_parts(sim, c"plate".as_ptr(), p.as_mut_ptr(), v.as_mut_ptr()),
            houle_status::HOULE_OK,
            "{}",
            message()
        );
        assert_eq!((p, v), (want_p, want_v));
        // the plate drags the water along x: the water holds it back
        assert!(v[0] < 0.0 && v[2] == 0.0, "{v:?}");
        let (mut f, mut m) = ([7.0f64; 3], 7.0f64);
        assert_eq!(
            houle_plate_force(sim, c"plate".as_ptr(), f.as_mut_ptr(), &mut m),
            houle_status::HOULE_OK
        );
        assert_eq!(f, [p[0] + v[0], p[1] + v[1], 0.0]);
        let mut g = [7.0f64; 3];
        assert_eq!(
            houle_plate_force_parts(sim, c"nope".as_ptr(), g.as_mut_ptr(), v.as_mut_ptr()),
            houle_status::HOULE_ERR_NOT_FOUND
        );
        assert!(message().contains("plates are: plate"), "{}", message());
        assert_eq!(
            houle_plate_force_parts(sim, c"plate".as_ptr(), g.as_mut_ptr(), ptr::null_mut()),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        assert!(message().contains("viscous is NULL"), "{}", message());
        assert_eq!(g, [7.0; 3]);
        houle_destroy(sim);
    }
}

#[test]
fn a_plate_force_through_the_c_abi() {
    let text = std::fs::read_to_string("tests/data/plate_still_tank.toml").unwrap();
    let sim = create(&text).unwrap();
    let rust = houle::Simulation::new(houle::Scene::from_toml_str(&text).unwrap()).unwrap();
    let (want, want_m) = rust.plate_force("plate").unwrap();
    unsafe {
        let (mut f, mut m) = ([7.0f64; 3], 7.0f64);
        assert_eq!(
            houle_plate_force(sim, c"plate".as_ptr(), f.as_mut_ptr(), &mut m),
            houle_status::HOULE_OK
        );
        assert_eq!((f, m), (want, want_m));
        assert!(f[1] > 24.0 && f[2] == 0.0);
        // bad input: a status, a message, the outputs untouched
        let (mut g, mut n) = ([7.0f64; 3], 7.0f64);
        assert_eq!(
            houle_plate_force(sim, c"nope".as_ptr(), g.as_mut_ptr(), &mut n),
            houle_status::HOULE_ERR_NOT_FOUND
        );
        assert!(message().contains("plates are: plate"), "{}", message());
        assert_eq!(
            houle_plate_force(sim, c"plate".as_ptr(), ptr::null_mut(), &mut n),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        assert!(message().contains("force is NULL"), "{}", message());
        assert_eq!(
            houle_plate_force(sim, c"plate".as_ptr(), g.as_mut_ptr(), ptr::null_mut()),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        assert!(message().contains("moment is NULL"), "{}", message());
        assert_eq!(
            houle_plate_force(ptr::null(), c"plate".as_ptr(), g.as_mut_ptr(), &mut n),
            houle_status::HOULE_ERR_NULL_ARGUMENT
        );
        assert_eq!((g, n), ([7.0; 3], 7.0));
        houle_destroy(sim);
    }
}
