//! Cubic B-spline kernel of Monaghan & Lattanzio (1985), support 2h.

pub const SUPPORT: f64 = 2.0;

pub fn sigma(dim: usize) -> f64 {
    let pi = std::f64::consts::PI;
    match dim {
        2 => 10.0 / (7.0 * pi),
        3 => 1.0 / pi,
        _ => unreachable!("dim is validated to 2 or 3"),
    }
}

pub fn shape(q: f64) -> f64 {
    if q < 1.0 {
        1.0 - 1.5 * q * q + 0.75 * q * q * q
    } else if q < 2.0 {
        let a = 2.0 - q;
        0.25 * a * a * a
    } else {
        0.0
    }
}

pub fn dshape(q: f64) -> f64 {
    if q < 1.0 {
        -3.0 * q + 2.25 * q * q
    } else if q < 2.0 {
        let a = 2.0 - q;
        -0.75 * a * a
    } else {
        0.0
    }
}
