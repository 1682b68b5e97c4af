//! The 2D symmetric pair loop written with AVX2/FMA intrinsics, 4 candidates at a time:
//! the terms of a pair (i, j) are computed once, added to i's partial sums (4 lanes,
//! combined as (l0 + l1) + (l2 + l3)) and scattered onto j's accumulator with vector
//! loads and stores (the candidates of a row are contiguous slots). See `super::drive`
//! for the order of the sums.

#![cfg(target_arch = "x86_64")]

use super::lanes::V4;
use super::pair::{self, Consts, Pair, Terms};
use super::{LANES, Neighborhood, OutPtr, PairParams, PairRows, drive};
use std::arch::x86_64::*;

#[inline(always)]
unsafe fn hsum(v: __m256d) -> f64 {
    let mut a = [0.0f64; 4];
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
    (a[0] + a[1]) + (a[2] + a[3])
}

/// # Safety
/// The CPU must support AVX2 and FMA; `nb` must be packed with LANES padding slots;
/// `out` must have (D + 1) * stride entries, and no other task may touch the slots of the
/// columns x0..x1.
#[target_feature(enable = "avx2,fma,popcnt")]
pub unsafe fn run<T: Terms>(
    pp: &PairParams<2>,
    nb: &Neighborhood<2>,
    rho: &[f64],
    out: OutPtr,
    x0: usize,
    x1: usize,
) -> u64 {
    debug_assert_eq!(LANES, 4);
    let (tscale, tdata) = pp.table.raw();
    let stride = nb.stride;
    // the plates' fast path reads four tags at a time: one per packed slot
    debug_assert!(!T::PLATES || nb.tags.len() >= stride);
    let lane_idx = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
    let mut k = Avx::<T> {
        tbase: tdata as *const f64,
        px: nb.comp(0).as_ptr(),
        py: nb.comp(1).as_ptr(),
        pvx: nb.comp(2).as_ptr(),
        pvy: nb.comp(3).as_ptr(),
        pvol: nb.comp(4).as_ptr(),
        pvvx: if T::LAMINAR {
            nb.viscous_velocity(0).as_ptr()
        } else {
            std::ptr::null()
        },
        pvvy: if T::LAMINAR {
            nb.viscous_velocity(1).as_ptr()
        } else {
            std::ptr::null()
        },
        pp: nb.comp(5).as_ptr(),
        prho: if T::RHO {
            nb.comp(6).as_ptr()
        } else {
            std::ptr::null()
        },
        order: nb.grid.order_padded().as_ptr(),
        rho_own: rho,
        order_slice: nb.grid.order_padded(),
        mx: out.0,
        my: unsafe { out.0.add(stride) },
        mc: unsafe { out.0.add(2 * stride) },
        msx: if T::SHIFTING {
            unsafe { out.0.add(3 * stride) }
        } else {
            std::ptr::null_mut()
        },
        msy: if T::SHIFTING {
            unsafe { out.0.add(4 * stride) }
        } else {
            std::ptr::null_mut()
        },
        gravity: [pp.gravity[0], pp.gravity[1]],
        hx: _mm256_set1_pd(pp.hydrostatic[0]),
        hy: _mm256_set1_pd(pp.hydrostatic[1]),
        vscale: _mm256_set1_pd(tscale),
        vs2: _mm256_set1_pd(pp.s2),
        consts: Consts::new(pp),
        inv_mass: 1.0 / pp.mass,
        vnf: _mm_set1_epi32(nb.nf as i32),
        masks: std::array::from_fn(|k| {
            _mm256_cmp_pd::<_CMP_LT_OQ>(lane_idx, _mm256_set1_pd(k as f64))
        }),
        nb,
        _terms: std::marker::PhantomData,
    };
    drive(&mut k, &nb.grid, nb.nf as u32, x0, x1)
}

struct Avx<'a, T: Terms> {
    tbase: *const f64,
    px: *const f64,
    py: *const f64,
    pvx: *const f64,
    pvy: *const f64,
    pvol: *const f64,
    /// the viscous velocity (laminar only)
    pvvx: *const f64,
    pvvy: *const f64,
    pp: *const f64,
    prho: *const f64,
    order: *const u32,
    order_slice: &'a [u32],
    rho_own: &'a [f64],
    mx: *mut f64,
    my: *mut f64,
    mc: *mut f64,
    /// the concentration gradient (shifting only)
    msx: *mut f64,
    msy: *mut f64,
    gravity: [f64; 2],
    /// the hydrostatic density gradient (Fourtakas form only)
    hx: __m256d,
    hy: __m256d,
    vscale: __m256d,
    vs2: __m256d,
    consts: Consts<V4>,
    inv_mass: f64,
    vnf: __m128i,
    /// masks[k]: the first k lanes valid (k = 1..3 for a range's last, partial group)
    masks: [__m256d; LANES + 1],
    nb: &'a Neighborhood<2>,
    _terms: std::marker::PhantomData<T>,
}

struct Pass {
    i: usize,
    /// whether slot i is within one support of a plate (its tag is not 0; plates only)
    near: bool,
    rho: f64,
    x: __m256d,
    y: __m256d,
    vx: __m256d,
    vy: __m256d,
    vvx: __m256d,
    vvy: __m256d,
    p: __m256d,
    vol: __m256d,
    vrho: __m256d,
    sax: __m256d,
    say: __m256d,
    sc: __m256d,
    ssx: __m256d,
    ssy: __m256d,
}

impl<T: Terms> Avx<'_, T> {
    /// The pairs of p.i with the 4 slots j..j + 4 (`FULL`) or with those of them that
    /// `valid` marks (the last, partial group of a range).
    #[inline(always)]
    unsafe fn group<const OWN: bool, const SCAT: bool, const FULL: bool, const NEAR: bool>(
        &mut self,
        p: &mut Pass,
        j: usize,
        valid: __m256d,
    ) -> u32 {
        let mut cnt = 0u32;
        unsafe {
            let dx = _mm256_sub_pd(p.x, _mm256_loadu_pd(self.px.add(j)));
            let dy = _mm256_sub_pd(p.y, _mm256_loadu_pd(self.py.add(j)));
            let r2 = _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx));
            // lanes past the end of the range (last group only) contribute nothing
            let inside = _mm256_cmp_pd::<_CMP_LT_OQ>(r2, self.vs2);
            let inside = if FULL {
                inside
            } else {
                _mm256_and_pd(inside, valid)
            };
            let mut m = _mm256_movemask_pd(inside);
            if m == 0 {
                // all four outside the support: nothing to add anywhere (the same
                // groups are skipped in every decomposition, so sums stay identical)
                return 0;
            }
            let mut inside = inside;
            // the plates' weight of each pair: 0 drops it (its lanes then give exact
            // zeros), between 0 and 1 near a plate's corner
            let mut wv = None;
            if T::PLATES && !NEAR {
                // i far from every plate (`Neighborhood::weight`): it sees fluid whole and
                // no plate's node (tags >= 2); the four tags at once (SAFETY: j + 4 <=
                // stride = tags.len(), as for the data loads)
                let t = _mm_loadu_si128(self.nb.tags.as_ptr().add(j) as *const __m128i);
                let nodes =
                    _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(t, _mm_set1_epi32(1))));
                if nodes & m != 0 {
                    m &= !nodes;
                    if m == 0 {
                        return 0;
                    }
                    let lane = |l: i32| if m & (1 << l) != 0 { -1i64 } else { 0 };
                    inside =
                        _mm256_castsi256_pd(_mm256_set_epi64x(lane(3), lane(2), lane(1), lane(0)));
                }
            } else if T::PLATES {
                let mut seen = 0;
                let mut wt = [1.0f64; LANES];
                for (l, w) in wt.iter_mut().enumerate() {
                    if m & (1 << l) != 0 {
                        *w = self.nb.weight(p.i, j + l);
                        if *w > 0.0 {
                            seen |= 1 << l;
                        }
                    }
                }
                if seen == 0 {
                    return 0;
                }
                m = seen;
                // in registers (a vector load of the four stores stalls their forwarding)
                wv = Some(_mm256_set_pd(wt[3], wt[2], wt[1], wt[0]));
                // the lanes of the 4-bit mask (made here, not kept in the struct: the
                // loop without plates is the one before plates, instruction for
                // instruction)
                let lane = |l: i32| if m & (1 << l) != 0 { -1i64 } else { 0 };
                inside = _mm256_castsi256_pd(_mm256_set_epi64x(lane(3), lane(2), lane(1), lane(0)));
            }
            // lanes outside read entry 0 (their value is masked below); inside, r2 < s2
            // keeps the index within the table (TABLE_INTERVALS + 1 entries)
            let t = _mm256_mul_pd(_mm256_and_pd(r2, inside), self.vscale);
            let idx = _mm256_cvttpd_epi32(t);
            let frac = _mm256_sub_pd(t, _mm256_cvtepi32_pd(idx));
            // four (value, slope) pairs, transposed (faster than gathers on Zen)
            let tb = self.tbase;
            let i0 = _mm_cvtsi128_si32(idx) as usize;
            let i1 = _mm_extract_epi32::<1>(idx) as usize;
            let i2 = _mm_extract_epi32::<2>(idx) as usize;
            let i3 = _mm_extract_epi32::<3>(idx) as usize;
            let p0 = _mm_loadu_pd(tb.add(2 * i0));
            let p1 = _mm_loadu_pd(tb.add(2 * i1));
            let p2 = _mm_loadu_pd(tb.add(2 * i2));
            let p3 = _mm_loadu_pd(tb.add(2 * i3));
            let lo = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(p0), p2);
            let hi = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(p1), p3);
            let ta = _mm256_unpacklo_pd(lo, hi);
            let tbv = _mm256_unpackhi_pd(lo, hi);
            // masked lanes (past the range, or beyond the support) give exact zeros
            let f = _mm256_and_pd(_mm256_fmadd_pd(tbv, frac, ta), inside);
            // (far from the plates every weight is 1: f as it is, bit for bit)
            let f = match wv {
                Some(w) if T::PLATES => _mm256_mul_pd(f, w),
                _ => f,
            };
            let dvx = _mm256_sub_pd(p.vx, _mm256_loadu_pd(self.pvx.add(j)));
            let dvy = _mm256_sub_pd(p.vy, _mm256_loadu_pd(self.pvy.add(j)));
            let pair = Pair {
                f: V4(f),
                // w = F vol_i vol_j: the pair's common factor, the same on both sides
                w: V4(_mm256_mul_pd(
                    _mm256_mul_pd(f, _mm256_loadu_pd(self.pvol.add(j))),
                    p.vol,
                )),
                r2: V4(r2),
                psum: V4(_mm256_add_pd(p.p, _mm256_loadu_pd(self.pp.add(j)))),
                dvdx: V4(_mm256_fmadd_pd(dvy, dy, _mm256_mul_pd(dvx, dx))),
                rho_i: V4(p.vrho),
                rho_j: V4(if T::RHO {
                    _mm256_loadu_pd(self.prho.add(j))
                } else {
                    _mm256_setzero_pd()
                }),
                dh: V4(if T::HYDROSTATIC {
                    _mm256_fmadd_pd(self.hy, dy, _mm256_mul_pd(self.hx, dx))
                } else {
                    _mm256_setzero_pd()
                }),
            };
            let t = pair::terms::<T, V4>(&self.consts, &pair);
            let (q, lam) = (t.q.0, t.lam.0);
            // the laminar term's velocity difference (no-slip ghosts: 2 U − u)
            let (dvvx, dvvy) = if T::LAMINAR {
                (
                    _mm256_sub_pd(p.vvx, _mm256_loadu_pd(self.pvvx.add(j))),
                    _mm256_sub_pd(p.vvy, _mm256_loadu_pd(self.pvvy.add(j))),
                )
            } else {
                (dvx, dvy)
            };
            if OWN {
                p.sax = _mm256_fmadd_pd(q, dx, p.sax);
                p.say = _mm256_fmadd_pd(q, dy, p.say);
                if T::LAMINAR {
                    p.sax = _mm256_fnmadd_pd(lam, dvvx, p.sax);
                    p.say = _mm256_fnmadd_pd(lam, dvvy, p.say);
                }
                p.sc = pair::own_continuity::<T, V4>(&pair, &t, V4(p.sc)).0;
                if T::SHIFTING {
                    p.ssx = pair::shift_own(&pair, V4(dx), V4(p.ssx)).0;
                    p.ssy = pair::shift_own(&pair, V4(dy), V4(p.ssy)).0;
                }
                cnt += (m as u32).count_ones();
            }
            if SCAT {
                let c = pair::neighbour_continuity::<T, V4>(&pair, &t).0;
                // j's momentum sum: -(q r_ij - λ u_ij), in the portable loop's order
                let upd = |o: __m256d, d: __m256d, dv: __m256d| {
                    let o = _mm256_fnmadd_pd(q, d, o);
                    if T::LAMINAR {
                        _mm256_fmadd_pd(lam, dv, o)
                    } else {
                        o
                    }
                };
                let (ox, oy, oc) = (self.mx.add(j), self.my.add(j), self.mc.add(j));
                if FULL {
                    _mm256_storeu_pd(ox, upd(_mm256_loadu_pd(ox), dx, dvvx));
                    _mm256_storeu_pd(oy, upd(_mm256_loadu_pd(oy), dy, dvvy));
                    _mm256_storeu_pd(oc, _mm256_add_pd(_mm256_loadu_pd(oc), c));
                    if T::SHIFTING {
                        let (sx, sy) = (self.msx.add(j), self.msy.add(j));
                        let nx = pair::shift_neighbour(&pair, V4(dx), V4(_mm256_loadu_pd(sx)));
                        let ny = pair::shift_neighbour(&pair, V4(dy), V4(_mm256_loadu_pd(sy)));
                        _mm256_storeu_pd(sx, nx.0);
                        _mm256_storeu_pd(sy, ny.0);
                    }
                } else {
                    // the last, partial group: never touch slots past the range
                    // (they may belong to another task)
                    let vm = _mm256_castpd_si256(valid);
                    let lx = _mm256_maskload_pd(ox, vm);
                    let ly = _mm256_maskload_pd(oy, vm);
                    let lc = _mm256_maskload_pd(oc, vm);
                    _mm256_maskstore_pd(ox, vm, upd(lx, dx, dvvx));
                    _mm256_maskstore_pd(oy, vm, upd(ly, dy, dvvy));
                    _mm256_maskstore_pd(oc, vm, _mm256_add_pd(lc, c));
                    if T::SHIFTING {
                        let (sx, sy) = (self.msx.add(j), self.msy.add(j));
                        let nx =
                            pair::shift_neighbour(&pair, V4(dx), V4(_mm256_maskload_pd(sx, vm)));
                        let ny =
                            pair::shift_neighbour(&pair, V4(dy), V4(_mm256_maskload_pd(sy, vm)));
                        _mm256_maskstore_pd(sx, vm, nx.0);
                        _mm256_maskstore_pd(sy, vm, ny.0);
                    }
                }
                // owned neighbours j count this pair on their side
                let ord = _mm_loadu_si128(self.order.add(j) as *const __m128i);
                let own_j = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(self.vnf, ord)));
                cnt += ((own_j & m) as u32).count_ones();
            }
        }
        cnt
    }

    #[inline(always)]
    unsafe fn row_impl<const OWN: bool, const SCAT: bool>(
        &mut self,
        p: &mut Pass,
        a: usize,
        b: usize,
    ) -> u64 {
        let mut cnt = 0u32;
        let mut j = a;
        let all = self.masks[LANES];
        unsafe {
            // a pass near a plate has its own loop: the visibility test's calls would
            // otherwise make every pass keep its vectors in memory
            if T::PLATES && p.near {
                while j + LANES <= b {
                    cnt += self.group::<OWN, SCAT, true, true>(p, j, all);
                    j += LANES;
                }
                if j < b {
                    cnt += self.group::<OWN, SCAT, false, true>(p, j, self.masks[b - j]);
                }
            } else {
                while j + LANES <= b {
                    cnt += self.group::<OWN, SCAT, true, false>(p, j, all);
                    j += LANES;
                }
                if j < b {
                    cnt += self.group::<OWN, SCAT, false, false>(p, j, self.masks[b - j]);
                }
            }
        }
        cnt as u64
    }
}

impl<T: Terms> PairRows for Avx<'_, T> {
    type Pass = Pass;

    #[inline(always)]
    fn zero(&mut self, a: usize, b: usize) {
        for s in a..b {
            // SAFETY: slots a..b belong to this task.
            unsafe {
                *self.mx.add(s) = 0.0;
                *self.my.add(s) = 0.0;
                *self.mc.add(s) = 0.0;
                if T::SHIFTING {
                    *self.msx.add(s) = 0.0;
                    *self.msy.add(s) = 0.0;
                }
            }
        }
    }

    #[inline(always)]
    fn begin(&self, i: usize, own: bool) -> Pass {
        // SAFETY: i is a packed slot; AVX is enabled in the caller.
        unsafe {
            let rho = if T::RHO {
                *self.prho.add(i)
            } else if own {
                self.rho_own[self.order_slice[i] as usize]
            } else {
                0.0
            };
            Pass {
                i,
                near: T::PLATES && self.nb.tags[i] != 0,
                rho,
                x: _mm256_set1_pd(*self.px.add(i)),
                y: _mm256_set1_pd(*self.py.add(i)),
                vx: _mm256_set1_pd(*self.pvx.add(i)),
                vy: _mm256_set1_pd(*self.pvy.add(i)),
                vvx: if T::LAMINAR {
                    _mm256_set1_pd(*self.pvvx.add(i))
                } else {
                    _mm256_setzero_pd()
                },
                vvy: if T::LAMINAR {
                    _mm256_set1_pd(*self.pvvy.add(i))
                } else {
                    _mm256_setzero_pd()
                },
                p: _mm256_set1_pd(*self.pp.add(i)),
                vol: _mm256_set1_pd(*self.pvol.add(i)),
                vrho: _mm256_set1_pd(rho),
                sax: _mm256_setzero_pd(),
                say: _mm256_setzero_pd(),
                sc: _mm256_setzero_pd(),
                ssx: _mm256_setzero_pd(),
                ssy: _mm256_setzero_pd(),
            }
        }
    }

    #[inline(always)]
    fn row(&mut self, p: &mut Pass, a: usize, b: usize, own: bool, scatter: bool) -> u64 {
        // SAFETY: AVX2/FMA are enabled in `run`, the only caller; a..b are packed slots
        // after p.i, and scatter is set only for slots of this task.
        unsafe {
            match (own, scatter) {
                (true, true) => self.row_impl::<true, true>(p, a, b),
                (true, false) => self.row_impl::<true, false>(p, a, b),
                (false, true) => self.row_impl::<false, true>(p, a, b),
                (false, false) => 0,
            }
        }
    }

    #[inline(always)]
    fn finish(&mut self, p: Pass) {
        let i = p.i;
        // SAFETY: i is an owned slot of this task.
        unsafe {
            let mx = *self.mx.add(i) + hsum(p.sax);
            let my = *self.my.add(i) + hsum(p.say);
            *self.mx.add(i) = self.gravity[0] - mx * self.inv_mass;
            *self.my.add(i) = self.gravity[1] - my * self.inv_mass;
            let c = *self.mc.add(i) + hsum(p.sc);
            let vol = *self.pvol.add(i);
            *self.mc.add(i) = pair::density_rate::<T>(c, p.rho, vol);
            if T::SHIFTING {
                *self.msx.add(i) = (*self.msx.add(i) + hsum(p.ssx)) / vol;
                *self.msy.add(i) = (*self.msy.add(i) + hsum(p.ssy)) / vol;
            }
        }
    }
}
