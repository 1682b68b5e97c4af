//! `numerics.viscosity`: `"none"`, or a table of the viscous terms the scene uses,
//! `{ artificial = α }`, `{ laminar = ν }` or both.

use super::{check_finite, err};
use crate::error::Result;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};
use std::fmt;

/// The viscous terms (absent: off).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Viscosity {
    /// Monaghan (1992) artificial viscosity with coefficient α.
    pub artificial: Option<f64>,
    /// Laminar viscosity (Morris, Fox & Zhu 1997) of kinematic viscosity ν (m²/s).
    pub laminar: Option<f64>,
}

impl Viscosity {
    /// Inviscid.
    pub const NONE: Viscosity = Viscosity {
        artificial: None,
        laminar: None,
    };

    /// α, 0 when off.
    pub fn alpha(&self) -> f64 {
        self.artificial.unwrap_or(0.0)
    }

    /// ν (m²/s), 0 when off.
    pub fn nu(&self) -> f64 {
        self.laminar.unwrap_or(0.0)
    }

    pub(super) fn validate(&self) -> Result<()> {
        for (key, v) in [("artificial", self.artificial), ("laminar", self.laminar)] {
            if let Some(v) = v {
                check_finite(&format!("numerics.viscosity.{key}"), v)?;
                if v < 0.0 {
                    return err(format!("numerics.viscosity.{key} = {v}: must be >= 0"));
                }
            }
        }
        Ok(())
    }
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct Terms {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    artificial: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    laminar: Option<f64>,
}

impl Serialize for Viscosity {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        if *self == Viscosity::NONE {
            s.serialize_str("none")
        } else {
            Terms {
                artificial: self.artificial,
                laminar: self.laminar,
            }
            .serialize(s)
        }
    }
}

impl<'de> Deserialize<'de> for Viscosity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Viscosity;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"none\" or a table { artificial = α, laminar = ν } (either or both)")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> std::result::Result<Viscosity, E> {
                if s == "none" {
                    Ok(Viscosity::NONE)
                } else {
                    Err(E::custom(format!(
                        "viscosity = \"{s}\": expected \"none\" or a table {{ artificial = α, \
                         laminar = ν }} (either or both)"
                    )))
                }
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                m: A,
            ) -> std::result::Result<Viscosity, A::Error> {
                let t = Terms::deserialize(de::value::MapAccessDeserializer::new(m))?;
                if t.artificial.is_none() && t.laminar.is_none() {
                    return Err(de::Error::custom(
                        "viscosity = {}: name a term (artificial = α, laminar = ν) or write \
                         \"none\"",
                    ));
                }
                Ok(Viscosity {
                    artificial: t.artificial,
                    laminar: t.laminar,
                })
            }
        }
        d.deserialize_any(V)
    }
}
