//! The scene's probes evaluated on the current state (on several ranks, by the rank that
//! owns each probe's x, reduced by a maximum).

use super::Solver;
use crate::neighbors::Vect;
use crate::parallel::Halo;
use crate::probe;
use crate::scene::ProbeKind;
use crate::terms::Neighborhood;

impl<const D: usize> Solver<D> {
    /// Values of the scene's probe columns (Scene::probe_columns) at the current time.
    pub fn probe_values(&self) -> Vec<f64> {
        let needs_nb = self
            .scene
            .probe
            .iter()
            .any(|p| !matches!(p.kind, ProbeKind::Front | ProbeKind::Wavemaker));
        let with_force = self.columns.iter().any(|c| c.kind == ProbeKind::Force);
        self.collective(needs_nb, |nb, halo, owned| {
            let loads = if with_force {
                self.plate_force_columns(nb)
            } else {
                Vec::new()
            };
            self.columns
                .iter()
                .map(|c| {
                    let pt = Vect::<D>::from_fn(|k, _| c.point[k]);
                    if c.kind == ProbeKind::Force {
                        // the same value on every rank: the maximum keeps it
                        return c.plate.map_or(0.0, |k| loads[k][c.component]);
                    }
                    let global = matches!(c.kind, ProbeKind::Front | ProbeKind::Wavemaker);
                    if !global && !owned(pt[0]) {
                        return f64::NEG_INFINITY;
                    }
                    match c.kind {
                        ProbeKind::Pressure => probe::pressure(nb, &self.kernel, &pt),
                        ProbeKind::Force => unreachable!("answered above"),
                        ProbeKind::Front => probe::front(&self.s.x),
                        ProbeKind::Wavemaker => self.wavemaker_motion().map_or(0.0, |m| m.0),
                        ProbeKind::Velocity => probe::velocity(nb, &self.kernel, &pt)[c.component],
                        ProbeKind::Vorticity => {
                            probe::vorticity(nb, &self.kernel, &pt)[c.component]
                        }
                        ProbeKind::Elevation => self.elevation_at(nb, halo, &pt),
                    }
                })
                .collect()
        })
    }

    /// The free-surface elevations above the tank's bottom at the abscissae `xs`, as the
    /// `elevation` probe reads them (collective).
    pub(super) fn elevations(&self, xs: &[f64]) -> Vec<f64> {
        self.collective(true, |nb, halo, owned| {
            xs.iter()
                .map(|&x| {
                    if !owned(x) {
                        return f64::NEG_INFINITY;
                    }
                    let pt = Vect::<D>::from_fn(|k, _| if k == 0 { x } else { 0.0 });
                    self.elevation_at(nb, halo, &pt)
                })
                .collect()
        })
    }

    /// The `elevation` probe at `pt` on the current state.
    fn elevation_at(&self, nb: &Neighborhood<D>, halo: &Halo<D>, pt: &Vect<D>) -> f64 {
        probe::elevation(
            nb,
            &self.kernel,
            self.s.x.iter().chain(&halo.x),
            pt,
            self.scene.tank.min[D - 1],
            self.scene.numerics.dx,
        )
    }

    /// Values computed by `local` on the current state, reduced by a maximum over the ranks
    /// (collective). When `needs_nb`, the neighbourhood is built first (on several ranks after
    /// the halo is refreshed). `local` gets the neighbourhood, the halo and `owned(x)`, true on
    /// the rank owning abscissa x (on every rank when serial): that rank's halo holds every cell
    /// around a point at x, and the other ranks give -inf for it.
    fn collective(
        &self,
        needs_nb: bool,
        local: impl FnOnce(&Neighborhood<D>, &Halo<D>, &dyn Fn(f64) -> bool) -> Vec<f64>,
    ) -> Vec<f64> {
        let mut values = self.on_state(needs_nb, local);
        if self.comm.size() > 1 {
            self.comm.max_f64(&mut values);
        }
        values
    }

    /// `local` on the current state, as for `collective`, without the reduction: each rank's
    /// own result (collective on several ranks when `needs_nb`: the halo's refresh).
    fn on_state<R>(
        &self,
        needs_nb: bool,
        local: impl FnOnce(&Neighborhood<D>, &Halo<D>, &dyn Fn(f64) -> bool) -> R,
    ) -> R {
        let parallel = self.comm.size() > 1;
        if parallel && needs_nb && !self.halo_of_s.get() {
            self.refresh_halo(&self.s);
            self.halo_of_s.set(true);
        }
        let mut nb = self.nb.borrow_mut();
        if needs_nb {
            self.build_neighborhood(&self.s, &mut nb);
        }
        let halo = self.halo.borrow();
        let me = self.comm.rank();
        let owned = |x: f64| !parallel || self.slabs.owner(x) == me;
        local(&nb, &halo, &owned)
    }

    /// The vorticity of this rank's particles (`vorticity::of_particles`: 1 value per
    /// particle in 2D, 3 in 3D, in storage order). Collective on several ranks.
    pub fn vorticity(&self) -> Vec<f64> {
        self.on_state(true, |nb, _, _| {
            crate::vorticity::of_particles(nb, &self.kernel, self.s.x.len())
        })
    }

    /// Index of the probe column called `name`.
    pub fn probe_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// The names of the probe columns, in order.
    pub fn probe_names(&self) -> Vec<String> {
        self.columns.iter().map(|c| c.name.clone()).collect()
    }
}
