//! The time integrators: the seed's midpoint Runge–Kutta 2, classical RK4, the symplectic
//! predictor–corrector and Verlet, over the stages of the step pipeline (`Solver::eval`).

use super::Solver;

impl<const D: usize> Solver<D> {
    /// w = s + c * (v_eval, acc, drho), with v_eval = s.v (first stage).
    pub(super) fn stage_from_s(&mut self, c: f64) {
        let nb = self.nb.borrow();
        let (s, d) = (&self.s, nb.derivs());
        let w = &mut self.w;
        w.update(|i, x, v, r| {
            *x = s.x[i] + s.v[i] * c;
            *v = s.v[i] + d.acc(i) * c;
            *r = s.rho[i] + d.drho(i) * c;
        });
    }

    /// w = s + c * (w.v, acc, drho): derivatives evaluated at w, written in place.
    pub(super) fn stage_in_place(&mut self, c: f64) {
        let nb = self.nb.borrow();
        let (s, d) = (&self.s, nb.derivs());
        let w = &mut self.w;
        w.update(|i, x, v, r| {
            let ve = *v;
            *x = s.x[i] + ve * c;
            *v = s.v[i] + d.acc(i) * c;
            *r = s.rho[i] + d.drho(i) * c;
        });
    }

    /// The seed's scheme: midpoint Runge–Kutta of order 2.
    pub(super) fn rk2(&mut self, dt: f64) {
        self.stage_from_s(0.5 * dt);
        self.eval(true, self.time + 0.5 * dt);
        self.stage_in_place(dt);
        self.verlet_prev_valid = false;
    }

    /// Classical Runge–Kutta of order 4.
    pub(super) fn rk4(&mut self, dt: f64) {
        if self.accum.len() != self.s.len() {
            self.accum = self.s.clone();
        }
        // k1 at s
        {
            let nb = self.nb.borrow();
            let (s, d) = (&self.s, nb.derivs());
            let a = &mut self.accum;
            a.update(|i, x, v, r| {
                *x = s.v[i];
                *v = d.acc(i);
                *r = d.drho(i);
            });
        }
        self.stage_from_s(0.5 * dt);
        for (weight, c) in [(2.0, 0.5 * dt), (2.0, dt)] {
            self.eval(true, self.time + 0.5 * dt);
            {
                let nb = self.nb.borrow();
                let (w, d) = (&self.w, nb.derivs());
                let a = &mut self.accum;
                a.update(|i, x, v, r| {
                    *x += w.v[i] * weight;
                    *v += d.acc(i) * weight;
                    *r += d.drho(i) * weight;
                });
            }
            self.stage_in_place(c);
        }
        self.eval(true, self.time + dt);
        let c = dt / 6.0;
        let nb = self.nb.borrow();
        let (s, d, a) = (&self.s, nb.derivs(), &self.accum);
        let w = &mut self.w;
        w.update(|i, x, v, r| {
            let ve = *v;
            *x = s.x[i] + (a.x[i] + ve) * c;
            *v = s.v[i] + (a.v[i] + d.acc(i)) * c;
            *r = s.rho[i] + (a.rho[i] + d.drho(i)) * c;
        });
        self.verlet_prev_valid = false;
    }

    /// Symplectic predictor–corrector (position Verlet, as in Monaghan 2005 / DualSPHysics).
    pub(super) fn symplectic(&mut self, dt: f64) {
        self.stage_from_s(0.5 * dt);
        self.eval(true, self.time + 0.5 * dt);
        let nb = self.nb.borrow();
        let (s, d) = (&self.s, nb.derivs());
        let w = &mut self.w;
        w.update(|i, x, v, r| {
            let v1 = s.v[i] + d.acc(i) * dt;
            *x = s.x[i] + (v1 + s.v[i]) * (0.5 * dt);
            *v = v1;
            let eps = -d.drho(i) / *r * dt;
            *r = s.rho[i] * (2.0 - eps) / (2.0 + eps);
        });
        self.verlet_prev_valid = false;
    }

    /// Verlet (Verlet 1967, as used by DualSPHysics) with a corrective Euler step every
    /// `verlet_correction_interval` steps; one force evaluation per step. `w` holds the
    /// previous step's state.
    pub(super) fn verlet(&mut self, dt: f64) {
        let every = self.scene.numerics.verlet_correction_interval as u64;
        let euler = !self.verlet_prev_valid || (self.stats.steps + 1).is_multiple_of(every);
        let nb = self.nb.borrow();
        let (s, d) = (&self.s, nb.derivs());
        let w = &mut self.w;
        w.update(|i, x, v, r| {
            *x = s.x[i] + s.v[i] * dt + d.acc(i) * (0.5 * dt * dt);
            if euler {
                *v = s.v[i] + d.acc(i) * dt;
                *r = s.rho[i] + d.drho(i) * dt;
            } else {
                *v += d.acc(i) * (2.0 * dt);
                *r += d.drho(i) * (2.0 * dt);
            }
        });
        self.verlet_prev_valid = true;
    }
}
