//! The committed C header and Fortran module stay in step with the Rust exports.
//!
//! - `include/houle.h` must equal what the pinned cbindgen generates from `src/capi/`
//!   (regenerate with `HOULE_BLESS=1 cargo test --test header`);
//! - its version macros must match Cargo.toml (the composite too);
//! - `include/houle.f90` must bind every C function and status of the header, and
//!   `tests/fortran/test_api.f90` must call every public procedure of the module.

use std::collections::BTreeSet;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    let p = root().join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

/// (major, minor, patch, full version string) from Cargo.toml's [package] table.
fn cargo_version() -> (u64, u64, u64, String) {
    let manifest: toml::Table = toml::from_str(&read("Cargo.toml")).expect("Cargo.toml parses");
    let v = manifest["package"]["version"]
        .as_str()
        .expect("package.version is a string")
        .to_string();
    let core = v.split(['-', '+']).next().unwrap();
    let n: Vec<u64> = core
        .split('.')
        .map(|x| x.parse().expect("numeric version component"))
        .collect();
    assert_eq!(n.len(), 3, "version {v} is not MAJOR.MINOR.PATCH");
    (n[0], n[1], n[2], v)
}

/// The composite version number: MAJOR * 10000 + MINOR * 100 + PATCH.
fn composite(major: u64, minor: u64, patch: u64) -> u64 {
    major * 10000 + minor * 100 + patch
}

/// The version macros, from Cargo.toml.
fn version_macros() -> String {
    let (major, minor, patch, full) = cargo_version();
    assert!(
        minor < 100 && patch < 100,
        "HOULE_VERSION_NUMBER = MAJOR*10000 + MINOR*100 + PATCH needs MINOR and PATCH < 100 \
         (version {full}): change the composite's formula in tests/header.rs and docs"
    );
    format!(
        "/* Version of this header (from Cargo.toml). Compare with houle_version() at run time. */
#define HOULE_VERSION_MAJOR {major}
#define HOULE_VERSION_MINOR {minor}
#define HOULE_VERSION_PATCH {patch}
/* MAJOR * 10000 + MINOR * 100 + PATCH, for #if comparisons. */
#define HOULE_VERSION_NUMBER {}
#define HOULE_VERSION_STRING \"{full}\"",
        composite(major, minor, patch)
    )
}

/// The header as the pinned cbindgen generates it from src/capi/.
fn generate() -> String {
    let mut config =
        cbindgen::Config::from_file(root().join("cbindgen.toml")).expect("cbindgen.toml parses");
    config.after_includes = Some(version_macros());
    // mod.rs only: cbindgen follows its `mod` declarations into the other files, in the
    // order they are declared (each file given as well would declare its functions twice)
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(root().join("src/capi/mod.rs"))
        .generate()
        .expect("cbindgen generates the header");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("the header is UTF-8")
}

#[test]
fn header_is_up_to_date() {
    let generated = generate();
    let path = root().join("include/houle.h");
    if std::env::var_os("HOULE_BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &generated).unwrap();
        eprintln!("wrote {}", path.display());
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != generated {
        let first = committed
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(committed.lines().count().min(generated.lines().count()));
        let show = |s: &str| -> String {
            s.lines()
                .skip(first.saturating_sub(2))
                .take(6)
                .collect::<Vec<_>>()
                .join("\n")
        };
        panic!(
            "include/houle.h differs from what cbindgen generates from src/capi/ \
             (first difference at line {}).\ncommitted:\n{}\ngenerated:\n{}\n\
             run `HOULE_BLESS=1 cargo test --test header` to regenerate it, then commit it",
            first + 1,
            show(&committed),
            show(&generated)
        );
    }
}

/// `#define NAME VALUE` lines of the committed header.
fn header_define(header: &str, name: &str) -> String {
    header
        .lines()
        .find_map(|l| {
            let mut w = l.split_whitespace();
            (w.next() == Some("#define") && w.next() == Some(name))
                .then(|| w.collect::<Vec<_>>().join(" "))
        })
        .unwrap_or_else(|| panic!("include/houle.h has no #define {name}"))
}

#[test]
fn version_macros_match_cargo_toml() {
    let header = read("include/houle.h");
    let (major, minor, patch, full) = cargo_version();
    let num = |name: &str| -> u64 {
        let v = header_define(&header, name);
        v.parse()
            .unwrap_or_else(|_| panic!("{name} = `{v}` is not a plain number"))
    };
    assert_eq!(num("HOULE_VERSION_MAJOR"), major, "HOULE_VERSION_MAJOR");
    assert_eq!(num("HOULE_VERSION_MINOR"), minor, "HOULE_VERSION_MINOR");
    assert_eq!(num("HOULE_VERSION_PATCH"), patch, "HOULE_VERSION_PATCH");
    // the composite is checked against the formula on the parts, not only regenerated
    assert_eq!(
        num("HOULE_VERSION_NUMBER"),
        major * 10000 + minor * 100 + patch,
        "HOULE_VERSION_NUMBER"
    );
    assert_eq!(
        header_define(&header, "HOULE_VERSION_STRING"),
        format!("\"{full}\""),
        "HOULE_VERSION_STRING"
    );
    assert_eq!(env!("CARGO_PKG_VERSION"), full);
}

/// Names of the functions the header declares (`... houle_x(`), once each.
fn header_functions(header: &str) -> BTreeSet<String> {
    header_declarations(header).into_iter().collect()
}

/// Names of the functions the header declares, in its order, as often as declared.
fn header_declarations(header: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in header.lines() {
        let t = line.trim_start();
        if t.starts_with('*') || t.starts_with("/*") || t.starts_with('#') {
            continue;
        }
        if let Some(open) = t.find('(') {
            let before = &t[..open];
            if let Some(name) = before.split([' ', '*']).next_back()
                && name.starts_with("houle_")
            {
                out.push(name.to_string());
            }
        }
    }
    out
}

#[test]
fn header_declares_each_function_once() {
    let header = read("include/houle.h");
    let names = header_declarations(&header);
    let mut seen = BTreeSet::new();
    let twice: Vec<&String> = names.iter().filter(|n| !seen.insert(*n)).collect();
    assert!(
        twice.is_empty(),
        "include/houle.h declares {twice:?} more than once"
    );
    assert!(names.len() >= 40, "{} functions: {names:?}", names.len());
}

/// `NAME = VALUE` pairs of the header's houle_status enum.
fn header_statuses(header: &str) -> BTreeSet<(String, i64)> {
    header
        .lines()
        .filter_map(|l| {
            let t = l.trim().trim_end_matches(',');
            let (name, value) = t.split_once(" = ")?;
            if !name.starts_with("HOULE_") {
                return None;
            }
            Some((name.to_string(), value.parse().ok()?))
        })
        .collect()
}

/// Lines of Fortran source without comments, lower-cased.
fn fortran_lines(src: &str) -> Vec<String> {
    src.lines()
        .map(|l| l.split('!').next().unwrap().trim().to_lowercase())
        .collect()
}

#[test]
fn fortran_module_binds_every_c_function_and_status() {
    let header = read("include/houle.h");
    let f90 = read("include/houle.f90");
    let c_functions = header_functions(&header);
    assert!(
        c_functions.len() >= 20,
        "found only {c_functions:?} in the header"
    );
    let mut bound = BTreeSet::new();
    for l in f90.lines() {
        let low = l.to_lowercase();
        if let Some(i) = low.find("bind(c, name=\"") {
            let rest = &l[i + "bind(c, name=\"".len()..];
            let name = &rest[..rest.find('"').unwrap()];
            if name.starts_with("houle_") {
                bound.insert(name.to_string());
            }
        }
    }
    let missing: Vec<_> = c_functions.difference(&bound).collect();
    let extra: Vec<_> = bound.difference(&c_functions).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "include/houle.f90 is out of step with include/houle.h: not bound in Fortran: \
         {missing:?}; bound but not in the header: {extra:?}"
    );

    let statuses = header_statuses(&header);
    assert!(statuses.len() >= 10, "found only {statuses:?}");
    let mut f_statuses = BTreeSet::new();
    for l in fortran_lines(&f90) {
        if let Some(rest) = l.strip_prefix("enumerator ::") {
            for item in rest.split(',') {
                let (n, v) = item.split_once('=').expect("enumerator NAME = VALUE");
                f_statuses.insert((n.trim().to_uppercase(), v.trim().parse::<i64>().unwrap()));
            }
        }
    }
    assert_eq!(
        statuses, f_statuses,
        "the Fortran enumerators differ from the header's houle_status"
    );
}

/// Public names of module houle (from its `public ::` statements).
fn fortran_public(f90: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let lines = fortran_lines(f90);
    let mut i = 0;
    while i < lines.len() {
        if let Some(rest) = lines[i].strip_prefix("public ::") {
            let mut text = rest.to_string();
            while text.trim_end().ends_with('&') {
                text = text.trim_end().trim_end_matches('&').to_string();
                i += 1;
                text.push_str(lines[i].trim_start_matches('&'));
            }
            out.extend(
                text.split(',')
                    .map(|s| s.trim().to_string())
                    .filter(|s| !s.is_empty()),
            );
        }
        i += 1;
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Whether `src` uses `name` as a whole word followed by `(`.
fn calls(src: &str, name: &str) -> bool {
    src.match_indices(name).any(|(i, _)| {
        let before = src[..i].chars().next_back().is_none_or(|c| !is_ident(c));
        let after = src[i + name.len()..].trim_start();
        before && after.starts_with('(')
    })
}

#[test]
fn fortran_test_calls_every_public_procedure() {
    let f90 = read("include/houle.f90");
    let test: String = fortran_lines(&read("tests/fortran/test_api.f90")).join("\n");
    let public = fortran_public(&f90);
    let procedures: Vec<_> = public
        .iter()
        .filter(|n| !n.starts_with("houle_ok") && !n.starts_with("houle_err_"))
        .collect();
    assert!(procedures.len() >= 20, "found only {procedures:?}");
    let untested: Vec<_> = procedures.iter().filter(|n| !calls(&test, n)).collect();
    assert!(
        untested.is_empty(),
        "tests/fortran/test_api.f90 never calls {untested:?}"
    );
}

#[test]
fn header_parsers_work() {
    let h = "int32_t houle_a(const houle_sim *sim,\n  double *x);\nconst char *houle_b(void);\n  HOULE_OK = 0,\n  HOULE_ERR_X = 3,\n";
    assert_eq!(
        header_functions(h),
        ["houle_a", "houle_b"].map(String::from).into()
    );
    assert_eq!(
        header_statuses(h),
        [("HOULE_OK".to_string(), 0), ("HOULE_ERR_X".to_string(), 3)].into()
    );
    assert!(calls("call houle_time (sim, t)", "houle_time"));
    assert!(!calls("call houle_time_x(sim, t)", "houle_time"));
}

#[test]
fn every_function_is_documented_with_its_collectiveness() {
    let header = read("include/houle.h");
    let lines: Vec<&str> = header.lines().collect();
    let mut seen = 0;
    for (i, line) in lines.iter().enumerate() {
        let Some(name) = header_functions(line).into_iter().next() else {
            continue;
        };
        seen += 1;
        assert!(
            i > 0 && lines[i - 1].trim() == "*/",
            "{name} has no doc comment in include/houle.h"
        );
        let start = (0..i).rev().find(|&j| lines[j].trim() == "/**").unwrap();
        let doc = lines[start..i].join("\n").to_lowercase();
        assert!(
            doc.contains("collective"),
            "the doc of {name} does not say whether it is collective once MPI exists"
        );
    }
    assert!(seen >= 20);
}
