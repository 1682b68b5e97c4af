//! The irregular sea's ingredients: the JONSWAP spectrum (Hasselmann et al. 1973), its
//! components on the paddle's frequency bins scaled to the significant height, and the
//! SplitMix64 generator (Steele, Lea & Flood 2014) that draws their phases, the same on
//! every machine.

/// SplitMix64: a 64-bit generator of integer operations only.
pub(super) struct SplitMix64(pub(super) u64);

impl SplitMix64 {
    pub(super) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1) with 53 random bits.
    pub(super) fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The JONSWAP shape (unnormalised) at f for peak fp and peak enhancement γ (Hasselmann
/// et al. 1973): f⁻⁵ exp(−5/4 (fp/f)⁴) γ^exp(−(f − fp)² / (2 σ² fp²)), σ = 0.07 below the
/// peak and 0.09 above.
pub fn jonswap_shape(f: f64, fp: f64, gamma: f64) -> f64 {
    let sigma = if f <= fp { 0.07 } else { 0.09 };
    let r = (-(f - fp).powi(2) / (2.0 * sigma * sigma * fp * fp)).exp();
    f.powi(-5) * (-1.25 * (fp / f).powi(4)).exp() * gamma.powf(r)
}

/// The components (frequency Hz, wave amplitude m) of a sea of significant height `hs`:
/// every 1/duration Hz over [lo, hi], scaled so that 4 sqrt(Σ A²/2) = hs.
pub fn jonswap_components(
    hs: f64,
    tp: f64,
    gamma: f64,
    duration: f64,
    lo: f64,
    hi: f64,
) -> Vec<(f64, f64)> {
    let df = 1.0 / duration;
    let first = (lo / df).ceil() as u64;
    let last = (hi / df).floor() as u64;
    let fp = 1.0 / tp;
    let shape: Vec<(f64, f64)> = (first.max(1)..=last)
        .map(|i| {
            let f = i as f64 * df;
            (f, jonswap_shape(f, fp, gamma))
        })
        .collect();
    let m0: f64 = shape.iter().map(|(_, s)| s * df).sum();
    let scale = (hs / 4.0).powi(2) / m0;
    shape
        .into_iter()
        .map(|(f, s)| (f, (2.0 * s * scale * df).sqrt()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_is_the_reference_sequence() {
        // the first output of Vigna's reference splitmix64.c from state 0
        let mut r = SplitMix64(0);
        assert_eq!(r.next(), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn jonswap_components_give_the_significant_height() {
        let c = jonswap_components(0.02, 0.8, 3.3, 60.0, 0.625, 3.125);
        let m0: f64 = c.iter().map(|(_, a)| a * a / 2.0).sum();
        assert!((4.0 * m0.sqrt() - 0.02).abs() < 1e-15);
        let peak = c
            .iter()
            .fold((0.0, 0.0), |b, &(f, a)| if a > b.1 { (f, a) } else { b });
        assert!((peak.0 - 1.25).abs() <= 1.0 / 60.0);
    }
}
