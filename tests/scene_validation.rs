//! Bad scenes give an error that names the key and the value; nothing panics.

use houle::{HouleError, Scene, Simulation};

const GOOD: &str = r#"
dim = 2
end_time = 1.0
[fluid]
gravity = [0.0, -9.81]
reference_depth = 0.3
[numerics]
dx = 0.02
[tank]
min = [0.0, 0.0]
max = [1.0, 0.6]
walls = ["left", "right", "bottom"]
[[fluid_box]]
min = [0.0, 0.0]
max = [0.4, 0.3]
[[probe]]
name = "p"
kind = "pressure"
position = [1.0, 0.05]
"#;

fn scene_err(text: &str) -> String {
    match Scene::from_toml_str(text) {
        Err(HouleError::Scene(m)) => m,
        Err(e) => panic!("expected a scene error, got {e}"),
        Ok(_) => panic!("expected an error for:\n{text}"),
    }
}

fn with(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

#[test]
fn good_scene_parses_with_defaults() {
    let s = Scene::from_toml_str(GOOD).unwrap();
    assert_eq!(s.fluid.rest_density, 1000.0);
    assert_eq!(s.numerics.h_over_dx, 1.33);
    assert_eq!(s.numerics.cfl, 0.2);
    assert_eq!(s.output.probe_interval, 0.001);
    let sim = Simulation::new(s).unwrap();
    assert_eq!(sim.particle_count(), 20 * 15);
}

/// Every scene in scenes/ parses and builds (the build checks what parsing cannot: gauge
/// spacings against the wavelength, plates against the fluid, ...).
#[test]
fn shipped_scenes_are_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    for path in files {
        let s = Scene::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        Simulation::new(s).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

#[test]
fn unknown_keys_are_errors() {
    let m = scene_err(&with("dx = 0.02", "dx = 0.02\ndxx = 0.01"));
    assert!(m.contains("dxx"), "{m}");
    let m = scene_err(&with("[tank]", "[tank]\nwals = []"));
    assert!(m.contains("wals"), "{m}");
    let m = scene_err(&with("end_time = 1.0", "end_time = 1.0\nend_tme = 2.0"));
    assert!(m.contains("end_tme"), "{m}");
    let m = scene_err(&with(r#"kind = "pressure""#, r#"kind = "presure""#));
    assert!(m.contains("presure"), "{m}");
    let m = scene_err(&with(r#""bottom"]"#, r#""botom"]"#));
    assert!(m.contains("botom"), "{m}");
}

#[test]
fn impossible_values_name_key_and_value() {
    let cases = [
        ("dx = 0.02", "dx = -0.01", "numerics.dx", "-0.01"),
        ("dx = 0.02", "dx = 0.0", "numerics.dx", "0"),
        ("dx = 0.02", "dx = nan", "numerics.dx", "NaN"),
        ("dx = 0.02", "dx = 0.02\ncfl = 1.5", "numerics.cfl", "1.5"),
        ("dx = 0.02", "dx = 0.02\ncfl = 0.0", "numerics.cfl", "0"),
        (
            "dx = 0.02",
            "dx = 0.02\nh_over_dx = 9.0",
            "numerics.h_over_dx",
            "9",
        ),
        (
            "dx = 0.02",
            "dx = 0.02\nviscosity = { artificial = -1.0 }",
            "viscosity.artificial",
            "-1",
        ),
        (
            "dx = 0.02",
            "dx = 0.02\ndensity_diffusion = { delta = inf }",
            "delta",
            "inf",
        ),
        ("end_time = 1.0", "end_time = -1.0", "end_time", "-1"),
        ("dim = 2", "dim = 4", "dim", "4"),
        (
            "reference_depth = 0.3",
            "reference_depth = 0.0",
            "fluid.reference_depth",
            "0",
        ),
        (
            "gravity = [0.0, -9.81]",
            "gravity = [0.0, -9.81, 0.0]",
            "fluid.gravity",
            "must have 2 components",
        ),
        (
            "gravity = [0.0, -9.81]",
            "gravity = [0.0, nan]",
            "fluid.gravity[1]",
            "NaN",
        ),
        (
            "max = [0.4, 0.3]",
            "max = [1.4, 0.3]",
            "fluid_box[0]",
            "outside the tank",
        ),
        ("max = [1.0, 0.6]", "max = [-1.0, 0.6]", "tank.max[0]", "-1"),
        (
            "position = [1.0, 0.05]",
            "position = [1.0]",
            "probe[0].position",
            "must have 2 components",
        ),
        (
            "position = [1.0, 0.05]",
            "x = 1.0",
            "probe[0]",
            "needs position",
        ),
    ];
    for (from, to, key, value) in cases {
        let m = scene_err(&with(from, to));
        assert!(
            m.contains(key) && m.contains(value),
            "{to}: message `{m}` should name `{key}` and `{value}`"
        );
    }
}

#[test]
fn probes_need_unique_names() {
    let m = scene_err(&format!(
        "{GOOD}\n[[probe]]\nname = \"p\"\nkind = \"front\"\n"
    ));
    assert!(m.contains("\"p\"") && m.contains("already used"), "{m}");
}

#[test]
fn missing_file_is_an_io_error() {
    match Scene::from_file("/nonexistent/scene.toml") {
        Err(HouleError::Io(m)) => assert!(m.contains("/nonexistent/scene.toml"), "{m}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn malformed_toml_is_a_scene_error() {
    let m = scene_err("dim = 2\n[fluid\n");
    assert!(m.contains("line 2"), "{m}");
}

#[test]
fn density_diffusion_forms() {
    use houle::scene::DensityDiffusion;
    let parse = |v: &str| {
        Scene::from_toml_str(&with(
            "dx = 0.02",
            &format!("dx = 0.02\ndensity_diffusion = {v}"),
        ))
        .map(|s| s.numerics.density_diffusion)
    };
    assert_eq!(parse("\"none\"").unwrap(), DensityDiffusion::None);
    assert_eq!(
        parse("{ delta = 0.1 }").unwrap(),
        DensityDiffusion::Delta(0.1)
    );
    assert_eq!(
        parse("{ delta = 0.1, form = \"molteni\" }").unwrap(),
        DensityDiffusion::Delta(0.1)
    );
    assert_eq!(
        parse("{ delta = 0.05, form = \"fourtakas\" }").unwrap(),
        DensityDiffusion::Fourtakas(0.05)
    );
    // written back as read (the Molteni form as before, so old checkpoints match)
    for v in [
        "{ delta = 0.1 }",
        "{ delta = 0.05, form = \"fourtakas\" }",
        "\"none\"",
    ] {
        let s = Scene::from_toml_str(&with(
            "dx = 0.02",
            &format!("dx = 0.02\ndensity_diffusion = {v}"),
        ))
        .unwrap();
        let text = toml::to_string(&s).unwrap();
        assert_eq!(Scene::from_toml_str(&text).unwrap(), s, "{v}");
        if v == "{ delta = 0.1 }" {
            assert!(!text.contains("form"), "{text}");
        }
    }
    for (v, want) in [
        ("{ delta = 0.1, form = \"antuono\" }", "antuono"),
        ("{ delta = 0.1, shape = 1 }", "shape"),
        ("{ form = \"fourtakas\" }", "delta"),
        ("\"fourtakas\"", "fourtakas"),
        ("{ delta = -0.1, form = \"fourtakas\" }", "-0.1"),
        ("{ delta = nan, form = \"fourtakas\" }", "NaN"),
    ] {
        let m = scene_err(&with(
            "dx = 0.02",
            &format!("dx = 0.02\ndensity_diffusion = {v}"),
        ));
        assert!(
            m.contains(want) && m.contains("density_diffusion"),
            "{v}: {m}"
        );
    }
    // the hydrostatic profile is not periodic along gravity
    let m = scene_err(
        &with(
            "dx = 0.02",
            "dx = 0.02\ndensity_diffusion = { delta = 0.1, form = \"fourtakas\" }",
        )
        .replace(
            "walls = [\"left\", \"right\", \"bottom\"]",
            "walls = [\"left\", \"right\"]\nperiodic = [\"y\"]",
        ),
    );
    assert!(
        m.contains("tank.periodic") && m.contains("fourtakas"),
        "{m}"
    );
}
