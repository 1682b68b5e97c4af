//! Active absorption at a regular piston paddle (`[wavemaker] absorption = true`).
//!
//! The wave coming back to the paddle (reflected by the far end or by an obstacle) is
//! separated from the paddle's own wave on three gauges in front of the paddle, by
//! Mansard & Funke (1980) on the paddle's frequency over the last period; the paddle then
//! adds the motion that radiates the opposite of that wave's reflection off a fixed piston.
//! This is the frequency-domain form of the absorbing wavemaker (the principle of
//! Schäffer & Klopman 2000, Coastal Engineering 40, 1–24: generate the target and cancel
//! the reflection of the incoming wave), for one frequency:
//!
//! - at the paddle's rest position x0, the returning wave is η_R = Re(A_R e^{iωt}); a fixed
//!   piston reflects it as Re(A_R e^{i(ωt − k(x − x0))});
//! - a piston moving at U = Re(V e^{iωt}) radiates Re(m1 V / ω e^{i(ωt − k(x − x0))}), m1 =
//!   H/S of Biésel (the far-field wave is in phase with the paddle's velocity);
//! - so V = −ω A_R / m1 cancels it.
//!
//! Unlike the elevation feedback at the paddle's face, the estimate of A_R does not contain
//! the paddle's own wave (the separation removes it): there is no loop around the paddle,
//! only the channel's round trip, and no tuning (a feedback with a gain of −1 around the
//! paddle's own wave diverged in this code: docs/VALIDATION.md, "Wave channel").
//!
//! The correction V relaxes towards its estimate over half a period, X = Re(V e^{iωt} / (iω))
//! (zero mean: the paddle cannot drift), |V| at most ω a (the correction's stroke at most
//! the paddle's own), and it starts once the paddle's wave has passed the last gauge.
//! The gauges: the first one depth beyond the paddle's reach (the evanescent modes have
//! decayed by e^{−π}), the others L/10 and L/4 further (Mansard & Funke's recommendation).

use crate::analysis::reflection;
use crate::analysis::waves;
use nalgebra::Complex;
use std::f64::consts::PI;

type C = Complex<f64>;

/// Samples per period.
const SAMPLES: usize = 20;

/// The absorber's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Absorber {
    omega: f64,
    k: f64,
    /// Biésel's H/S.
    m1: f64,
    /// The gauges' x from the paddle's rest position (m).
    pub x: [f64; 3],
    /// The largest |V| (m/s).
    limit: f64,
    /// The first sampling time (s).
    start: f64,
    /// The next sampling time (s).
    pub next: f64,
    t: Vec<f64>,
    eta: [Vec<f64>; 3],
    /// The correction's velocity amplitude and what it relaxes to.
    pub v: C,
    pub goal: C,
}

impl Absorber {
    /// The absorber of a regular paddle of amplitude `a` (m) at `omega` (rad/s) in water
    /// `depth` deep; `reach` (m): the paddle's largest excursion ahead of rest; `ramp` (s).
    pub fn new(omega: f64, a: f64, depth: f64, g: f64, reach: f64, ramp: f64) -> Absorber {
        let k = waves::wavenumber(omega, depth, g);
        let l = 2.0 * PI / k;
        let x1 = reach + a + depth;
        let x = [x1, x1 + 0.1 * l, x1 + 0.25 * l];
        let cg = waves::group_velocity(omega, depth, g);
        // sampled once the paddle's wave has passed the last gauge; estimated after a period
        let start = ramp + x[2] / cg;
        Absorber {
            omega,
            k,
            m1: waves::piston_height_over_stroke(k, depth),
            x,
            limit: omega * a,
            start,
            next: start,
            t: Vec::new(),
            eta: [Vec::new(), Vec::new(), Vec::new()],
            v: C::new(0.0, 0.0),
            goal: C::new(0.0, 0.0),
        }
    }

    fn period(&self) -> f64 {
        2.0 * PI / self.omega
    }

    /// The sampling interval (s).
    pub fn interval(&self) -> f64 {
        self.period() / SAMPLES as f64
    }

    /// The largest excursion the correction adds (m).
    pub fn reach(&self) -> f64 {
        self.limit / self.omega
    }

    /// Whether the step that ended at `t` is due a sample.
    pub fn due(&self, t: f64) -> bool {
        t >= self.next
    }

    /// Records the gauges' elevations at `t` and, once a period is recorded, re-estimates
    /// the returning wave and the correction that cancels it.
    pub fn record(&mut self, t: f64, eta: [f64; 3]) {
        self.t.push(t);
        for (e, v) in self.eta.iter_mut().zip(eta) {
            e.push(v);
        }
        if self.t.len() > SAMPLES {
            self.t.remove(0);
            for e in self.eta.iter_mut() {
                e.remove(0);
            }
        }
        let dt = self.interval();
        let k = ((t - self.start) / dt).floor() + 1.0;
        self.next = self.start + k * dt;
        if self.t.len() < SAMPLES {
            return;
        }
        let mut amp = [C::new(0.0, 0.0); 3];
        for (a, e) in amp.iter_mut().zip(&self.eta) {
            match reflection::harmonic(&self.t, e, self.omega) {
                Ok(c) => *a = c,
                Err(_) => return,
            }
        }
        let Ok(sep) = reflection::mansard_funke(amp, self.x, self.k) else {
            return;
        };
        let mut goal = -sep.reflected * (self.omega / self.m1);
        if !(goal.re.is_finite() && goal.im.is_finite()) {
            return;
        }
        if goal.norm() > self.limit {
            goal *= self.limit / goal.norm();
        }
        self.goal = goal;
    }

    /// After a step of `dt`: the correction relaxes towards its estimate over half a period.
    pub fn relax(&mut self, dt: f64) {
        let f = (2.0 * dt / self.period()).min(1.0);
        self.v += (self.goal - self.v) * f;
    }

    /// The correction's displacement and velocity at `t`.
    pub fn motion(&self, t: f64) -> (f64, f64) {
        let e = C::new(0.0, self.omega * t).exp();
        let u = (self.v * e).re;
        // X = Re(V e^{iωt} / (iω)); U includes the relaxation's dV/dt
        let x = (self.v * e * C::new(0.0, -1.0 / self.omega)).re;
        let dv = (self.goal - self.v) * (2.0 / self.period());
        let u = u + (dv * e * C::new(0.0, -1.0 / self.omega)).re;
        (x, u)
    }

    /// The words a checkpoint keeps: v, goal, next, n, then the n times and each gauge's
    /// n values.
    pub fn to_words(&self) -> Vec<f64> {
        let mut w = vec![self.v.re, self.v.im, self.goal.re, self.goal.im, self.next];
        w.push(self.t.len() as f64);
        w.extend(&self.t);
        for e in &self.eta {
            w.extend(e);
        }
        w
    }

    /// Restores `to_words`.
    pub fn restore(&mut self, w: &[f64]) -> Result<(), String> {
        if w.len() < 6 {
            return Err(format!(
                "an absorber's state of {} words (at least 6)",
                w.len()
            ));
        }
        let n = w[5];
        if !(n >= 0.0 && n.fract() == 0.0 && n <= SAMPLES as f64) || w.len() != 6 + 4 * n as usize {
            return Err(format!(
                "an absorber's state of {} words with {n} samples",
                w.len()
            ));
        }
        let n = n as usize;
        self.v = C::new(w[0], w[1]);
        self.goal = C::new(w[2], w[3]);
        self.next = w[4];
        self.t = w[6..6 + n].to_vec();
        for (g, e) in self.eta.iter_mut().enumerate() {
            *e = w[6 + n * (1 + g)..6 + n * (2 + g)].to_vec();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A paddle of 5 mm at 1.224 Hz in 0.2 m of water.
    fn absorber() -> Absorber {
        Absorber::new(2.0 * PI * 1.224, 0.005, 0.2, 9.81, 0.005, 1.634)
    }

    /// Feeds the gauges an incident and a returning wave; the estimate is the correction
    /// that cancels the returning wave's reflection.
    #[test]
    fn the_correction_cancels_the_returning_wave() {
        let mut a = absorber();
        let ai = C::new(0.006, 0.002);
        let ar = C::new(-0.001, 0.003);
        let mut t = a.next;
        for _ in 0..SAMPLES {
            let eta = a.x.map(|x| {
                let z = ai * C::new(0.0, -a.k * x).exp() + ar * C::new(0.0, a.k * x).exp();
                (z * C::new(0.0, a.omega * t).exp()).re + 0.2
            });
            a.record(t, eta);
            t = a.next + 1e-4;
        }
        let want = -ar * (a.omega / a.m1);
        assert!(
            (a.goal - want).norm() < 1e-9 * want.norm(),
            "{} {}",
            a.goal,
            want
        );
        // the paddle's radiated wave m1 V / ω at rest is then −A_R
        assert!((a.goal * (a.m1 / a.omega) + ar).norm() < 1e-12);
    }

    #[test]
    fn the_correction_is_bounded_and_zero_mean() {
        let mut a = absorber();
        // a returning wave ten times the paddle's own
        let ar = C::new(0.0, 10.0 * a.m1 * 0.005);
        let mut t = a.next;
        for _ in 0..SAMPLES {
            let eta =
                a.x.map(|x| (ar * C::new(0.0, a.k * x + a.omega * t).exp()).re);
            a.record(t, eta);
            t = a.next;
        }
        assert!(
            (a.goal.norm() - a.limit).abs() < 1e-12 * a.limit,
            "{}",
            a.goal
        );
        for _ in 0..100_000 {
            a.relax(1e-4);
        }
        assert!((a.v - a.goal).norm() < 1e-9 * a.limit);
        let n = 1000;
        let p = a.period();
        let mean: f64 = (0..n)
            .map(|i| a.motion(p * i as f64 / n as f64).0)
            .sum::<f64>()
            / n as f64;
        assert!(mean.abs() < 1e-12, "{mean}");
        let peak = (0..n)
            .map(|i| a.motion(p * i as f64 / n as f64).0.abs())
            .fold(0.0, f64::max);
        assert!(
            peak <= a.reach() * (1.0 + 1e-12) && (a.reach() - 0.005).abs() < 1e-15,
            "{peak}"
        );
    }

    #[test]
    fn a_checkpoint_restores_the_absorber() {
        let mut a = absorber();
        for i in 0..7 {
            let t = a.next;
            a.record(t, [i as f64, 2.0 * i as f64, 0.5]);
            a.relax(1e-3);
        }
        let mut b = absorber();
        b.restore(&a.to_words()).unwrap();
        assert_eq!(a, b);
        assert!(b.restore(&[0.0; 5]).is_err());
        assert!(b.restore(&[0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 1.0]).is_err());
    }
}
