//! DIR/analysis.json: the scene's in-run analyses at the end of `houle run`.

use houle::Simulation;
use std::path::Path;

/// A JSON string literal.
fn quote(s: &str) -> String {
    let mut q = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => q.push_str("\\\""),
            '\\' => q.push_str("\\\\"),
            c if (c as u32) < 0x20 => q.push_str(&format!("\\u{:04x}", c as u32)),
            c => q.push(c),
        }
    }
    q.push('"');
    q
}

/// Writes DIR/analysis.json: one object per analysis, by name, with its result
/// (reflection_coefficient, incident_height, reflected_height, samples) or its error; a
/// failed analysis is reported there and on stderr, it does not fail the run.
pub fn write(sim: &Simulation, dir: &Path) -> Result<(), String> {
    let analyses = &sim.scene().analysis;
    if analyses.is_empty() {
        return Ok(());
    }
    let mut entries = Vec::new();
    for a in analyses {
        let body = match sim.reflection(&a.name) {
            Ok(r) => {
                let s = r.separation;
                format!(
                    "{{\"kind\": \"reflection\", \"method\": \"{}\", \"frequency\": {}, \
                     \"window\": [{}, {}], \"samples\": {}, \"reflection_coefficient\": {}, \
                     \"incident_height\": {}, \"reflected_height\": {}}}",
                    a.method.as_str(),
                    a.frequency,
                    a.window[0],
                    a.window[1],
                    r.samples,
                    s.reflection_coefficient(),
                    s.incident_height(),
                    s.reflected_height()
                )
            }
            Err(e) => {
                eprintln!("houle: analysis {:?}: {e}", a.name);
                format!(
                    "{{\"kind\": \"reflection\", \"error\": {}}}",
                    quote(&e.to_string())
                )
            }
        };
        entries.push(format!("  {}: {body}", quote(&a.name)));
    }
    let text = format!("{{\n{}\n}}\n", entries.join(",\n"));
    let path = dir.join("analysis.json");
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
