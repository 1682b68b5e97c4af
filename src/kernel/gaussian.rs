//! The seed's Gaussian kernel (Cherfils et al. 2010), truncated at q = r/h = 3 and shifted
//! so that it reaches zero there, normalised on its truncated support.

/// Support radius in units of h.
pub const SUPPORT: f64 = 3.0;

/// erf(3), for the 3D normalisation (std has no erf).
const ERF_3: f64 = 0.999_977_909_503_001_4;

/// Normalisation constant times h^dim.
pub fn sigma(dim: usize) -> f64 {
    let e9 = (-9.0f64).exp();
    let pi = std::f64::consts::PI;
    match dim {
        // ∫0^3 (e^{-q²} - e^{-9}) 2π q dq = π (1 - 10 e^{-9})
        2 => 1.0 / (pi * (1.0 - 10.0 * e9)),
        // ∫0^3 (e^{-q²} - e^{-9}) 4π q² dq = π^{3/2} erf(3) - 42 π e^{-9}
        3 => 1.0 / (pi.powf(1.5) * ERF_3 - 42.0 * pi * e9),
        _ => unreachable!("dim is validated to 2 or 3"),
    }
}

/// Shape function (without normalisation) at q.
pub fn shape(q: f64) -> f64 {
    if q < SUPPORT {
        (-q * q).exp() - (-9.0f64).exp()
    } else {
        0.0
    }
}

/// d shape / dq.
pub fn dshape(q: f64) -> f64 {
    if q < SUPPORT {
        -2.0 * q * (-q * q).exp()
    } else {
        0.0
    }
}
