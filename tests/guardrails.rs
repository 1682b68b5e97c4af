//! The accuracy guardrails (issue 15; docs/SCENE.md, "Limits"): each one triggered by a
//! scene of tests/data/guardrails/ (first line `# guardrail: TEXT`), seen from the library
//! and from the runner (printed, and in DIR/warnings.txt), and turned into an error naming
//! it by `numerics.strict = true`. tests/c/test_guardrails.c reads the same scenes from C.

use houle::Simulation;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scenes() -> Vec<(PathBuf, String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/guardrails");
    let mut out: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            let first = text.lines().next().unwrap();
            let needle = first
                .strip_prefix("# guardrail: ")
                .unwrap_or_else(|| panic!("{}: no `# guardrail:` line", p.display()))
                .to_string();
            (p, text, needle)
        })
        .collect();
    out.sort();
    assert!(out.len() >= 5, "{out:?}");
    out
}

fn strict(text: &str) -> String {
    assert!(text.contains("[numerics]\n"));
    text.replacen("[numerics]\n", "[numerics]\nstrict = true\n", 1)
}

/// Each guardrail is a warning of the library (after at most three steps: the density
/// guardrail is measured while stepping), and nothing else warns on these scenes.
#[test]
fn each_guardrail_warns_through_the_library() {
    for (path, _, needle) in scenes() {
        let mut sim = Simulation::from_file(&path).unwrap();
        for _ in 0..3 {
            sim.step().unwrap();
        }
        let w = sim.warnings();
        assert!(
            w.len() == 1 && w[0].contains(&needle),
            "{}: {w:?}",
            path.display()
        );
    }
}

/// With numerics.strict = true each guardrail is an error naming it and the key: at
/// creation, or at the step that measures it (the state kept at the last good step).
#[test]
fn strict_turns_each_guardrail_into_an_error() {
    for (path, text, needle) in scenes() {
        let e = match Simulation::from_toml_str(&strict(&text)) {
            Err(e) => e.to_string(),
            Ok(mut sim) => {
                let t0 = sim.time();
                let e = (0..3)
                    .find_map(|_| sim.step().err())
                    .unwrap_or_else(|| panic!("{}: no error in 3 steps", path.display()));
                assert!(sim.time() >= t0 && sim.positions().iter().all(|c| c.is_finite()));
                e.to_string()
            }
        };
        assert!(
            e.contains(&needle) && e.contains("numerics.strict = true"),
            "{}: {e}",
            path.display()
        );
    }
}

/// `houle run` of `scene` to 0.02 s on one thread, into `out`.
fn run_to_0_02(out: impl AsRef<Path>, scene: impl AsRef<Path>) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_houle"))
        .args([
            "run",
            "--quiet",
            "--threads",
            "1",
            "--end-time",
            "0.02",
            "--out",
        ])
        .arg(out.as_ref())
        .arg(scene.as_ref())
        .output()
        .unwrap()
}

/// The runner prints each guardrail and writes it to DIR/warnings.txt, the density one
/// too, which appears while stepping; with strict it fails, naming it.
#[test]
fn the_runner_prints_and_records_each_guardrail() {
    let base = std::env::temp_dir().join(format!("houle_guardrails_{}", std::process::id()));
    for (path, text, needle) in scenes() {
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let out = base.join(&stem);
        let o = run_to_0_02(&out, &path);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{stem}: {stderr}");
        assert!(
            stderr.contains("houle: warning:") && stderr.contains(&needle),
            "{stem}: {stderr}"
        );
        let recorded = std::fs::read_to_string(out.join("warnings.txt")).unwrap();
        assert!(recorded.contains(&needle), "{stem}: {recorded}");
        assert_eq!(recorded.lines().count(), 1, "{stem}: {recorded}");

        let strict_path = base.join(format!("{stem}_strict.toml"));
        std::fs::write(&strict_path, strict(&text)).unwrap();
        let o = run_to_0_02(base.join(format!("{stem}_strict")), &strict_path);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{stem} strict: accepted");
        assert!(
            stderr.contains(&needle) && stderr.contains("numerics.strict = true"),
            "{stem} strict: {stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// The shipped scenes stay inside every guardrail that a scene alone decides.
#[test]
fn the_shipped_scenes_pass_the_guardrails() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let scene = houle::scene::Scene::from_file(&p).unwrap();
        let w = houle::guardrails::warnings(&scene);
        assert!(w.is_empty(), "{}: {w:?}", p.display());
        n += 1;
    }
    assert!(n >= 5);
}

/// The depth guardrail counts the water, not each box: two 0.1 m boxes stacked into 0.2 m
/// (10 particles at dx = 0.02) do not warn; one of them alone (5 particles) does.
#[test]
fn stacked_fluid_boxes_are_one_body_of_water() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/guardrails/depth.toml"
    ))
    .unwrap();
    let one = "[[fluid_box]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.1]\n";
    assert!(text.contains(one));
    let stacked = text.replace(
        one,
        &format!("{one}\n[[fluid_box]]\nmin = [0.0, 0.1]\nmax = [0.5, 0.2]\n"),
    );
    let scene = houle::scene::Scene::from_toml_str(&stacked).unwrap();
    let w = houle::guardrails::warnings(&scene);
    assert!(w.is_empty(), "{w:?}");
    let scene = houle::scene::Scene::from_toml_str(&text).unwrap();
    let w = houle::guardrails::warnings(&scene);
    assert!(
        w.len() == 1 && w[0].contains("particles across the water"),
        "{w:?}"
    );
}
