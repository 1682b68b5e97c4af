//! `[numerics] preset = "draft" | "standard" | "fine"`: three points of the measured
//! speed-against-accuracy front (docs/STUDY.md, tools/study.py). A preset fills in the
//! numerical keys the scene does not give — dx = preset_length / (length over dx), the
//! kernel, h/dx, the integrator, the CFL number and fluid.sound_speed_factor — before the
//! scene is read, so that a key written in the scene overrides the preset's, and the scene
//! as run (DIR/scene.toml, a checkpoint) carries every value explicitly.

use crate::error::{HouleError, Result};
use serde::{Deserialize, Serialize};

/// The three presets.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    Draft,
    Standard,
    Fine,
}

/// What a preset sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PresetValues {
    /// preset_length / dx: particles across the length the scene names.
    pub length_over_dx: f64,
    pub kernel: &'static str,
    pub h_over_dx: f64,
    pub integrator: &'static str,
    pub cfl: f64,
    pub sound_speed_factor: f64,
}

impl Preset {
    /// The settings of this preset, chosen from the study's Pareto fronts (docs/STUDY.md,
    /// "Presets", gives each one's measured error and cost).
    pub fn values(self) -> PresetValues {
        match self {
            Preset::Draft => PresetValues {
                length_over_dx: 10.0,
                kernel: "wendland",
                h_over_dx: 1.5,
                integrator: "rk4",
                cfl: 1.0,
                sound_speed_factor: 10.0,
            },
            Preset::Standard => PresetValues {
                length_over_dx: 20.0,
                kernel: "wendland",
                h_over_dx: 1.5,
                integrator: "rk4",
                cfl: 1.0,
                sound_speed_factor: 10.0,
            },
            Preset::Fine => PresetValues {
                length_over_dx: 40.0,
                kernel: "gaussian",
                h_over_dx: 1.33,
                integrator: "rk4",
                cfl: 0.5,
                sound_speed_factor: 10.0,
            },
        }
    }
}

fn scene_err<T>(m: String) -> Result<T> {
    Err(HouleError::Scene(m))
}

/// The scene's table with its preset's keys filled in, or None when it names no preset
/// (the text is then read as it is, and its error messages keep their line numbers).
pub(super) fn expand(text: &str) -> Result<Option<toml::Table>> {
    let Ok(mut table) = text.parse::<toml::Table>() else {
        return Ok(None); // the syntax error is reported by the normal path
    };
    let Some(numerics) = table.get_mut("numerics").and_then(|v| v.as_table_mut()) else {
        return Ok(None);
    };
    let length = numerics.get("preset_length").cloned();
    let Some(name) = numerics.get("preset").cloned() else {
        return match length {
            Some(_) => scene_err(
                "numerics.preset_length: given without numerics.preset (\"draft\", \
                 \"standard\" or \"fine\")"
                    .into(),
            ),
            None => Ok(None),
        };
    };
    let preset: Preset = name.clone().try_into().map_err(|_| {
        HouleError::Scene(format!(
            "numerics.preset = {name}: must be \"draft\", \"standard\" or \"fine\""
        ))
    })?;
    let length = match length
        .as_ref()
        .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
    {
        Some(l) if l.is_finite() && l > 0.0 => l,
        Some(_) => {
            return scene_err(format!(
                "numerics.preset_length = {}: must be a length > 0 (m)",
                length.unwrap()
            ));
        }
        None => {
            return scene_err(
                "numerics.preset: needs numerics.preset_length, the length (m) that sets dx \
                 (e.g. the water depth)"
                    .into(),
            );
        }
    };
    let v = preset.values();
    let mut fill = |key: &str, value: toml::Value| {
        numerics.entry(key).or_insert(value);
    };
    fill("dx", (length / v.length_over_dx).into());
    fill("kernel", v.kernel.into());
    fill("h_over_dx", v.h_over_dx.into());
    fill("integrator", v.integrator.into());
    fill("cfl", v.cfl.into());
    if let Some(fluid) = table.get_mut("fluid").and_then(|v| v.as_table_mut())
        && !fluid.contains_key("sound_speed")
    {
        fluid
            .entry("sound_speed_factor")
            .or_insert(v.sound_speed_factor.into());
    }
    Ok(Some(table))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numerics(text: &str) -> toml::Table {
        let t = expand(text).unwrap().unwrap();
        t["numerics"].as_table().unwrap().clone()
    }

    #[test]
    fn a_preset_fills_only_what_the_scene_leaves_out() {
        let n =
            numerics("[numerics]\npreset = \"fine\"\npreset_length = 0.6\nkernel = \"wendland\"\n");
        let v = Preset::Fine.values();
        assert_eq!(n["dx"].as_float(), Some(0.6 / v.length_over_dx));
        assert_eq!(n["kernel"].as_str(), Some("wendland"));
        assert_eq!(n["cfl"].as_float(), Some(v.cfl));
    }

    #[test]
    fn a_preset_scene_reads_back_from_the_scene_as_run() {
        let text = "dim = 2\nend_time = 1.0\n[fluid]\ngravity = [0.0, -9.81]\n\
                    reference_depth = 0.5\n[numerics]\npreset = \"draft\"\n\
                    preset_length = 0.5\ncfl = 0.1\n[tank]\nmin = [0.0, 0.0]\n\
                    max = [1.0, 1.0]\nwalls = [\"bottom\"]\n[[fluid_box]]\n\
                    min = [0.0, 0.0]\nmax = [1.0, 0.5]\n";
        let scene = crate::Scene::from_toml_str(text).unwrap();
        let v = Preset::Draft.values();
        assert_eq!(scene.numerics.dx, 0.5 / v.length_over_dx);
        assert_eq!(scene.numerics.cfl, 0.1, "the scene's key wins");
        assert_eq!(scene.numerics.h_over_dx, v.h_over_dx);
        assert_eq!(scene.fluid.sound_speed_factor, v.sound_speed_factor);
        assert_eq!(scene.numerics.preset, Some(Preset::Draft));
        let again = crate::Scene::from_toml_str(&toml::to_string(&scene).unwrap()).unwrap();
        assert_eq!(again, scene);
    }

    #[test]
    fn a_scene_without_a_preset_is_read_as_written() {
        assert!(expand("[numerics]\ndx = 0.1\n").unwrap().is_none());
        assert!(expand("not toml [").unwrap().is_none());
    }

    #[test]
    fn bad_presets_name_the_key() {
        for (text, needle) in [
            (
                "[numerics]\npreset = \"fast\"\npreset_length = 1.0\n",
                "numerics.preset = \"fast\"",
            ),
            (
                "[numerics]\npreset = \"draft\"\n",
                "needs numerics.preset_length",
            ),
            (
                "[numerics]\npreset = \"draft\"\npreset_length = -1.0\n",
                "preset_length = -1",
            ),
            (
                "[numerics]\npreset_length = 1.0\n",
                "without numerics.preset",
            ),
        ] {
            let e = expand(text).unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        }
    }
}
