//! Helpers shared by the integration tests (`mod common;` in a test file).

use houle::Simulation;

/// The error message of a scene that `Simulation::from_toml_str` must refuse; panics,
/// printing the scene, when it is accepted.
pub fn refusal(text: &str) -> String {
    match Simulation::from_toml_str(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}
