//! Wendland (1995) C2 kernel, support 2h: (1 - q/2)^4 (2q + 1).

pub const SUPPORT: f64 = 2.0;

pub fn sigma(dim: usize) -> f64 {
    let pi = std::f64::consts::PI;
    match dim {
        2 => 7.0 / (4.0 * pi),
        3 => 21.0 / (16.0 * pi),
        _ => unreachable!("dim is validated to 2 or 3"),
    }
}

pub fn shape(q: f64) -> f64 {
    if q < SUPPORT {
        let a = 1.0 - 0.5 * q;
        a * a * a * a * (2.0 * q + 1.0)
    } else {
        0.0
    }
}

pub fn dshape(q: f64) -> f64 {
    if q < SUPPORT {
        let a = 1.0 - 0.5 * q;
        -5.0 * q * a * a * a
    } else {
        0.0
    }
}
