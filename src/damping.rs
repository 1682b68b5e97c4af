//! The absorbing zone at the end of a wave channel: over x_start → x_end the velocity is
//! relaxed towards zero after every step, u ← u · exp(−β ξ² dt) with ξ = (x − x_start) /
//! (x_end − x_start) clamped to [0, 1]: a coefficient that starts from 0 with a zero slope
//! at x_start, so the zone's entrance reflects little, and grows to β at x_end (a
//! relaxation zone in the manner of Israeli & Orszag 1981; the quadratic law is ours, its
//! one parameter is β, `damping.strength`). exp keeps every factor in (0, 1] for any β dt.

use crate::analysis::waves;
use crate::error::{HouleError, Result};
use crate::scene::Scene;
use crate::wavemaker::Wavemaker;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    pub x_start: f64,
    pub x_end: f64,
    /// β (1/s).
    pub strength: f64,
}

impl Damping {
    /// The zone of `scene`, if it has one; the default x_start is one wavelength (of the
    /// regular wave, or of the sea's peak) before x_end.
    pub fn from_scene(scene: &Scene, wavemaker: Option<&Wavemaker>) -> Result<Option<Damping>> {
        let Some(spec) = &scene.damping else {
            return Ok(None);
        };
        let x_end = spec.x_end.unwrap_or(scene.tank.max[0]);
        let x_start = match spec.x_start {
            Some(x) => x,
            None => {
                let Some((_, f)) = wavemaker.and_then(|w| w.target) else {
                    return Err(HouleError::Scene(
                        "damping.x_start: needed (the default, one wavelength before x_end, \
                         needs a regular or irregular wavemaker)"
                            .into(),
                    ));
                };
                let w = wavemaker.expect("has a target");
                let g = scene.gravity_norm();
                let l = waves::wavelength(f, w.depth, g);
                let x = x_end - l;
                if x < w.rest {
                    return Err(HouleError::Scene(format!(
                        "damping: the default zone, one wavelength ({l:.4} m) before x_end = \
                         {x_end}, starts at x = {x:.4}, behind the wavemaker (x = {}); set \
                         damping.x_start",
                        w.rest
                    )));
                }
                x
            }
        };
        if x_start == x_end {
            return Err(HouleError::Scene(format!(
                "damping.x_start = damping.x_end = {x_end}: the zone needs a length"
            )));
        }
        Ok(Some(Damping {
            x_start,
            x_end,
            strength: spec.strength,
        }))
    }

    /// The factor applied to the velocity of a particle at x over a step dt.
    #[inline]
    pub fn factor(&self, x: f64, dt: f64) -> f64 {
        let xi = (x - self.x_start) / (self.x_end - self.x_start);
        if xi <= 0.0 {
            1.0
        } else {
            let xi = xi.min(1.0);
            (-self.strength * xi * xi * dt).exp()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factor_grows_smoothly_from_one() {
        let d = Damping {
            x_start: 4.0,
            x_end: 5.0,
            strength: 10.0,
        };
        assert_eq!(d.factor(3.9, 1e-3), 1.0);
        assert_eq!(d.factor(4.0, 1e-3), 1.0);
        assert!((d.factor(4.5, 1e-3) - (-10.0f64 * 0.25 * 1e-3).exp()).abs() < 1e-16);
        assert_eq!(d.factor(5.0, 1e-3), d.factor(6.0, 1e-3));
        // a zone damping towards the left
        let l = Damping {
            x_start: 1.0,
            x_end: 0.0,
            strength: 10.0,
        };
        assert_eq!(l.factor(1.5, 1e-3), 1.0);
        assert!(l.factor(0.2, 1e-3) < l.factor(0.8, 1e-3));
    }
}
