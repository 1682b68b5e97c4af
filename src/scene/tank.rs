//! The tank: its box, and what each face is.

use super::{Scene, check_vec, err};
use crate::error::Result;
use serde::{Deserialize, Serialize};

/// Names of the tank's faces. 2D: left/right (x), bottom/top (y). 3D: left/right (x),
/// front/back (y), bottom/top (z).
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Hash)]
#[serde(rename_all = "lowercase")]
pub enum WallName {
    Left,
    Right,
    Bottom,
    Top,
    Front,
    Back,
}

impl WallName {
    /// (axis, is_max_side) of this face in `dim` dimensions, or None when the face does not exist.
    pub fn axis_side(self, dim: usize) -> Option<(usize, bool)> {
        match (self, dim) {
            (WallName::Left, _) => Some((0, false)),
            (WallName::Right, _) => Some((0, true)),
            (WallName::Bottom, 2) => Some((1, false)),
            (WallName::Top, 2) => Some((1, true)),
            (WallName::Front, 3) => Some((1, false)),
            (WallName::Back, 3) => Some((1, true)),
            (WallName::Bottom, 3) => Some((2, false)),
            (WallName::Top, 3) => Some((2, true)),
            _ => None,
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            WallName::Left => "left",
            WallName::Right => "right",
            WallName::Bottom => "bottom",
            WallName::Top => "top",
            WallName::Front => "front",
            WallName::Back => "back",
        }
    }
}

/// The rectangular tank. Listed walls are slip walls (mirror ghosts); missing walls are open.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Tank {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    #[serde(default)]
    pub walls: Vec<WallName>,
}

impl Scene {
    /// The tank's box and faces.
    pub(super) fn validate_tank(&self) -> Result<()> {
        let d = self.dim;
        let t = &self.tank;
        check_vec("tank.min", &t.min, d)?;
        check_vec("tank.max", &t.max, d)?;
        for k in 0..d {
            if t.max[k] <= t.min[k] {
                return err(format!(
                    "tank.max[{k}] = {} must exceed tank.min[{k}] = {}",
                    t.max[k], t.min[k]
                ));
            }
        }
        for (k, w) in t.walls.iter().enumerate() {
            if w.axis_side(d).is_none() {
                return err(format!(
                    "tank.walls[{k}] = \"{}\": no such face in {d}D",
                    w.as_str()
                ));
            }
            if t.walls[..k].contains(w) {
                return err(format!(
                    "tank.walls[{k}] = \"{}\": listed twice",
                    w.as_str()
                ));
            }
        }
        Ok(())
    }
}
