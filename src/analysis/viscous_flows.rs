//! Exact solutions of the classical viscous test flows, for validation (Morris, Fox & Zhu
//! 1997, eqs. 21–22; Taylor & Green 1937).
//!
//! Channel flows between plates at y = 0 and y = L, started from rest at t = 0, of a fluid
//! of kinematic viscosity ν:
//! - Couette: the plate at y = L moves at U0 from t = 0;
//! - Poiseuille: a body force F along the plates drives the flow (no pressure gradient).

use std::f64::consts::PI;

/// Terms of the series: the n-th decays as exp(−n² π² ν t / L²), so at ν t / L² ≥ 1e-4 the
/// terms past 2000 are below 1e-170 of the first; the truncation error is far below the
/// round-off of any SPH comparison for t > 0.
const TERMS: usize = 2000;

/// Couette flow: u(y, t) = U0 y/L + Σ_{n≥1} 2 U0 (−1)^n / (nπ) sin(nπ y/L) e^{−n²π²νt/L²}.
pub fn couette(y: f64, t: f64, u0: f64, l: f64, nu: f64) -> f64 {
    let mut u = u0 * y / l;
    for n in 1..=TERMS {
        let nf = n as f64;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        let decay = (-nf * nf * PI * PI * nu * t / (l * l)).exp();
        if decay == 0.0 {
            break;
        }
        u += 2.0 * u0 * sign / (nf * PI) * (nf * PI * y / l).sin() * decay;
    }
    u
}

/// Poiseuille flow driven by a body force F:
/// u(y, t) = F/(2ν) y (L − y) − Σ_{n≥0} 4 F L² / (ν π³ (2n+1)³) sin((2n+1)π y/L)
/// e^{−(2n+1)²π²νt/L²}.
pub fn poiseuille(y: f64, t: f64, f: f64, l: f64, nu: f64) -> f64 {
    let mut u = f / (2.0 * nu) * y * (l - y);
    for n in 0..TERMS {
        let m = (2 * n + 1) as f64;
        let decay = (-m * m * PI * PI * nu * t / (l * l)).exp();
        if decay == 0.0 {
            break;
        }
        u -= 4.0 * f * l * l / (nu * PI.powi(3) * m.powi(3)) * (m * PI * y / l).sin() * decay;
    }
    u
}

/// The 2D Taylor–Green vortex in the periodic box [0, 1]² (wavenumber 2π, velocity scale
/// U): u = U sin(2πx) cos(2πy) e^{−8π²t/Re}, v = −U cos(2πx) sin(2πy) e^{−8π²t/Re}, with
/// Re = U · 1 / ν; returns (u, v).
pub fn taylor_green(x: f64, y: f64, t: f64, u: f64, re: f64) -> (f64, f64) {
    let decay = (-8.0 * PI * PI * t / re).exp();
    let k = 2.0 * PI;
    (
        u * (k * x).sin() * (k * y).cos() * decay,
        -u * (k * x).cos() * (k * y).sin() * decay,
    )
}

/// The vortex's velocities at time t at the 2D positions `x` (x0, y0, x1, y1, ...), in the
/// same layout (what `Simulation::set_velocities` takes).
pub fn taylor_green_field(x: &[f64], t: f64, u: f64, re: f64) -> Vec<f64> {
    x.chunks(2)
        .flat_map(|p| {
            let (a, b) = taylor_green(p[0], p[1], t, u, re);
            [a, b]
        })
        .collect()
}

/// The largest speed of the velocities `v` at positions `x` (layout of
/// `taylor_green_field`) and their L1 error Σ|u − u_exact| / Σ|u_exact| against the vortex
/// at time t.
pub fn taylor_green_error(x: &[f64], v: &[f64], t: f64, u: f64, re: f64) -> (f64, f64) {
    let (mut umax, mut err, mut norm) = (0.0f64, 0.0, 0.0);
    for (p, w) in x.chunks(2).zip(v.chunks(2)) {
        let (ue, ve) = taylor_green(p[0], p[1], t, u, re);
        umax = umax.max(w[0].hypot(w[1]));
        err += (w[0] - ue).abs() + (w[1] - ve).abs();
        norm += ue.abs() + ve.abs();
    }
    (umax, err / norm)
}

/// The lid-driven cavity at Re = 100 of Ghia, Ghia & Shin (1982, J. Comput. Phys. 48,
/// 387–411, Tables I and II): the extrema of u along the vertical centreline and of v along
/// the horizontal one, as (position, value): u_min at y, v_max and v_min at x.
pub const GHIA_RE100: [(f64, f64); 3] = [(0.4531, -0.21090), (0.2344, 0.17527), (0.8047, -0.24533)];

/// The same at Re = 1000 (Ghia et al. 1982, the sampled points nearest the extrema).
pub const GHIA_RE1000: [(f64, f64); 3] =
    [(0.1719, -0.38289), (0.1563, 0.37095), (0.9063, -0.51550)];

/// The extremum of samples f_k at positions s_k (the smallest with `min`, else the
/// largest), refined by the parabola through it and its two neighbours: (position, value).
pub fn extremum(s: &[f64], f: &[f64], min: bool) -> (f64, f64) {
    let sign = if min { 1.0 } else { -1.0 };
    let k = (0..f.len())
        .min_by(|&a, &b| (sign * f[a]).total_cmp(&(sign * f[b])))
        .expect("samples");
    if k == 0 || k + 1 == f.len() {
        return (s[k], f[k]);
    }
    let (fa, fb, fc) = (f[k - 1], f[k], f[k + 1]);
    let den = fa - 2.0 * fb + fc;
    if den == 0.0 {
        return (s[k], fb);
    }
    let d = 0.5 * (fa - fc) / den;
    (s[k] + d * (s[k + 1] - s[k]), fb - 0.25 * (fa - fc) * d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn couette_starts_at_rest_and_ends_linear() {
        let (u0, l, nu) = (2.5e-5, 1e-3, 1e-6);
        for k in 1..10 {
            let y = k as f64 * l / 10.0;
            // at t = 0+ the interior is still at rest (the series' partial sums converge
            // slowly there: compare at a tiny time)
            assert!(couette(y, 1e-6, u0, l, nu).abs() < 1e-3 * u0, "{y}");
            let steady = couette(y, 10.0, u0, l, nu);
            assert!((steady - u0 * y / l).abs() < 1e-12 * u0);
        }
        // the walls: 0 and U0 at every time
        for t in [1e-3, 0.05, 0.5] {
            assert!(couette(0.0, t, u0, l, nu).abs() < 1e-15);
            assert!((couette(l, t, u0, l, nu) - u0).abs() < 1e-9 * u0);
        }
    }

    #[test]
    fn poiseuille_starts_at_rest_and_ends_parabolic() {
        let (f, l, nu) = (2e-4, 1e-3, 1e-6);
        let umax = f * l * l / (8.0 * nu);
        for k in 1..10 {
            let y = k as f64 * l / 10.0;
            assert!(poiseuille(y, 0.0, f, l, nu).abs() < 1e-6 * umax, "{y}");
            let steady = poiseuille(y, 10.0, f, l, nu);
            assert!((steady - f / (2.0 * nu) * y * (l - y)).abs() < 1e-12 * umax);
        }
        assert!((poiseuille(l / 2.0, 10.0, f, l, nu) - umax).abs() < 1e-12 * umax);
        // the transient: the centre at νt/L² = 0.1 (first mode e^{-π² 0.1} = 0.373)
        let c = poiseuille(l / 2.0, 0.1, f, l, nu) / umax;
        let one_mode = 1.0 - 32.0 / PI.powi(3) * (-PI * PI * 0.1f64).exp();
        assert!((c - one_mode).abs() < 1e-3, "{c} vs {one_mode}");
    }

    #[test]
    fn extremum_of_a_sampled_parabola_is_exact() {
        let s: Vec<f64> = (0..11).map(|k| k as f64 * 0.1).collect();
        let f: Vec<f64> = s
            .iter()
            .map(|x| 2.0 * (x - 0.437) * (x - 0.437) - 0.3)
            .collect();
        let (x, v) = extremum(&s, &f, true);
        assert!(
            (x - 0.437).abs() < 1e-12 && (v + 0.3).abs() < 1e-12,
            "{x} {v}"
        );
        let g: Vec<f64> = f.iter().map(|v| -v).collect();
        let (x, v) = extremum(&s, &g, false);
        assert!(
            (x - 0.437).abs() < 1e-12 && (v - 0.3).abs() < 1e-12,
            "{x} {v}"
        );
    }

    #[test]
    fn taylor_green_decays_at_the_viscous_rate() {
        let (u, v) = taylor_green(0.25, 0.0, 2.0, 1.0, 100.0);
        assert!((u - (-16.0 * PI * PI / 100.0f64).exp()).abs() < 1e-15);
        assert!(v.abs() < 1e-15);
        // the tabulated u_max at t = 2 for Re = 100: 0.2062 U
        assert!((u - 0.2062).abs() < 1e-4, "{u}");
        // the exact field has no error, and its largest speed is the decayed U
        let x: Vec<f64> = (0..400)
            .flat_map(|k| [(k % 20) as f64 / 20.0, (k / 20) as f64 / 20.0])
            .collect();
        let v = taylor_green_field(&x, 2.0, 1.0, 100.0);
        let (umax, l1) = taylor_green_error(&x, &v, 2.0, 1.0, 100.0);
        assert!(l1 == 0.0 && (umax - u).abs() < 1e-12, "{umax} {l1}");
    }
}
