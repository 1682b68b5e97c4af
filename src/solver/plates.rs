//! The solver's side of the plates (`boundary::plates`): the neighbourhood of a force
//! evaluation or a probe reading, with the plates' nodes read (collectively) at their
//! mirror points, and the plates' pressure loads.

use super::{Solver, State};
use crate::neighbors::Vect;
use crate::probe;
use crate::terms::Neighborhood;

impl<const D: usize> Solver<D> {
    /// Builds `nb` from state `st` and the halo (refreshed by the caller), then gives the
    /// plates' nodes their states (collective with plates on several ranks: each node is
    /// read by the rank owning its mirror point and a maximum over the ranks spreads it).
    pub(super) fn build_neighborhood(&self, st: &State<D>, nb: &mut Neighborhood<D>) {
        let halo = self.halo.borrow();
        nb.build(
            &self.walls,
            self.pp.mass,
            &self.pp.eos,
            &st.x,
            &st.v,
            &st.rho,
            &self.ids,
            &halo,
        );
        if self.walls.plates.nodes().is_empty() {
            return;
        }
        let parallel = self.comm.size() > 1;
        let me = self.comm.rank();
        let slabs = &self.slabs;
        let mut values =
            nb.plate_node_values(&self.walls, &self.kernel, &self.pp.eos, self.pp.mass, |m| {
                !parallel || slabs.owner(m[0]) == me
            });
        if parallel {
            self.comm.max_f64(&mut values);
        }
        nb.set_plate_nodes(&self.walls, &values, self.pp.mass);
    }

    /// Per plate, the `force` probe's columns: the force (x, y) and moment, the pressure's
    /// plus on a no-slip plate the viscous one's (`plate_load_parts`), then on a no-slip plate the viscous force's x and y.
    pub(super) fn plate_force_columns(&self, nb: &Neighborhood<D>) -> Vec<[f64; 5]> {
        self.plate_load_parts(nb)
            .into_iter()
            .zip(&self.walls.plates.no_slip)
            .map(|([p, v], ns)| match ns {
                None => [p[0], p[1], p[2], 0.0, 0.0],
                Some(_) => [p[0] + v[0], p[1] + v[1], p[2] + v[2], v[0], v[1]],
            })
            .collect()
    }

    /// Per plate, the pressure and the viscous parts of its force (x, y) and moment
    /// (collective: on several ranks each face point is read by the rank owning its x, and
    /// every rank sums the same values in the same order, so the result does not depend on
    /// the decomposition). The viscous traction μ (∇u + ∇uᵀ) n is read at the pressure's
    /// face points, ∇u by the finite particle method (`crate::vorticity`) over what a
    /// particle there sees, the face's nodes with their no-slip velocity; zero on a slip
    /// plate.
    pub(super) fn plate_load_parts(&self, nb: &Neighborhood<D>) -> Vec<[[f64; 3]; 2]> {
        let plates = &self.walls.plates.boxes;
        if D != 2 || plates.is_empty() {
            return vec![[[0.0; 3]; 2]; plates.len()];
        }
        let parallel = self.comm.size() > 1;
        let me = self.comm.rank();
        let dx = self.scene.numerics.dx;
        let mu = self.scene.fluid.rest_density * self.scene.numerics.viscosity.nu();
        let nb2 = (nb as &dyn std::any::Any)
            .downcast_ref::<crate::terms::Neighborhood<2>>()
            .expect("2D");
        let no_slip = &self.walls.plates.no_slip;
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
        // per face point: the pressure, then (on no-slip plates) the traction's x and y
        let width = |k: usize| if no_slip[k].is_some() { 3 } else { 1 };
        let mut vals: Vec<f64> = pts
            .iter()
            .enumerate()
            .flat_map(|(k, q)| q.iter().map(move |q| (k, q)))
            .flat_map(|(k, q)| {
                let mut v = vec![f64::NEG_INFINITY; width(k)];
                if !parallel || self.slabs.owner(q.at[0]) == me {
                    v[0] = probe::pressure(nb2, &self.kernel, &q.at);
                    if v.len() == 3 {
                        let t = probe::viscous_traction(nb2, &self.kernel, q, mu);
                        v[1..].copy_from_slice(&t);
                    }
                }
                v
            })
            .collect();
        if parallel {
            self.comm.max_f64(&mut vals);
        }
        let mut first = 0;
        pts.iter()
            .zip(plates)
            .enumerate()
            .map(|(k, (q, b))| {
                let c = Vect::<2>::new(0.5 * (b.min[0] + b.max[0]), 0.5 * (b.min[1] + b.max[1]));
                let w = width(k);
                let v = &vals[first..first + w * q.len()];
                first += w * q.len();
                let p: Vec<f64> = v.iter().step_by(w).copied().collect();
                let pressure = probe::plate_load(q, &p, &c);
                let viscous = if w == 3 {
                    let t: Vec<[f64; 2]> = v.chunks(3).map(|c| [c[1], c[2]]).collect();
                    probe::plate_traction_load(q, &t, &c)
                } else {
                    [0.0; 3]
                };
                [pressure, viscous]
            })
            .collect()
    }

    /// The pressure force and moment of plate `k` on the current state, and the viscous
    /// ones (collective).
    pub fn plate_force_parts(&self, k: usize) -> [[f64; 3]; 2] {
        let parallel = self.comm.size() > 1;
        if parallel && !self.halo_of_s.get() {
            self.refresh_halo(&self.s);
            self.halo_of_s.set(true);
        }
        let mut nb = self.nb.borrow_mut();
        self.build_neighborhood(&self.s, &mut nb);
        self.plate_load_parts(&nb)[k]
    }

    /// The force and moment of plate `k` on the current state, the pressure and the
    /// viscous parts summed as in the `force` probe (collective).
    pub fn plate_force(&self, k: usize) -> [f64; 3] {
        let [p, v] = self.plate_force_parts(k);
        match self.walls.plates.no_slip[k] {
            None => p,
            Some(_) => std::array::from_fn(|c| p[c] + v[c]),
        }
    }

    /// Index of the plate called `name`.
    pub fn plate_index(&self, name: &str) -> Option<usize> {
        self.scene.plate.iter().position(|p| p.name == name)
    }
}
