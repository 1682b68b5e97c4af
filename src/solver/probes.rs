//! The scene's probes evaluated on the current state (on several ranks, by the rank that
//! owns each probe's x, reduced by a maximum).

use super::Solver;
use crate::neighbors::Vect;
use crate::probe;
use crate::scene::ProbeKind;

impl<const D: usize> Solver<D> {
    /// Values of the scene's probe columns (Scene::probe_columns) at the current time.
    pub fn probe_values(&self) -> Vec<f64> {
        let parallel = self.comm.size() > 1;
        let needs_nb = self
            .scene
            .probe
            .iter()
            .any(|p| !matches!(p.kind, ProbeKind::Front | ProbeKind::Wavemaker));
        let with_force = self.columns.iter().any(|c| c.kind == ProbeKind::Force);
        if parallel && needs_nb && !self.halo_of_s.get() {
            self.refresh_halo(&self.s);
            self.halo_of_s.set(true);
        }
        let halo = self.halo.borrow();
        let mut nb = self.nb.borrow_mut();
        if needs_nb {
            nb.build(
                &self.walls,
                self.pp.mass,
                &self.pp.eos,
                &self.s.x,
                &self.s.v,
                &self.s.rho,
                &self.ids,
                &halo,
            );
        }
        let loads = if with_force {
            self.plate_loads(&nb)
        } else {
            Vec::new()
        };
        let up = D - 1;
        let me = self.comm.rank();
        // on several ranks, the rank owning the probe's x computes a local value (its halo
        // holds every cell around the probe); the others give -inf to the maximum below
        let owned = |x0: f64| !parallel || self.slabs.owner(x0) == me;
        let mut values: Vec<f64> = self
            .columns
            .iter()
            .map(|c| {
                let pt = Vect::<D>::from_fn(|k, _| c.point[k]);
                if c.kind == ProbeKind::Force {
                    // the same value on every rank: the maximum below keeps it
                    return c.plate.map_or(0.0, |k| loads[k][c.component]);
                }
                if !matches!(c.kind, ProbeKind::Front | ProbeKind::Wavemaker) && !owned(pt[0]) {
                    return f64::NEG_INFINITY;
                }
                match c.kind {
                    ProbeKind::Pressure => probe::pressure(&nb, &self.kernel, &pt),
                    ProbeKind::Force => unreachable!("answered above"),
                    ProbeKind::Front => probe::front(&self.s.x),
                    ProbeKind::Wavemaker => self.wavemaker_motion().map_or(0.0, |m| m.0),
                    ProbeKind::Velocity => probe::velocity(&nb, &self.kernel, &pt)[c.component],
                    ProbeKind::Elevation => probe::elevation(
                        &nb,
                        &self.kernel,
                        self.s.x.iter().chain(&halo.x),
                        &pt,
                        self.scene.tank.min[up],
                        self.scene.numerics.dx,
                    ),
                }
            })
            .collect();
        if parallel {
            self.comm.max_f64(&mut values);
        }
        values
    }

    /// The pressure force (x, y) and moment about its centre of every plate, from the
    /// neighbourhood `nb` of the current state (collective: on several ranks the pressure
    /// at each face point is read by the rank owning its x, and every rank sums the same
    /// values in the same order, so the result does not depend on the decomposition).
    pub(super) fn plate_loads(&self, nb: &crate::terms::Neighborhood<D>) -> Vec<[f64; 3]> {
        let plates = &self.walls.plates.boxes;
        if D != 2 || plates.is_empty() {
            return vec![[0.0; 3]; plates.len()];
        }
        let parallel = self.comm.size() > 1;
        let me = self.comm.rank();
        let dx = self.scene.numerics.dx;
        let nb2 = (nb as &dyn std::any::Any)
            .downcast_ref::<crate::terms::Neighborhood<2>>()
            .expect("2D");
        let pts: Vec<Vec<probe::FacePoint<2>>> = plates
            .iter()
            .map(|b| {
                let b2 = crate::boundary::plates::PlateBox::<2> {
                    min: [b.min[0], b.min[1]],
                    max: [b.max[0], b.max[1]],
                };
                probe::face_points(&b2, dx)
            })
            .collect();
        let mut p: Vec<f64> = pts
            .iter()
            .flatten()
            .map(|q| {
                if parallel && self.slabs.owner(q.at[0]) != me {
                    f64::NEG_INFINITY
                } else {
                    probe::pressure(nb2, &self.kernel, &q.at)
                }
            })
            .collect();
        if parallel {
            self.comm.max_f64(&mut p);
        }
        let mut first = 0;
        pts.iter()
            .zip(plates)
            .map(|(q, b)| {
                let c = Vect::<2>::new(0.5 * (b.min[0] + b.max[0]), 0.5 * (b.min[1] + b.max[1]));
                let load = probe::plate_load(q, &p[first..first + q.len()], &c);
                first += q.len();
                load
            })
            .collect()
    }

    /// The pressure force and moment of plate `k` on the current state (collective).
    pub fn plate_force(&self, k: usize) -> [f64; 3] {
        let parallel = self.comm.size() > 1;
        if parallel && !self.halo_of_s.get() {
            self.refresh_halo(&self.s);
            self.halo_of_s.set(true);
        }
        let halo = self.halo.borrow();
        let mut nb = self.nb.borrow_mut();
        nb.build(
            &self.walls,
            self.pp.mass,
            &self.pp.eos,
            &self.s.x,
            &self.s.v,
            &self.s.rho,
            &self.ids,
            &halo,
        );
        self.plate_loads(&nb)[k]
    }

    /// Index of the plate called `name`.
    pub fn plate_index(&self, name: &str) -> Option<usize> {
        self.scene.plate.iter().position(|p| p.name == name)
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
