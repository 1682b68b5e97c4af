//! `houle plate-theory`: the linear reflection and transmission of a submerged plate on
//! the command line, as the library computes them, and its refusals.

#[path = "common/cli.rs"]
mod cli;

use cli::{houle, json_number};
use houle::analysis::plate_theory::Plate;

#[test]
fn plate_theory_prints_the_library_values() {
    let seed = [
        "plate-theory",
        "--depth",
        "0.2",
        "--submergence",
        "0.05",
        "--length",
        "0.25",
        "--frequency",
        "1.224",
    ];
    let run = houle(&[&seed[..], &["--json"]].concat());
    assert!(run.ok(), "{}", run.stderr);
    let out = run.stdout;
    let w = Plate {
        depth: 0.2,
        submergence: 0.05,
        length: 0.25,
        thickness: 0.0,
    }
    .waves(1.224, 9.81, 80)
    .unwrap();
    let (r, t) = (
        json_number(&out, "reflection_coefficient"),
        json_number(&out, "transmission_coefficient"),
    );
    assert_eq!(r, w.reflection_coefficient());
    assert_eq!(t, w.transmission_coefficient());
    assert!((r * r + t * t - 1.0).abs() < 1e-8);
    let run = houle(&seed);
    assert!(run.ok(), "{}", run.stderr);
    let out = run.stdout;
    assert!(out.contains("reflection coefficient 0.74"), "{out}");

    // refusals name the argument and the value
    for (args, want) in [
        (vec!["--submergence", "0.3"], "--submergence = 0.3"),
        (vec!["--length", "-1"], "--length"),
        (vec!["--modes", "0"], "--modes"),
        (vec!["--frequency", "nan"], "--frequency"),
        (vec!["--thickness", "0.2"], "--thickness = 0.2"),
        (vec!["--thickness", "-0.01"], "--thickness"),
    ] {
        let mut a: Vec<&str> = seed.to_vec();
        let k = a.iter().position(|x| *x == args[0]);
        match k {
            Some(k) => a[k + 1] = args[1],
            None => a.extend_from_slice(&args),
        }
        let run = houle(&a);
        assert!(!run.ok(), "{a:?}");
        assert!(run.stderr.contains(want), "{a:?}: {}", run.stderr);
    }
}
