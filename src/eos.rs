//! Tait's equation of state: p = B ((rho/rho0)^gamma - 1) + p_b, B = rho0 c0² / gamma, with
//! an optional background pressure p_b (`fluid.background_pressure`; 0 by default).

#[derive(Debug, Clone, Copy)]
pub struct Tait {
    pub rho0: f64,
    pub c0: f64,
    pub gamma: f64,
    /// B = rho0 c0² / gamma
    pub b: f64,
    /// background pressure p_b (Pa)
    pub p_b: f64,
    /// gamma == 7 exactly (the usual case): use powi
    seven: bool,
}

impl Tait {
    pub fn new(rho0: f64, c0: f64, gamma: f64) -> Tait {
        Tait {
            rho0,
            c0,
            gamma,
            b: rho0 * c0 * c0 / gamma,
            p_b: 0.0,
            seven: gamma == 7.0,
        }
    }

    /// The same law with a background pressure p_b (Pa).
    pub fn with_background(mut self, p_b: f64) -> Tait {
        self.p_b = p_b;
        self
    }

    /// Pressure (Pa) from density (kg/m³).
    #[inline(always)]
    pub fn pressure(&self, rho: f64) -> f64 {
        let r = rho / self.rho0;
        let rg = if self.seven {
            let r2 = r * r;
            let r4 = r2 * r2;
            r4 * r2 * r
        } else {
            r.powf(self.gamma)
        };
        self.b * (rg - 1.0) + self.p_b
    }

    /// Density from pressure (the inverse law).
    pub fn density(&self, p: f64) -> f64 {
        self.rho0 * (1.0 + (p - self.p_b) / self.b).powf(1.0 / self.gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        let t = Tait::new(1000.0, 34.3, 7.0);
        for &rho in &[950.0, 990.0, 1000.0, 1003.7, 1050.0] {
            let back = t.density(t.pressure(rho));
            assert!((back - rho).abs() < 1e-9 * rho, "{rho} -> {back}");
        }
        for &p in &[-1.0e4, 0.0, 5886.0, 2.0e5] {
            let back = t.pressure(t.density(p));
            assert!((back - p).abs() < 1e-6 * (1.0 + p.abs()), "{p} -> {back}");
        }
        assert_eq!(t.pressure(1000.0), 0.0);
        let g = Tait::new(1000.0, 20.0, 3.0);
        assert!((g.density(g.pressure(1010.0)) - 1010.0).abs() < 1e-9);
        let b = Tait::new(1000.0, 20.0, 7.0).with_background(1.0e4);
        assert_eq!(b.pressure(1000.0), 1.0e4);
        assert!((b.density(b.pressure(1010.0)) - 1010.0).abs() < 1e-9);
    }
}
