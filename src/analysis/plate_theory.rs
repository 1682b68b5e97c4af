//! Linear potential theory of a rigid horizontal plate, thin or of a given thickness,
//! submerged in water of constant depth: the reflection and transmission coefficients of a
//! regular wave, by matched eigenfunction expansions (Patarapanich 1984, Proc. 19th ICCE;
//! Patarapanich & Cheong 1989, Coastal Eng. 13, 161–182): the reference of the
//! submerged-plate channel.
//!
//! Geometry: depth h, the plate of length B and thickness t (zero: a thin plate), its top
//! at z = −s (s, the submergence, is the depth of its top below the still surface), centred
//! at x = 0. Four regions: the open water x < −B/2 and x > B/2 (depth h), above the plate
//! (depth s, a free surface over a rigid bottom) and below it (depth d = h − s − t, rigid
//! above and below). A thick plate's end faces (−s − t < z < −s at x = ±B/2) are rigid
//! and vertical: the horizontal velocity matched there is zero. In each
//! the potential is a sum of the region's vertical eigenfunctions, the propagating one and
//! N evanescent ones (N = `modes`):
//! - open water: cosh k0(z + h) and cos k_n(z + h), ω²/g = k0 tanh k0 h = −k_n tan k_n h;
//! - above the plate: cosh μ0(z + s), cos μ_m(z + s), ω²/g = μ0 tanh μ0 s = −μ_m tan μ_m s;
//! - below it: cos(nπ(z + h)/d), n = 0 … N (the n = 0 mode linear in x).
//!
//! The plate is symmetric about x = 0, so the problem splits into a symmetric and an
//! antisymmetric one on x > 0 (∂φ/∂x = 0, resp. φ = 0, at x = 0 above and below the plate),
//! each with a wave coming in from +∞ and reflected with a coefficient R± of modulus one
//! (no energy passes x = 0). At x = B/2 the potential is matched by projection on the
//! inner regions' modes and the horizontal velocity by projection on the open water's, over
//! the whole depth (zero on a thick plate's end face): 3(N + 1) linear equations per
//! problem. The plate's coefficients are R = (R+ + R−)/2 and T = (R+ − R−)/2. The edge of
//! a thin plate is a square-root singularity of the velocity (a thick plate's corners are
//! singular too), so the coefficients converge algebraically in N.

use super::waves;
use nalgebra::{Complex, DMatrix, DVector};

type C = Complex<f64>;

/// A submerged thin horizontal plate in a regular wave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plate {
    /// Water depth h (m).
    pub depth: f64,
    /// Depth of the plate below the still surface s (m), 0 < s < h.
    pub submergence: f64,
    /// Length B (m).
    pub length: f64,
    /// Thickness t (m), 0 ≤ t < h − s: 0 is the thin plate.
    pub thickness: f64,
}

/// The complex coefficients of the plate at one frequency: the reflected and transmitted
/// wave amplitudes for an incident wave of amplitude one, and those of the two half
/// problems.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateWaves {
    pub reflection: C,
    pub transmission: C,
    /// R+ and R−, the reflection of the symmetric and the antisymmetric half problem.
    pub symmetric: C,
    pub antisymmetric: C,
    /// The vertical force on the plate, ∫ (p below − p above) dx per unit width (p below at
    /// the bottom face z = −s − t), over
    /// ρ g a (a: the incident wave's amplitude), m: F_z = Re(ρ g a heave e^{−iωt}) with
    /// the incident elevation Re(a e^{−iωt}) at the plate's upstream end.
    pub heave: C,
    /// Its moment about the plate's centre, ∫ x (p below − p above) dx over ρ g a, m²
    /// (positive when the downstream end is pushed up); the wave comes from −x. The top and
    /// bottom faces' pressure only: a thick plate's end faces are left out.
    pub pitch: C,
}

impl PlateWaves {
    /// |R|.
    pub fn reflection_coefficient(&self) -> f64 {
        self.reflection.norm()
    }

    /// |T|.
    pub fn transmission_coefficient(&self) -> f64 {
        self.transmission.norm()
    }
}

/// The propagating wavenumber and the first `n` evanescent ones of water `depth` deep at
/// K = ω²/g: k0 tanh k0 d = K, k_m tan k_m d = −K with k_m in ((m − ½)π/d, mπ/d).
fn wavenumbers(omega: f64, depth: f64, g: f64, n: usize) -> Vec<f64> {
    let k_inf = omega * omega / g;
    let mut ks = vec![waves::wavenumber(omega, depth, g)];
    for m in 1..=n {
        // f(k) = K cos kd + k sin kd changes sign over the bracket and has no poles
        let f = |k: f64| k_inf * (k * depth).cos() + k * (k * depth).sin();
        let pi = std::f64::consts::PI;
        let (mut a, mut b) = ((m as f64 - 0.5) * pi / depth, m as f64 * pi / depth);
        let fa = f(a);
        for _ in 0..200 {
            let c = 0.5 * (a + b);
            if c <= a || c >= b {
                break;
            }
            if (f(c) > 0.0) == (fa > 0.0) {
                a = c;
            } else {
                b = c;
            }
        }
        ks.push(0.5 * (a + b));
    }
    ks
}

/// ∫_a^b cos(γ z + δ) dz, written so that it stays accurate as γ → 0.
fn int_cos(gamma: C, delta: C, a: f64, b: f64) -> C {
    let u = gamma * (0.5 * (b - a));
    let sinc = if u.norm() < 1e-4 {
        C::new(1.0, 0.0) - u * u / 6.0
    } else {
        u.sin() / u
    };
    (gamma * (0.5 * (a + b)) + delta).cos() * sinc * (b - a)
}

/// ∫_a^b cos(α (z + c1)) cos(β (z + c2)) dz (α, β complex: cosh k z = cos(i k z)).
fn int_cos_cos(alpha: C, c1: f64, beta: C, c2: f64, a: f64, b: f64) -> C {
    0.5 * (int_cos(alpha - beta, alpha * c1 - beta * c2, a, b)
        + int_cos(alpha + beta, alpha * c1 + beta * c2, a, b))
}

/// The vertical modes of a region, each cos(α (z + c)).
struct Modes {
    alpha: Vec<C>,
    c: f64,
}

impl Plate {
    fn validate(&self, frequency: f64, g: f64, modes: usize) -> Result<(), String> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !ok(self.depth) {
            return Err(format!("depth = {}: must be a positive number", self.depth));
        }
        if !ok(self.submergence) || self.submergence >= self.depth {
            return Err(format!(
                "submergence = {}: must lie strictly between 0 and the depth {}",
                self.submergence, self.depth
            ));
        }
        let t = self.thickness;
        // the layer under the plate must keep a depth the modes below can resolve
        let gap = self.depth - self.submergence - t;
        if !(t.is_finite() && t >= 0.0 && gap > 1e-6 * self.depth) {
            return Err(format!(
                "thickness = {t}: must be at least 0 and leave water under the plate (less \
                 than depth − submergence = {})",
                self.depth - self.submergence
            ));
        }
        if !ok(self.length) {
            return Err(format!(
                "length = {}: must be a positive number",
                self.length
            ));
        }
        if !ok(frequency) {
            return Err(format!(
                "frequency = {frequency}: must be a positive number"
            ));
        }
        if !ok(g) {
            return Err(format!("gravity = {g}: must be a positive number"));
        }
        if modes == 0 {
            return Err("modes = 0: at least one evanescent mode is needed".into());
        }
        Ok(())
    }

    /// The plate's coefficients and loads at `frequency` (Hz) under gravity `g`, with
    /// `modes` evanescent modes per region (40 gives |R| to about 1e-3, see the tests).
    pub fn waves(&self, frequency: f64, g: f64, modes: usize) -> Result<PlateWaves, String> {
        self.validate(frequency, g, modes)?;
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let m = Matching::new(self, omega, g, modes);
        let (rs, fs) = m.half(true)?;
        let (ra, ma) = m.half(false)?;
        // p = iωρφ; an incident elevation a has the potential amplitude a g / (ω cosh k0 h)
        let to_load = C::new(0.0, 1.0) / (m.k[0] * self.depth).cosh();
        Ok(PlateWaves {
            reflection: 0.5 * (rs + ra),
            transmission: 0.5 * (rs - ra),
            symmetric: rs,
            antisymmetric: ra,
            // ∫ over the plate of (p below − p above): 2 ∫_0^b of the symmetric half's, / 2
            heave: to_load * fs,
            // the wave comes from −x here (the half problems' from +x: mirrored)
            pitch: -to_load * ma,
        })
    }
}

/// The matching of one frequency: the regions' wavenumbers, the projections of the open
/// water's modes on the inner ones and the norms.
struct Matching {
    n: usize,
    b: f64,
    k: Vec<f64>,
    mu: Vec<f64>,
    /// nπ / (h − s − t), below the plate
    lambda: Vec<f64>,
    /// ∫ Z_m Y_j over the layer above the plate, ∫ Z_m W_j below it (m: open water)
    p: DMatrix<C>,
    q: DMatrix<C>,
    n_out: Vec<C>,
    n_above: Vec<C>,
    n_below: Vec<C>,
}

impl Matching {
    fn new(plate: &Plate, omega: f64, g: f64, n: usize) -> Matching {
        let (h, s) = (plate.depth, plate.submergence);
        // the bottom face's height: the layer below the plate is −h < z < −sb
        let sb = s + plate.thickness;
        let i = C::new(0.0, 1.0);
        let re = |x: f64| C::new(x, 0.0);
        let k = wavenumbers(omega, h, g, n);
        let mu = wavenumbers(omega, s, g, n);
        let lambda: Vec<f64> = (0..=n)
            .map(|m| m as f64 * std::f64::consts::PI / (h - sb))
            .collect();
        let modes = |w: &[f64], c: f64, propagating: bool| Modes {
            alpha: (0..=n)
                .map(|m| {
                    if m == 0 && propagating {
                        i * w[0]
                    } else {
                        re(w[m])
                    }
                })
                .collect(),
            c,
        };
        let (outer, above, below) = (
            modes(&k, h, true),
            modes(&mu, s, true),
            modes(&lambda, h, false),
        );
        let norm = |m: &Modes, j: usize, a: f64, b: f64| {
            int_cos_cos(m.alpha[j], m.c, m.alpha[j], m.c, a, b)
        };
        Matching {
            n,
            b: 0.5 * plate.length,
            p: DMatrix::from_fn(n + 1, n + 1, |a, b| {
                int_cos_cos(outer.alpha[a], outer.c, above.alpha[b], above.c, -s, 0.0)
            }),
            q: DMatrix::from_fn(n + 1, n + 1, |a, b| {
                int_cos_cos(outer.alpha[a], outer.c, below.alpha[b], below.c, -h, -sb)
            }),
            n_out: (0..=n).map(|j| norm(&outer, j, -h, 0.0)).collect(),
            n_above: (0..=n).map(|j| norm(&above, j, -s, 0.0)).collect(),
            n_below: (0..=n).map(|j| norm(&below, j, -h, -sb)).collect(),
            k,
            mu,
            lambda,
        }
    }

    /// The inner modes' x-dependence X(x): X(b), X'(b) and, over 0 ≤ x ≤ b, ∫ X (symmetric)
    /// or ∫ x X (antisymmetric), above the plate (`above`) or below it; the hyperbolic
    /// ones normalised to 1 at b, so that large μ b cannot overflow.
    fn x_mode(&self, above: bool, m: usize, symmetric: bool) -> (f64, f64, f64) {
        let b = self.b;
        let w = if above { self.mu[m] } else { self.lambda[m] };
        match (m, above, symmetric) {
            (0, true, true) => ((w * b).cos(), -w * (w * b).sin(), (w * b).sin() / w),
            (0, true, false) => (
                (w * b).sin(),
                w * (w * b).cos(),
                ((w * b).sin() - w * b * (w * b).cos()) / (w * w),
            ),
            (0, false, true) => (1.0, 0.0, b),
            (0, false, false) => (b, 1.0, b * b * b / 3.0),
            (_, _, true) => (1.0, w * (w * b).tanh(), (w * b).tanh() / w),
            (_, _, false) => (
                1.0,
                w / (w * b).tanh(),
                b / (w * (w * b).tanh()) - 1.0 / (w * w),
            ),
        }
    }

    /// One half problem (a wave coming in from +∞, e^{−i k0 (x − b)} cosh k0 (z + h)):
    /// its reflection coefficient and the load on the plate's half, ∫_0^b of
    /// (φ below at z = −s − t − φ above at z = −s) (symmetric) or of x times it
    /// (antisymmetric).
    fn half(&self, symmetric: bool) -> Result<(C, C), String> {
        let n = self.n;
        let re = |x: f64| C::new(x, 0.0);
        let i = C::new(0.0, 1.0);
        let above: Vec<_> = (0..=n).map(|m| self.x_mode(true, m, symmetric)).collect();
        let below: Vec<_> = (0..=n).map(|m| self.x_mode(false, m, symmetric)).collect();
        // x' of each open-water mode at b: the outgoing wave e^{i k0 (x - b)}, the
        // decaying e^{-k_m (x - b)}; the incoming e^{-i k0 (x - b)} has -i k0
        let q_out = |m: usize| {
            if m == 0 {
                i * self.k[0]
            } else {
                re(-self.k[m])
            }
        };
        let size = 3 * (n + 1);
        let mut a = DMatrix::<C>::zeros(size, size);
        let mut rhs = DVector::<C>::zeros(size);
        let (ib, ic) = (n + 1, 2 * (n + 1));
        for j in 0..=n {
            // potential, projected on the mode j above the plate and below it
            for m in 0..=n {
                a[(j, m)] = self.p[(m, j)];
                a[(n + 1 + j, m)] = self.q[(m, j)];
            }
            a[(j, ib + j)] = -above[j].0 * self.n_above[j];
            a[(n + 1 + j, ic + j)] = -below[j].0 * self.n_below[j];
            rhs[j] = -self.p[(0, j)];
            rhs[n + 1 + j] = -self.q[(0, j)];
            // horizontal velocity, projected on the open water's mode j
            let r = 2 * (n + 1) + j;
            a[(r, j)] = q_out(j) * self.n_out[j];
            for m in 0..=n {
                a[(r, ib + m)] = -above[m].1 * self.p[(j, m)];
                a[(r, ic + m)] = -below[m].1 * self.q[(j, m)];
            }
            if j == 0 {
                rhs[r] = i * self.k[0] * self.n_out[0];
            }
        }
        let x = a
            .lu()
            .solve(&rhs)
            .ok_or("the matching system is singular (a resonance of the truncation)")?;
        // at z = −s the modes above are 1, at z = −s − t those below cos nπ = (−1)^n
        let mut load = C::new(0.0, 0.0);
        for m in 0..=n {
            let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
            load += x[ic + m] * (sign * below[m].2) - x[ib + m] * above[m].2;
        }
        Ok((x[0], load))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;
    /// The seed's plate (Cherfils et al. 2010): h = 0.2, top 0.05 below the surface, B = 0.25.
    const SEED: Plate = Plate {
        depth: 0.2,
        submergence: 0.05,
        length: 0.25,
        thickness: 0.0,
    };
    const SEED_FREQUENCIES: [f64; 6] = [0.814, 1.02, 1.224, 1.428, 1.633, 1.839];

    #[test]
    fn wavenumbers_solve_their_dispersion_relations() {
        let omega = 2.0 * std::f64::consts::PI * 1.224;
        let kk = omega * omega / G;
        for d in [0.2, 0.05, 0.15] {
            let k = wavenumbers(omega, d, G, 30);
            assert!((k[0] * (k[0] * d).tanh() - kk).abs() < 1e-10 * kk);
            for (m, &km) in k.iter().enumerate().skip(1) {
                assert!(
                    (km * (km * d).tan() + kk).abs() < 1e-8 * kk.max(km),
                    "{d} {m}"
                );
                let pi = std::f64::consts::PI;
                assert!(km > (m as f64 - 0.5) * pi / d && km < m as f64 * pi / d);
            }
        }
    }

    #[test]
    fn integrals_match_quadrature() {
        let i = C::new(0.0, 1.0);
        for (al, c1, be, c2, a, b) in [
            (i * 7.0, 0.2, C::new(3.0, 0.0), 0.05, -0.05, 0.0),
            (C::new(40.0, 0.0), 0.2, C::new(40.0, 0.0), 0.2, -0.2, 0.0),
            (C::new(40.0, 0.0), 0.2, C::new(0.0, 0.0), 0.2, -0.2, -0.05),
            (i * 7.0, 0.2, i * 7.0, 0.2, -0.2, 0.0),
        ] {
            let m = 20000;
            let dz = (b - a) / m as f64;
            let mut sum = C::new(0.0, 0.0);
            for j in 0..m {
                let z = a + (j as f64 + 0.5) * dz;
                sum += (al * (z + c1)).cos() * (be * (z + c2)).cos() * dz;
            }
            let got = int_cos_cos(al, c1, be, c2, a, b);
            assert!(
                (got - sum).norm() < 1e-7 * (1.0 + sum.norm()),
                "{got} vs {sum}"
            );
        }
    }

    #[test]
    fn energy_is_conserved() {
        for f in SEED_FREQUENCIES {
            for plate in [
                SEED,
                Plate {
                    submergence: 0.1,
                    ..SEED
                },
                Plate {
                    length: 0.8,
                    ..SEED
                },
                Plate {
                    thickness: 0.01,
                    ..SEED
                },
                Plate {
                    thickness: 0.05,
                    ..SEED
                },
            ] {
                let w = plate.waves(f, G, 40).unwrap();
                let e = w.reflection.norm_sqr() + w.transmission.norm_sqr();
                assert!((e - 1.0).abs() < 1e-8, "{plate:?} f = {f}: |R|²+|T|² = {e}");
                // each half problem reflects everything
                assert!((w.symmetric.norm() - 1.0).abs() < 1e-8);
                assert!((w.antisymmetric.norm() - 1.0).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn converges_in_the_number_of_modes() {
        let r = |n| SEED.waves(1.224, G, n).unwrap().reflection_coefficient();
        let fine = r(320);
        let errs: Vec<f64> = [10, 20, 40, 80]
            .iter()
            .map(|&n| (r(n) - fine).abs())
            .collect();
        println!("|R| = {fine:.6} (N = 320); errors N = 10, 20, 40, 80: {errs:?}");
        for w in errs.windows(2) {
            assert!(w[1] < w[0], "{errs:?}");
        }
        assert!(errs[2] < 2e-3, "{errs:?}");
    }

    /// The thickness enters continuously: a plate 1 µm thick reflects as the thin one, and
    /// a thick plate converges in N as the thin one does.
    #[test]
    fn a_thick_plate_tends_to_the_thin_one_and_converges() {
        for f in SEED_FREQUENCIES {
            let thin = SEED.waves(f, G, 80).unwrap();
            let t = Plate {
                thickness: 1e-6,
                ..SEED
            }
            .waves(f, G, 80)
            .unwrap();
            assert!((t.reflection - thin.reflection).norm() < 1e-4, "{f}");
            assert!(
                (t.heave - thin.heave).norm() < 1e-4 * thin.heave.norm(),
                "{f}"
            );
        }
        let thick = Plate {
            thickness: 0.05,
            ..SEED
        };
        let r = |n| thick.waves(1.224, G, n).unwrap().reflection_coefficient();
        let fine = r(320);
        let errs: Vec<f64> = [20, 40, 80].iter().map(|&n| (r(n) - fine).abs()).collect();
        println!("t = 0.05: |R| = {fine:.6} (N = 320); errors N = 20, 40, 80: {errs:?}");
        assert!(errs[0] > errs[2] && errs[2] < 2e-3, "{errs:?}");
    }

    /// A plate that almost reaches the bed is a submerged breakwater: in long waves
    /// (k h ≪ 1) a step of depth d1 over the length B between water of depth h, η and the
    /// flux continuous at its ends. With q = √(d1/h) (the ratio of the flux per unit
    /// elevation, √(g d)) and the phase k1 B over the step, k1 = ω/√(g d1):
    /// T = 1 / (cos k1B − i (q + 1/q)/2 sin k1B), |R| = (1/q − q)/2 |sin k1B| |T|
    /// (the transmission-line solution, e.g. Mei 1989, §4.2). The gap left under the
    /// plate, 1e-4 m, carries a flux of order gap/d1 of the step's.
    #[test]
    fn a_plate_on_the_bed_is_a_long_wave_step() {
        for (f, b) in [(0.05, 2.0), (0.1, 2.0), (0.025, 4.0)] {
            let step = Plate {
                thickness: 0.1499,
                length: b,
                ..SEED
            };
            let w = step.waves(f, G, 200).unwrap();
            let omega = 2.0 * std::f64::consts::PI * f;
            let (d1, h) = (SEED.submergence, SEED.depth);
            let (q, k1) = ((d1 / h).sqrt(), omega / (G * d1).sqrt());
            let (sn, cs) = ((k1 * b).sin(), (k1 * b).cos());
            let t = 1.0 / C::new(cs, -0.5 * (q + 1.0 / q) * sn).norm();
            let r = 0.5 * (1.0 / q - q) * sn.abs() * t;
            let kh = waves::wavenumber(omega, h, G) * h;
            println!(
                "f = {f}, B = {b}, kh = {kh:.3}: |R| {:.4} (long waves {r:.4}), |T| {:.4} ({t:.4})",
                w.reflection_coefficient(),
                w.transmission_coefficient()
            );
            // the long-wave solution's error is of order k h
            assert!((w.reflection_coefficient() - r).abs() < 0.3 * kh, "{f} {b}");
            assert!(
                (w.transmission_coefficient() - t).abs() < 0.3 * kh,
                "{f} {b}"
            );
        }
    }

    #[test]
    fn no_reflection_from_a_vanishing_plate_or_one_on_the_bed() {
        for f in SEED_FREQUENCIES {
            let short = Plate {
                length: 1e-4,
                ..SEED
            }
            .waves(f, G, 40)
            .unwrap();
            assert!(short.reflection_coefficient() < 1e-3, "{f}: {short:?}");
            assert!((short.transmission_coefficient() - 1.0).abs() < 1e-6);
            let low = Plate {
                submergence: 0.1999,
                ..SEED
            }
            .waves(f, G, 40)
            .unwrap();
            assert!(low.reflection_coefficient() < 5e-3, "{f}: {low:?}");
        }
    }

    /// A symmetry derived from the geometry: the transmitted wave of a plate is the same
    /// whether the wave comes from the left or from the right (the coefficients do not
    /// depend on the side), and R − T and R + T are the two half problems' reflections,
    /// each of modulus one, so the phases of R and T differ by ±π/2 (R T̄ + R̄ T = 0).
    #[test]
    fn reflection_and_transmission_are_in_quadrature() {
        for f in SEED_FREQUENCIES {
            let w = SEED.waves(f, G, 40).unwrap();
            let x = w.reflection * w.transmission.conj();
            assert!(x.re.abs() < 1e-8, "{f}: R T* = {x}");
        }
    }

    /// The inner modes' x-dependence: value, slope and integral against quadrature of the
    /// functions written out (cos, sin, cosh/cosh, sinh/sinh, 1, x).
    #[test]
    fn inner_x_modes_match_their_functions() {
        let omega = 2.0 * std::f64::consts::PI * 1.224;
        let m = Matching::new(&SEED, omega, G, 6);
        let b = m.b;
        for above in [true, false] {
            for sym in [true, false] {
                for j in 0..=6 {
                    let w = if above { m.mu[j] } else { m.lambda[j] };
                    let f = |x: f64| match (j, above, sym) {
                        (0, true, true) => (w * x).cos(),
                        (0, true, false) => (w * x).sin(),
                        (0, false, true) => 1.0,
                        (0, false, false) => x,
                        (_, _, true) => (w * x).cosh() / (w * b).cosh(),
                        (_, _, false) => (w * x).sinh() / (w * b).sinh(),
                    };
                    let (v, d, int) = m.x_mode(above, j, sym);
                    let e = 1e-6;
                    assert!((v - f(b)).abs() < 1e-12, "{above} {sym} {j}");
                    assert!((d - (f(b + e) - f(b - e)) / (2.0 * e)).abs() < 1e-5 * (1.0 + d.abs()));
                    let k = 20000;
                    let dx = b / k as f64;
                    let q: f64 = (0..k)
                        .map(|i| {
                            let x = (i as f64 + 0.5) * dx;
                            if sym { f(x) } else { x * f(x) }
                        })
                        .sum::<f64>()
                        * dx;
                    assert!((int - q).abs() < 1e-7, "{above} {sym} {j}: {int} vs {q}");
                }
            }
        }
    }

    #[test]
    fn plate_loads_converge_and_vanish_with_the_plate() {
        let load = |p: Plate, n| {
            let w = p.waves(1.224, G, n).unwrap();
            (w.heave, w.pitch)
        };
        let (hf, pf) = load(SEED, 320);
        let errs: Vec<f64> = [20, 40, 80]
            .iter()
            .map(|&n| {
                let (h, p) = load(SEED, n);
                ((h - hf).norm() / hf.norm()).max((p - pf).norm() / pf.norm())
            })
            .collect();
        println!("heave/(rho g a) = {hf:.5} m, pitch = {pf:.6} m² (N = 320); errors {errs:?}");
        assert!(
            errs[0] > errs[1] && errs[1] > errs[2] && errs[2] < 0.01,
            "{errs:?}"
        );
        // per unit length, the load of a short plate vanishes (the incident pressure is
        // continuous across a thin plate: only its disturbance loads it)
        let (hs, _) = load(
            Plate {
                length: 0.01,
                ..SEED
            },
            80,
        );
        assert!(hs.norm() / 0.01 < 0.1 * hf.norm() / 0.25, "{hs} vs {hf}");
    }

    #[test]
    fn bad_plates_are_refused() {
        let cases = [
            (
                Plate {
                    submergence: 0.2,
                    ..SEED
                },
                "submergence",
            ),
            (
                Plate {
                    submergence: -0.01,
                    ..SEED
                },
                "submergence",
            ),
            (
                Plate {
                    length: 0.0,
                    ..SEED
                },
                "length",
            ),
            (
                Plate {
                    depth: f64::NAN,
                    ..SEED
                },
                "depth",
            ),
            (
                Plate {
                    thickness: -0.01,
                    ..SEED
                },
                "thickness",
            ),
            (
                Plate {
                    thickness: 0.15,
                    ..SEED
                },
                "thickness",
            ),
            (
                Plate {
                    thickness: 0.2,
                    ..SEED
                },
                "thickness",
            ),
        ];
        for (p, key) in cases {
            let e = p.waves(1.224, G, 20).unwrap_err();
            assert!(e.contains(key), "{e}");
        }
        assert!(SEED.waves(0.0, G, 20).unwrap_err().contains("frequency"));
        assert!(SEED.waves(1.0, G, 0).unwrap_err().contains("modes"));
    }
}
