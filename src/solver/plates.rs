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
        nb.set_plate_nodes(&values, self.pp.mass);
    }

    /// The pressure force (x, y) and moment about its centre of every plate, from the
    /// neighbourhood `nb` of the current state (collective: on several ranks the pressure
    /// at each face point is read by the rank owning its x, and every rank sums the same
    /// values in the same order, so the result does not depend on the decomposition).
    pub(super) fn plate_loads(&self, nb: &Neighborhood<D>) -> Vec<[f64; 3]> {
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
        let mut nb = self.nb.borrow_mut();
        self.build_neighborhood(&self.s, &mut nb);
        self.plate_loads(&nb)[k]
    }

    /// Index of the plate called `name`.
    pub fn plate_index(&self, name: &str) -> Option<usize> {
        self.scene.plate.iter().position(|p| p.name == name)
    }
}
