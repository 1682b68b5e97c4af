//! The portable pair loop (any D), LANES candidates at a time; on x86-64 with AVX2 it is
//! also compiled with AVX2 and FMA enabled (the 3D loop). See `super::drive` for the order
//! of the sums and `super::pair` for the terms.

use super::lanes::Lanes;
use super::pair::{self, Consts, Pair, Terms};
use super::{LANES, Neighborhood, OutPtr, PairParams, PairRows, drive};

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn run_avx2<const D: usize, T: Terms>(
    pp: &PairParams<D>,
    nb: &Neighborhood<D>,
    rho: &[f64],
    out: OutPtr,
    x0: usize,
    x1: usize,
) -> u64 {
    run::<D, T>(pp, nb, rho, out, x0, x1)
}

#[inline(always)]
pub(super) fn run<const D: usize, T: Terms>(
    pp: &PairParams<D>,
    nb: &Neighborhood<D>,
    rho: &[f64],
    out: OutPtr,
    x0: usize,
    x1: usize,
) -> u64 {
    let mut k = Portable::<D, T> {
        pp,
        nb,
        rho,
        out: out.0,
        stride: nb.stride,
        order: nb.grid.order_padded(),
        nf: nb.nf as u32,
        consts: Consts::new(pp),
        _terms: std::marker::PhantomData,
    };
    drive(&mut k, &nb.grid, nb.nf as u32, x0, x1)
}

struct Portable<'a, const D: usize, T: Terms> {
    pp: &'a PairParams<D>,
    nb: &'a Neighborhood<D>,
    rho: &'a [f64],
    out: *mut f64,
    stride: usize,
    order: &'a [u32],
    nf: u32,
    consts: Consts<f64>,
    _terms: std::marker::PhantomData<T>,
}

struct PortablePass<const D: usize> {
    i: usize,
    x: [f64; D],
    v: [f64; D],
    /// the viscous velocity (laminar only; else zeros)
    vv: [f64; D],
    p: f64,
    vol: f64,
    rho: f64,
    sa: [[f64; LANES]; D],
    sc: [f64; LANES],
    /// the concentration gradient's partial sums (shifting)
    ss: [[f64; LANES]; D],
}

#[allow(clippy::needless_range_loop)]
impl<const D: usize, T: Terms> PairRows for Portable<'_, D, T> {
    type Pass = PortablePass<D>;

    #[inline(always)]
    fn zero(&mut self, a: usize, b: usize) {
        let ncomp = if T::SHIFTING { 2 * D + 1 } else { D + 1 };
        for c in 0..ncomp {
            for s in a..b {
                // SAFETY: s < stride; slots a..b belong to this chunk.
                unsafe { *self.out.add(c * self.stride + s) = 0.0 };
            }
        }
    }

    #[inline(always)]
    fn begin(&self, i: usize, own: bool) -> PortablePass<D> {
        let nb = self.nb;
        let rho = if T::RHO {
            nb.comp(2 * D + 2)[i]
        } else if own {
            self.rho[self.order[i] as usize]
        } else {
            f64::NAN
        };
        PortablePass {
            i,
            x: std::array::from_fn(|k| nb.comp(k)[i]),
            v: std::array::from_fn(|k| nb.comp(D + k)[i]),
            vv: std::array::from_fn(|k| {
                if T::LAMINAR {
                    nb.viscous_velocity(k)[i]
                } else {
                    0.0
                }
            }),
            p: nb.comp(2 * D + 1)[i],
            vol: nb.comp(2 * D)[i],
            rho,
            sa: [[0.0; LANES]; D],
            sc: [0.0; LANES],
            ss: [[0.0; LANES]; D],
        }
    }

    #[inline(always)]
    fn row(
        &mut self,
        p: &mut PortablePass<D>,
        a: usize,
        b: usize,
        own: bool,
        scatter: bool,
    ) -> u64 {
        let nb = self.nb;
        let table = &self.pp.table;
        let s2 = self.pp.s2;
        let pvol = nb.comp(2 * D);
        let pp_ = nb.comp(2 * D + 1);
        let mut cnt = 0u64;
        let mut j = a;
        while j < b {
            let mut dx = [[0.0f64; LANES]; D];
            let mut r2 = [0.0f64; LANES];
            for kk in 0..D {
                let xs = &nb.comp(kk)[j..j + LANES];
                for l in 0..LANES {
                    dx[kk][l] = p.x[kk] - xs[l];
                    r2[l] = dx[kk][l].mul_add(dx[kk][l], r2[l]);
                }
            }
            let mut inside = [false; LANES];
            // the plates' weight of each pair (1 without plates)
            let mut wt = [1.0f64; LANES];
            for l in 0..LANES {
                inside[l] = j + l < b && r2[l] < s2;
                if T::PLATES && inside[l] {
                    wt[l] = nb.weight(p.i, j + l);
                    inside[l] = wt[l] > 0.0;
                }
            }
            if !inside.iter().any(|&t| t) {
                j += LANES;
                continue;
            }
            for l in 0..LANES {
                if !inside[l] {
                    continue;
                }
                let s = j + l;
                let f = if T::PLATES {
                    table.eval(r2[l]) * wt[l]
                } else {
                    table.eval(r2[l])
                };
                let mut dvdx = 0.0;
                for kk in 0..D {
                    let dv = p.v[kk] - nb.comp(D + kk)[s];
                    dvdx = dv.mul_add(dx[kk][l], dvdx);
                }
                // the laminar term's velocity difference (no-slip ghosts: 2 U − u)
                let mut dvv = [0.0; D];
                if T::LAMINAR {
                    for kk in 0..D {
                        dvv[kk] = p.vv[kk] - nb.viscous_velocity(kk)[s];
                    }
                }
                let pair = Pair {
                    f,
                    // w = F vol_i vol_j: the pair's common factor, the same on both sides
                    w: (f * pvol[s]) * p.vol,
                    r2: r2[l],
                    psum: p.p + pp_[s],
                    dvdx,
                    rho_i: p.rho,
                    rho_j: if T::RHO { nb.comp(2 * D + 2)[s] } else { 0.0 },
                    dh: if T::HYDROSTATIC {
                        let k = &self.pp.hydrostatic;
                        let mut dh = k[0] * dx[0][l];
                        for kk in 1..D {
                            dh = k[kk].mul_add(dx[kk][l], dh);
                        }
                        dh
                    } else {
                        0.0
                    },
                };
                let t = pair::terms::<T, f64>(&self.consts, &pair);
                if own {
                    for kk in 0..D {
                        p.sa[kk][l] = t.q.mul_add(dx[kk][l], p.sa[kk][l]);
                        if T::LAMINAR {
                            p.sa[kk][l] = t.lam.neg_mul_add(dvv[kk], p.sa[kk][l]);
                        }
                    }
                    p.sc[l] = pair::own_continuity::<T, f64>(&pair, &t, p.sc[l]);
                    if T::SHIFTING {
                        for kk in 0..D {
                            p.ss[kk][l] = pair::shift_own(&pair, dx[kk][l], p.ss[kk][l]);
                        }
                    }
                    cnt += 1;
                }
                if scatter {
                    let c = pair::neighbour_continuity::<T, f64>(&pair, &t);
                    // SAFETY: s is a slot of this chunk (scatter is set only for them).
                    unsafe {
                        for kk in 0..D {
                            let o = self.out.add(kk * self.stride + s);
                            *o = t.q.neg_mul_add(dx[kk][l], *o);
                            if T::LAMINAR {
                                *o = t.lam.mul_add(dvv[kk], *o);
                            }
                        }
                        let o = self.out.add(D * self.stride + s);
                        *o += c;
                        if T::SHIFTING {
                            for kk in 0..D {
                                let o = self.out.add((D + 1 + kk) * self.stride + s);
                                *o = pair::shift_neighbour(&pair, dx[kk][l], *o);
                            }
                        }
                    }
                    cnt += (self.order[s] < self.nf) as u64;
                }
            }
            j += LANES;
        }
        cnt
    }

    #[inline(always)]
    fn finish(&mut self, p: PortablePass<D>) {
        let hsum = |s: &[f64; LANES]| (s[0] + s[1]) + (s[2] + s[3]);
        let i = p.i;
        let inv_mass = 1.0 / self.pp.mass;
        // SAFETY: i is an owned slot of this chunk.
        unsafe {
            for kk in 0..D {
                let o = self.out.add(kk * self.stride + i);
                let m = *o + hsum(&p.sa[kk]);
                *o = self.pp.gravity[kk] - m * inv_mass;
            }
            let o = self.out.add(D * self.stride + i);
            let c = *o + hsum(&p.sc);
            *o = pair::density_rate::<T>(c, p.rho, p.vol);
            if T::SHIFTING {
                for kk in 0..D {
                    let o = self.out.add((D + 1 + kk) * self.stride + i);
                    *o = (*o + hsum(&p.ss[kk])) / p.vol;
                }
            }
        }
    }
}
