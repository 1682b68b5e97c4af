//! Decomposition and exchange behind one trait. The serial implementation is a no-op;
//! the MPI one (a later feature) fills the halo with the neighbours' particles within one
//! kernel support of the slab boundaries and reduces over ranks.

use crate::neighbors::Vect;

/// Particles owned by other ranks that this rank's particles see.
#[derive(Debug, Default, Clone)]
pub struct Halo<const D: usize> {
    pub x: Vec<Vect<D>>,
    pub v: Vec<Vect<D>>,
    pub rho: Vec<f64>,
    pub id: Vec<u64>,
}

impl<const D: usize> Halo<D> {
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// The exchange layer the solver talks to at each stage.
pub trait Exchange<const D: usize>: Send {
    /// Refreshes `halo` from the owned particles (x, v, rho, id).
    fn refresh_halo(
        &mut self,
        x: &[Vect<D>],
        v: &[Vect<D>],
        rho: &[f64],
        id: &[u64],
        halo: &mut Halo<D>,
    );
    /// Global maximum over ranks.
    fn max(&self, local: f64) -> f64;
    /// Global sum over ranks.
    fn sum(&self, local: f64) -> f64;
    /// Number of ranks.
    fn size(&self) -> usize {
        1
    }
}

/// One process owns everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct Serial;

impl<const D: usize> Exchange<D> for Serial {
    fn refresh_halo(
        &mut self,
        _: &[Vect<D>],
        _: &[Vect<D>],
        _: &[f64],
        _: &[u64],
        halo: &mut Halo<D>,
    ) {
        halo.x.clear();
        halo.v.clear();
        halo.rho.clear();
        halo.id.clear();
    }
    fn max(&self, local: f64) -> f64 {
        local
    }
    fn sum(&self, local: f64) -> f64 {
        local
    }
}
