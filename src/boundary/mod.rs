//! Walls by mirror ghost particles (the seed's method), and periodic faces (`periodic`).
//!
//! Every fluid (or halo) particle closer than one kernel support to a wall is mirrored
//! across it, with its normal velocity reversed (a slip wall) or its whole velocity
//! reflected about the wall's (a no-slip wall, u_ghost = 2 U_wall − u: the velocity
//! interpolated linearly between a particle and its ghost is the wall's at the wall, as in
//! Takeda, Miyama & Sekiya 1994 and the mirror walls of Libersky et al. 1993); a particle near two (three) walls is also
//! mirrored across both (all three) — the corner ghosts. Ghosts are rebuilt from the current
//! positions at every force evaluation.
//!
//! With a wavemaker the left wall is a moving piston at x = X(t) with velocity U(t): its
//! ghosts are mirrored about the plane where it stands at the evaluation's time, with the
//! normal velocity reflected about U (u_ghost,x = 2U − u_x).

use crate::eos::Tait;
use crate::neighbors::Vect;
use crate::scene::{GhostPressure, Scene, WallCondition};

mod periodic;
mod plate_box;
pub mod plates;
pub use periodic::{Particles, Periodic};
pub use plates::Plates;

/// One plane wall of the tank.
#[derive(Debug, Clone, Copy)]
pub struct Wall {
    pub axis: usize,
    pub max_side: bool,
    pub pos: f64,
    /// no-slip (else slip)
    pub no_slip: bool,
    /// the tangential velocity of a no-slip wall (m/s; zero along `axis`), as `dim`
    /// components padded with zeros
    pub velocity: [f64; 3],
}

/// What the pair loop needs of a neighbour: position, velocity, volume m/rho, pressure, rho,
/// and the velocity the laminar viscosity sees (`vv`: a no-slip ghost's 2 U_wall − u; a
/// fluid particle's or a slip ghost's is `v`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct Source<const D: usize> {
    pub x: Vect<D>,
    pub v: Vect<D>,
    pub vol: f64,
    pub p: f64,
    pub rho: f64,
    pub vv: Vect<D>,
}

/// Id bits reserved for the ghost mask (the id of a ghost is source_id | mask).
pub const GHOST_BITS: u32 = 6;

#[derive(Debug, Clone)]
pub struct Walls<const D: usize> {
    pub walls: Vec<Wall>,
    pub support: f64,
    pub ghost_pressure: GhostPressure,
    pub gravity: Vect<D>,
    /// With the Fourtakas form of the density diffusion, ρ0 g / c0²: a ghost's density is
    /// its source's plus this dotted with x_ghost − x_source, the hydrostatic extension
    /// that the form's hydrostatic difference expects (a ghost with its source's density
    /// would read as a density jump across the wall).
    pub hydrostatic_density: Option<Vect<D>>,
    /// The index in `walls` of the moving piston (the left wall of a scene with a
    /// wavemaker), and its velocity (m/s).
    pub piston: Option<usize>,
    pub piston_u: f64,
    /// The periodic axes.
    pub periodic: Periodic<D>,
    /// The plates in the flow (`plates`).
    pub plates: Plates<D>,
}

impl<const D: usize> Walls<D> {
    pub fn from_scene(scene: &Scene, support: f64) -> Walls<D> {
        let walls: Vec<Wall> = scene
            .tank
            .walls
            .iter()
            .map(|w| {
                let (axis, max_side) = w.axis_side(D).expect("validated");
                let pos = if max_side {
                    scene.tank.max[axis]
                } else {
                    scene.tank.min[axis]
                };
                let mut velocity = [0.0; 3];
                if let Some(u) = scene.tank.wall_velocity.get(w) {
                    velocity[..u.len()].copy_from_slice(u);
                }
                Wall {
                    axis,
                    max_side,
                    pos,
                    no_slip: scene.tank.wall_condition.of(*w) == WallCondition::NoSlip,
                    velocity,
                }
            })
            .collect();
        let piston = scene
            .wavemaker
            .as_ref()
            .and_then(|_| walls.iter().position(|w: &Wall| w.axis == 0 && !w.max_side));
        Walls {
            walls,
            support,
            ghost_pressure: scene.numerics.ghost_pressure,
            gravity: Vect::<D>::from_column_slice(&scene.body_acceleration()),
            hydrostatic_density: scene
                .numerics
                .density_diffusion
                .hydrostatic()
                .then(|| Vect::<D>::from_column_slice(&scene.hydrostatic_density_gradient())),
            piston,
            piston_u: 0.0,
            periodic: Periodic::from_scene(scene),
            plates: Plates::from_scene(scene, support),
        }
    }

    /// Moves the piston to x with velocity u (no effect without one).
    pub fn set_piston(&mut self, x: f64, u: f64) {
        if let Some(p) = self.piston {
            self.walls[p].pos = x;
            self.piston_u = u;
        }
    }

    /// The normal velocity of a ghost mirrored across wall `w`: reversed on a fixed wall,
    /// reflected about the piston's velocity on the piston.
    #[inline(always)]
    fn mirrored_velocity(&self, w: usize, un: f64) -> f64 {
        if self.piston == Some(w) {
            2.0 * self.piston_u - un
        } else {
            -un
        }
    }

    /// The velocity the laminar viscosity sees in a ghost of velocity v mirrored across
    /// wall `w`: the normal component as `mirrored_velocity`; on a no-slip wall the
    /// tangential ones reflected about the wall's, 2 U_t − u_t. `fixed`: the wall's own
    /// velocity (the piston's, a moving face's) is taken as zero (see `ghosts_of`).
    #[inline(always)]
    fn mirror_viscous_velocity(&self, w: usize, v: &mut Vect<D>, fixed: bool) {
        let wall = &self.walls[w];
        let a = wall.axis;
        v[a] = if fixed {
            -v[a]
        } else {
            self.mirrored_velocity(w, v[a])
        };
        if wall.no_slip {
            for k in 0..D {
                if k != a {
                    v[k] = if fixed {
                        -v[k]
                    } else {
                        2.0 * wall.velocity[k] - v[k]
                    };
                }
            }
        }
    }

    /// Keeps a particle inside the slip walls: one that ended a step beyond a wall is
    /// reflected back across it with its normal velocity reversed (an elastic bounce; on
    /// the piston, reflected about the piston's velocity). With
    /// the ghosts' repulsion this is rare (a fast jet hitting a wall at low pressure), but
    /// a particle left beyond a wall would put its own ghost inside the fluid.
    #[inline]
    pub fn reflect(&self, x: &mut Vect<D>, v: &mut Vect<D>) -> bool {
        let mut hit = false;
        for (w, wall) in self.walls.iter().enumerate() {
            let a = wall.axis;
            let beyond = if wall.max_side {
                x[a] > wall.pos
            } else {
                x[a] < wall.pos
            };
            if beyond {
                x[a] = 2.0 * wall.pos - x[a];
                v[a] = self.mirrored_velocity(w, v[a]);
                hit = true;
            }
        }
        hit
    }

    /// The walls closer than one support to x (indices into `walls`) and their number.
    #[inline]
    fn near(&self, x: &Vect<D>) -> ([usize; 6], usize) {
        let mut near = [0usize; 6];
        let mut n = 0;
        for (w, wall) in self.walls.iter().enumerate() {
            let d = if wall.max_side {
                wall.pos - x[wall.axis]
            } else {
                x[wall.axis] - wall.pos
            };
            if d < self.support {
                near[n] = w;
                n += 1;
            }
        }
        (near, n)
    }

    /// Calls f with the axis-0 coordinate of each ghost of x that is mirrored across a wall
    /// normal to axis 0 (a corner ghost shares the axis-0 coordinate of one of them).
    #[inline]
    pub fn mirrored_x(&self, x: &Vect<D>, mut f: impl FnMut(f64)) {
        for wall in &self.walls {
            if wall.axis != 0 {
                continue;
            }
            let d = if wall.max_side {
                wall.pos - x[0]
            } else {
                x[0] - wall.pos
            };
            if d < self.support {
                f(2.0 * wall.pos - x[0]);
            }
        }
    }

    /// Number of ghosts of a particle at x: 2^n - 1 for n walls within one support.
    #[inline]
    pub fn ghost_count(&self, x: &Vect<D>) -> usize {
        (1usize << self.near(x).1) - 1
    }

    /// A ghost at gx of a source at x (pressure p, density rho): its pressure and density
    /// as the scene's ghost pressure and diffusion form ask (a plate's node reads each
    /// fluid neighbour's through this too).
    #[inline(always)]
    pub(crate) fn ghost_state(&self, x: &Vect<D>, gx: &Vect<D>, p: f64, rho: f64) -> (f64, f64) {
        let pg = match self.ghost_pressure {
            GhostPressure::Mirror => p,
            GhostPressure::Hydrostatic => p + rho * self.gravity.dot(&(gx - x)),
        };
        let rg = match &self.hydrostatic_density {
            Some(k) => rho + k.dot(&(gx - x)),
            None => rho,
        };
        (pg, rg)
    }

    /// Emits the ghosts of particle (x, v, rho, id) as (source, ghost id), in a fixed order.
    ///
    /// A ghost's velocity `v` (what the continuity equation, the artificial viscosity and
    /// the density diffusion see) has the normal component reflected on every wall, slip or
    /// no-slip: the wall is impermeable. Its viscous velocity `vv` (what the laminar
    /// viscosity sees) also has the tangential components reflected about a no-slip wall's,
    /// 2 U_t − u_t. Giving the no-slip velocity to the continuity equation too would make a
    /// layer sliding along the wall look compressed or stretched wherever its speed varies
    /// along it (pairs with a neighbour's ghost see 2 u_t across a tangential separation):
    /// the dam break's front tip tore open at the bed. The split follows Adami, Hu & Adams
    /// (2012, J. Comput. Phys. 231, 7057–7075), whose walls use the extrapolated no-slip
    /// velocity only in the viscous term.
    ///
    /// A corner (edge) ghost is mirrored across each of its walls in turn. Across slip walls
    /// each mirror changes only its own normal component, so the order does not matter and
    /// the piston's velocity applies. With a no-slip wall among them the mirrors do not
    /// commute when a wall moves (a lid meeting a fixed wall: u − 2U one way, u + 2U the
    /// other), and the corner of a moving and a fixed wall is singular anyway: such a ghost
    /// is mirrored as if every wall of the corner were fixed (its velocity the odd
    /// extension of a field vanishing on both walls).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn ghosts_of(
        &self,
        x: &Vect<D>,
        v: &Vect<D>,
        rho: f64,
        id: u64,
        mass: f64,
        eos: &Tait,
        mut emit: impl FnMut(Source<D>, u64),
    ) {
        let (near, n) = self.near(x);
        if n == 0 {
            return;
        }
        let vol = mass / rho;
        let p = eos.pressure(rho);
        for subset in 1u32..(1 << n) {
            let mut gx = *x;
            let mut gv = *v;
            let mut mask = 0u64;
            let corner = subset.count_ones() > 1;
            let fixed = corner
                && near[..n]
                    .iter()
                    .enumerate()
                    .any(|(b, &w)| subset & (1 << b) != 0 && self.walls[w].no_slip);
            let mut gvv = *v;
            for (b, &w) in near[..n].iter().enumerate() {
                if subset & (1 << b) != 0 {
                    let wall = self.walls[w];
                    gx[wall.axis] = 2.0 * wall.pos - gx[wall.axis];
                    gv[wall.axis] = self.mirrored_velocity(w, gv[wall.axis]);
                    self.mirror_viscous_velocity(w, &mut gvv, fixed);
                    mask |= 1 << w;
                }
            }
            let (pg, rg) = self.ghost_state(x, &gx, p, rho);
            emit(
                Source {
                    x: gx,
                    v: gv,
                    vol,
                    p: pg,
                    rho: rg,
                    vv: gvv,
                },
                id | mask,
            );
        }
    }
}
