//! The state of the plates' fixed ghost nodes (`boundary::plates`), read at their mirror
//! points: the fixed ghost particles of Marrone, Antuono, Colagrossi, Colicchio, Le Touzé
//! & Graziani (2011, Comput. Methods Appl. Mech. Engrg. 200, 1526–1542), here with a
//! Shepard (zeroth-order) interpolation, and each fluid neighbour's pressure and density
//! carried to the node as the scene's ghost pressure asks (`Walls::ghost_state`; with
//! `ghost_pressure = "hydrostatic"`, p_j + ρ_j g·(x_node − x_j), the wall particles of
//! Adami, Hu & Adams 2012, J. Comput. Phys. 231, 7057–7075).
//!
//! On several ranks a node's state is read by the rank owning its mirror point (whose halo
//! holds every particle around it) and a maximum over the ranks gives it to all: the
//! reading is the same sum in the same order as on one rank, so the result does not
//! depend on the decomposition.

use super::Neighborhood;
use crate::boundary::Walls;
use crate::boundary::plates::PlateNode;
use crate::eos::Tait;
use crate::kernel::Kernel;
use crate::neighbors::Vect;
use rayon::prelude::*;

impl<const D: usize> Neighborhood<D> {
    /// Values per node in `plate_node_values`: the pressure, the density and the velocity;
    /// with a no-slip plate, then the velocity the laminar viscosity sees.
    pub fn node_values(&self, walls: &Walls<D>) -> usize {
        if walls.plates.any_no_slip() {
            2 * D + 2
        } else {
            D + 2
        }
    }

    /// The state of every plate node read on this neighbourhood, in node order
    /// (`node_values` per node: p, ρ, u[, the viscous u]), or negative infinities for the nodes whose
    /// mirror point `read` declines (another rank's).
    pub fn plate_node_values(
        &self,
        walls: &Walls<D>,
        kernel: &Kernel,
        eos: &Tait,
        mass: f64,
        read: impl Fn(&Vect<D>) -> bool + Sync,
    ) -> Vec<f64> {
        let nodes = walls.plates.nodes();
        let w = self.node_values(walls);
        let mut out = vec![0.0; nodes.len() * w];
        out.par_chunks_mut(w)
            .zip(nodes.par_iter())
            .for_each(|(o, g)| {
                if !read(&g.mirror) {
                    o.fill(f64::NEG_INFINITY);
                    return;
                }
                let (p, rho, u) = self.read_node(walls, kernel, eos, mass, g);
                o[0] = p;
                o[1] = rho;
                o[2..2 + D].copy_from_slice(u.as_slice());
                if w > D + 2 {
                    let vv = self.node_viscous_velocity(walls, kernel, g, &u);
                    o[2 + D..].copy_from_slice(vv.as_slice());
                }
            });
        out
    }

    /// Node g's state: the Shepard interpolation at its mirror point over the fluid,
    /// halo and wall ghosts seen from there (other nodes excluded), each neighbour's
    /// pressure and density carried to the node, the normal velocity reversed. Where no
    /// fluid is within the support of the mirror point, still water at rest.
    fn read_node(
        &self,
        walls: &Walls<D>,
        kernel: &Kernel,
        eos: &Tait,
        mass: f64,
        g: &PlateNode<D>,
    ) -> (f64, f64, Vect<D>) {
        let s2 = kernel.support() * kernel.support();
        let m = g.mirror;
        let (mut sw, mut sp, mut sr) = (0.0, 0.0, 0.0);
        let mut su = Vect::<D>::zeros();
        self.grid.for_each_range(&m, |a, b| {
            for slot in a..b {
                if self.tags[slot] >= 2 {
                    continue;
                }
                let src = self.source(slot);
                let r2 = (m - src.x).norm_squared();
                if r2 >= s2 {
                    continue;
                }
                let seen = self.seen_from_mirror(&m, slot, &src.x);
                if seen == 0.0 {
                    continue;
                }
                let wj = kernel.w(r2.sqrt()) * src.vol * seen;
                let (p, rho) = walls.ghost_state(&src.x, &g.x, src.p, mass / src.vol);
                sw += wj;
                sp += wj * p;
                sr += wj * rho;
                su += src.v * wj;
            }
        });
        if sw < 1e-3 {
            return (eos.pressure(eos.rho0), eos.rho0, Vect::zeros());
        }
        let mut u = su / sw;
        u[g.axis] = -u[g.axis];
        (sp / sw, sr / sw, u)
    }

    /// The velocity node `g` gives the laminar viscosity (`u`: its slip velocity): `u` on
    /// a slip plate; on a no-slip one, tangentially, 2 U − u(m), with U the plate's surface
    /// velocity and u(m) the velocity at the mirror point by the finite particle method
    /// (`crate::vorticity`), exact for a linear profile, whereas the Shepard reading over
    /// the one-sided support there is biased away from the face by about a spacing and
    /// gave the wall shear of Stokes' first problem 6 % low at every resolution
    /// (tests/no_slip_plates.rs). The linear reading of the mirror point is that of
    /// Marrone et al. (2011), there by MLS.
    fn node_viscous_velocity(
        &self,
        walls: &Walls<D>,
        kernel: &Kernel,
        g: &PlateNode<D>,
        u: &Vect<D>,
    ) -> Vect<D> {
        let plates = &walls.plates;
        let Some(wall) = plates.no_slip[g.face / (2 * D)] else {
            return *u;
        };
        let m = g.mirror;
        let seen = |slot: usize, x: &Vect<D>| self.seen_from_mirror(&m, slot, x);
        let um = crate::vorticity::velocity_and_gradient(self, kernel, &m, seen)
            .map_or(*u, |(um, _)| um);
        Vect::from_fn(|k, _| {
            if k == g.axis {
                u[k]
            } else {
                2.0 * wall[k] - um[k]
            }
        })
    }

    /// How much a node's mirror point `m` sees the source in `slot` at `x`: wholly a fluid
    /// particle, a halo particle or wall ghost by the plates' visibility cut, a plate
    /// node not at all. Both readings of a node (`read_node`, `node_viscous_velocity`)
    /// see through it.
    fn seen_from_mirror(&self, m: &Vect<D>, slot: usize, x: &Vect<D>) -> f64 {
        match self.tags[slot] {
            0 => 1.0,
            1 => self.plates.weight(m, 1, x, 1),
            _ => 0.0,
        }
    }

    /// Writes the plate nodes' states (`plate_node_values` over `walls`, complete) into
    /// their slots.
    pub fn set_plate_nodes(&mut self, walls: &Walls<D>, values: &[f64], mass: f64) {
        let w = self.node_values(walls);
        assert_eq!(
            values.len(),
            self.node_slot.len() * w,
            "a plate node state per node"
        );
        let st = self.stride;
        for (n, &s) in self.node_slot.iter().enumerate() {
            let o = &values[n * w..(n + 1) * w];
            let s = s as usize;
            let (p, rho) = (o[0], o[1]);
            let vv = if w > D + 2 { &o[2 + D..] } else { &o[2..2 + D] };
            for k in 0..D {
                self.data[(D + k) * st + s] = o[2 + k];
                if self.with_vv {
                    self.data[(self.vv_base + k) * st + s] = vv[k];
                }
            }
            self.data[2 * D * st + s] = mass / rho;
            self.data[(2 * D + 1) * st + s] = p;
            if self.with_rho {
                self.data[(2 * D + 2) * st + s] = rho;
            }
        }
    }

    /// `plate_node_values` and `set_plate_nodes` on one rank.
    pub fn fill_plate_nodes(&mut self, walls: &Walls<D>, kernel: &Kernel, eos: &Tait, mass: f64) {
        if self.node_slot.is_empty() {
            return;
        }
        let v = self.plate_node_values(walls, kernel, eos, mass, |_| true);
        self.set_plate_nodes(walls, &v, mass);
    }
}
