//! `houle plot` (issue 11): a probes.csv drawn into a PNG of the size asked for, bad columns
//! and bad files refused naming them, and the runner's `[output] plot = true`. Needs a
//! TrueType font (scripts/test.sh installs Debian's fonts-dejavu-core).

#[path = "common/cli.rs"]
mod cli;

use std::path::Path;

/// `houle ARGS...`: whether it succeeded, and its stderr.
fn houle(args: &[&str]) -> (bool, String) {
    let run = cli::houle(args);
    (run.ok(), run.stderr)
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&b[12..16], b"IHDR");
    let be = |o: usize| u32::from_be_bytes(b[o..o + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn houle_plot_draws_a_png_and_names_bad_input() {
    let dir = std::env::temp_dir().join(format!("houle_plot_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("probes.csv");
    let mut text = String::from("time,a,b\n");
    for i in 0..200 {
        let t = i as f64 * 0.01;
        text.push_str(&format!("{t},{},{}\n", (7.0 * t).sin(), 0.5 * t));
    }
    std::fs::write(&csv, &text).unwrap();
    let png = dir.join("p.png");
    let (ok, err) = houle(&[
        "plot",
        csv.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
        "--width",
        "640",
        "--height",
        "400",
    ]);
    assert!(ok, "{err}");
    assert_eq!(png_size(&png), (640, 400));
    let (ok, err) = houle(&[
        "plot",
        csv.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
        "--columns",
        "a,zz",
    ]);
    assert!(!ok && err.contains("no column `zz`"), "{err}");
    std::fs::write(dir.join("bad.csv"), "time,a\n0,1\n0.1,x\n").unwrap();
    let (ok, err) = houle(&[
        "plot",
        dir.join("bad.csv").to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("line 3"), "{err}");
    let (ok, err) = houle(&[
        "plot",
        csv.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
        "--width",
        "10",
    ]);
    assert!(!ok && err.contains("--width"), "{err}");

    // the runner draws DIR/probes.png when the scene asks for it
    let scene = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/wave_channel_regular.toml"
    ))
    .unwrap()
    .replace(
        "probe_interval = 0.01",
        "probe_interval = 0.01\nplot = true",
    );
    let sp = dir.join("s.toml");
    std::fs::write(&sp, scene).unwrap();
    let out = dir.join("run");
    let (ok, err) = houle(&[
        "run",
        sp.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--end-time",
        "0.1",
        "--quiet",
    ]);
    assert!(ok, "{err}");
    assert_eq!(png_size(&out.join("probes.png")), (1200, 700));
    std::fs::remove_dir_all(&dir).ok();
}

/// `houle plot-field` (issue 14): a snapshot of the still tank with its plate, coloured by
/// the vorticity, drawn with the plate of DIR/plates.vtp; the same through a .pvtp over the
/// piece; bad fields, windows and plate files refused naming them.
#[test]
fn houle_plot_field_draws_a_snapshot_and_names_bad_input() {
    let dir = std::env::temp_dir().join(format!("houle_plotfield_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/plate_still_tank.toml"
    ))
    .unwrap()
    .replace(
        "probe_interval = 0.05",
        "probe_interval = 0.05\nvtk_interval = 0.05\nfields = [\"vorticity\", \"velocity\"]",
    );
    let sp = dir.join("s.toml");
    std::fs::write(&sp, scene).unwrap();
    let out = dir.join("run");
    let (ok, err) = houle(&[
        "run",
        sp.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--end-time",
        "0.05",
        "--quiet",
    ]);
    assert!(ok, "{err}");
    let snap = out.join("particles_000001.vtp");
    let png = dir.join("w.png");
    let plot = |snap: &Path, field: &str, extra: &[&str]| {
        let mut args = vec![
            "plot-field",
            snap.to_str().unwrap(),
            "--field",
            field,
            "--out",
            png.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let run = cli::houle(&args);
        (run.ok(), run.stdout, run.stderr)
    };
    let (ok, said, err) = plot(&snap, "vorticity", &["--width", "900"]);
    assert!(ok, "{err}");
    assert!(said.contains("1575 particles"), "{said}");
    // 0.8 m by 0.2 m of particles: the height follows the aspect
    let (w, h) = png_size(&png);
    assert_eq!(w, 900);
    assert!(h > 250 && h < 400, "{h}");
    let (ok, said, err) = plot(&snap, "velocity", &["--window", "0.2,0.6,0.05,0.2"]);
    assert!(ok && said.contains("velocity"), "{err}");
    // a range and a window that start below zero
    let (ok, said, err) = plot(
        &snap,
        "vorticity",
        &["--range", "-6,6", "--window", "-0.1,0.6,0,0.2"],
    );
    assert!(ok && said.contains("from -6"), "{said} {err}");
    // a .pvtp over the piece reads the same particles
    let pvtp = out.join("one.pvtp");
    std::fs::write(
        &pvtp,
        "<VTKFile type=\"PPolyData\">\n<Piece Source=\"particles_000001.vtp\"/>\n</VTKFile>\n",
    )
    .unwrap();
    let (ok, said, err) = plot(&pvtp, "vorticity", &[]);
    assert!(ok && said.contains("1575 particles"), "{said} {err}");
    let (ok, _, err) = plot(&snap, "density", &[]);
    assert!(
        !ok && err.contains("--field density") && err.contains("vorticity"),
        "{err}"
    );
    let (ok, _, err) = plot(&snap, "vorticity", &["--window", "0.6,0.2,0,1"]);
    assert!(!ok && err.contains("--window"), "{err}");
    let (ok, _, err) = plot(&snap, "vorticity", &["--range", "1"]);
    assert!(!ok && err.contains("--range"), "{err}");
    std::fs::write(out.join("plates.vtp"), "not a vtp").unwrap();
    let (ok, _, err) = plot(&snap, "vorticity", &[]);
    assert!(!ok && err.contains("plates.vtp"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
