//! The linear standing wave in a closed rectangular basin (2D), for the study's analytic
//! case (tools/study.py, case `sw`): the basin [x0, x0 + L] of still depth d, its first
//! sloshing mode k = π/L, ω² = g k tanh(k d) (Lamb 1932, §257). Started at the instant the
//! surface is flat, η = a cos(k (x − x0)) sin(ω t), the pressure is hydrostatic and the
//! velocity is the mode's at its largest:
//! u = −a ω cosh(k y)/sinh(k d) sin(k (x − x0)), v = a ω sinh(k y)/sinh(k d) cos(k (x − x0)),
//! y measured from the bottom. Inviscid linear theory keeps the mode's amplitude forever;
//! a viscous fluid loses it at the rate 2 ν k² (Lamb §348), negligible for water.

/// The mode's angular frequency ω = sqrt(g k tanh(k d)), k = π / length.
pub fn omega(length: f64, depth: f64, g: f64) -> f64 {
    let k = std::f64::consts::PI / length;
    (g * k * (k * depth).tanh()).sqrt()
}

/// The mode's velocity field at its largest, at the 2D positions `x` (x0, y0, x1, y1, …)
/// relative to the basin's left bottom corner `origin`, in the same layout (what
/// `Simulation::set_velocities` takes).
pub fn mode_velocities(
    x: &[f64],
    origin: [f64; 2],
    length: f64,
    depth: f64,
    amplitude: f64,
    g: f64,
) -> Vec<f64> {
    let k = std::f64::consts::PI / length;
    let scale = amplitude * omega(length, depth, g) / (k * depth).sinh();
    x.chunks(2)
        .flat_map(|p| {
            let (s, y) = (k * (p[0] - origin[0]), k * (p[1] - origin[1]));
            [-scale * y.cosh() * s.sin(), scale * y.sinh() * s.cos()]
        })
        .collect()
}

/// The amplitude of the mode in the velocities `v`: the projection Σ v·m / Σ m·m on the
/// mode's field m at the same positions (1 at the start, cos ω t for the exact wave).
pub fn modal_amplitude(v: &[f64], mode: &[f64]) -> f64 {
    let (mut dot, mut norm) = (0.0, 0.0);
    for (a, b) in v.iter().zip(mode) {
        dot += a * b;
        norm += b * b;
    }
    if norm > 0.0 { dot / norm } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mode_is_divergence_free_and_meets_the_walls() {
        let (l, d, a, g) = (0.5, 0.5, 0.01, 9.81);
        let e = 1e-6;
        let at = |x: f64, y: f64| mode_velocities(&[x, y], [0.0, 0.0], l, d, a, g);
        for &(x, y) in &[(0.1, 0.2), (0.3, 0.45), (0.49, 0.01)] {
            let div =
                (at(x + e, y)[0] - at(x - e, y)[0] + at(x, y + e)[1] - at(x, y - e)[1]) / (2.0 * e);
            assert!(div.abs() < 1e-6, "{div}");
        }
        assert!(at(0.0, 0.3)[0].abs() < 1e-15 && at(l, 0.3)[0].abs() < 1e-15);
        assert!(at(0.2, 0.0)[1].abs() < 1e-15);
        // the surface rises at x0 at the rate a ω
        assert!((at(0.0, d)[1] - a * omega(l, d, g)).abs() < 1e-12);
    }

    #[test]
    fn the_projection_reads_the_mode_back() {
        let x = [0.1, 0.1, 0.2, 0.3, 0.4, 0.2];
        let m = mode_velocities(&x, [0.0, 0.0], 0.5, 0.5, 0.01, 9.81);
        let half: Vec<f64> = m.iter().map(|v| -0.5 * v).collect();
        assert!((modal_amplitude(&half, &m) + 0.5).abs() < 1e-15);
    }
}
