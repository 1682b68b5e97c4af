//! The 2D pair loop written with AVX2/FMA intrinsics: 4 candidates at a time, partial sums
//! in 4 lanes combined as (l0 + l1) + (l2 + l3) — the same lane order as the portable loop,
//! so each particle's sum runs in a fixed order whatever the thread count.

#![cfg(target_arch = "x86_64")]

use super::{LANES, Neighborhood, PairParams, molteni2009_diffusion, monaghan1992_viscosity};
use crate::kernel::TABLE_INTERVALS;
use crate::neighbors::Vect;
use std::arch::x86_64::*;

#[inline(always)]
unsafe fn hsum(v: __m256d) -> f64 {
    let mut a = [0.0f64; 4];
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
    (a[0] + a[1]) + (a[2] + a[3])
}

/// # Safety
/// The CPU must support AVX2 and FMA; `nb` must be packed with LANES padding slots.
#[target_feature(enable = "avx2,fma,popcnt")]
#[allow(clippy::too_many_arguments)]
pub unsafe fn chunk<const VISC: bool, const DIFF: bool>(
    pp: &PairParams<2>,
    nb: &Neighborhood<2>,
    x: &[Vect<2>],
    v: &[Vect<2>],
    rho: &[f64],
    first: usize,
    ac: &mut [Vect<2>],
    dr: &mut [f64],
) -> u64 {
    debug_assert_eq!(LANES, 4);
    let (tscale, tdata) = pp.table.raw();
    let tbase = tdata as *const f64;
    let h = pp.h;
    let mass = pp.mass;
    let visc_scale = monaghan1992_viscosity::scale(mass, pp.alpha, pp.c0);
    let diff_scale = molteni2009_diffusion::scale(pp.delta, h, pp.c0);
    let px = nb.comp(0).as_ptr();
    let py = nb.comp(1).as_ptr();
    let pvx = nb.comp(2).as_ptr();
    let pvy = nb.comp(3).as_ptr();
    let pvol = nb.comp(4).as_ptr();
    let ppv = nb.comp(5).as_ptr();
    let prho = if VISC || DIFF {
        nb.comp(6).as_ptr()
    } else {
        std::ptr::null()
    };
    let vscale = _mm256_set1_pd(tscale);
    let vmaxt = _mm256_set1_pd(TABLE_INTERVALS as f64);
    let vs2 = _mm256_set1_pd(pp.s2);
    let vzero = _mm256_setzero_pd();
    let vh = _mm256_set1_pd(h);
    let veta2 = _mm256_set1_pd(0.01 * h * h);
    // masks[k]: the first k lanes valid (k = 1..3 for a range's last, partial group)
    let lane_idx = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
    let masks: [__m256d; LANES + 1] =
        std::array::from_fn(|k| _mm256_cmp_pd::<_CMP_LT_OQ>(lane_idx, _mm256_set1_pd(k as f64)));
    let mut pairs = 0u64;
    for (k, (a_out, d_out)) in ac.iter_mut().zip(dr.iter_mut()).enumerate() {
        let i = first + k;
        let rhoi = rho[i];
        let pi = pp.eos.pressure(rhoi);
        let xi = _mm256_set1_pd(x[i][0]);
        let yi = _mm256_set1_pd(x[i][1]);
        let vxi = _mm256_set1_pd(v[i][0]);
        let vyi = _mm256_set1_pd(v[i][1]);
        let vpi = _mm256_set1_pd(pi);
        let vrhoi = _mm256_set1_pd(rhoi);
        let mut sax = vzero;
        let mut say = vzero;
        let mut sd = vzero;
        let mut svx = vzero;
        let mut svy = vzero;
        let mut sdiff = vzero;
        let mut cnt = 0u32;
        let (ranges, nr) = nb.grid.ranges(&x[i]);
        for &(a, b) in &ranges[..nr] {
            let mut j = a;
            while j < b {
                unsafe {
                    let dx = _mm256_sub_pd(xi, _mm256_loadu_pd(px.add(j)));
                    let dy = _mm256_sub_pd(yi, _mm256_loadu_pd(py.add(j)));
                    let r2 = _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx));
                    // lanes past the end of the range contribute nothing
                    let valid = masks[(b - j).min(LANES)];
                    let inside = _mm256_and_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(r2, vs2), valid);
                    let m = _mm256_movemask_pd(inside);
                    if m == 0 {
                        // all four outside the support: their terms are exact zeros, and
                        // adding zeros never changes a sum, so skipping is bit-identical
                        j += LANES;
                        continue;
                    }
                    cnt += (m as u32).count_ones();
                    let t = _mm256_min_pd(_mm256_mul_pd(r2, vscale), vmaxt);
                    let idx = _mm256_cvttpd_epi32(t);
                    let frac = _mm256_sub_pd(t, _mm256_cvtepi32_pd(idx));
                    // four (value, slope) pairs, transposed (faster than gathers on Zen)
                    let i0 = _mm_cvtsi128_si32(idx) as usize;
                    let i1 = _mm_extract_epi32::<1>(idx) as usize;
                    let i2 = _mm_extract_epi32::<2>(idx) as usize;
                    let i3 = _mm_extract_epi32::<3>(idx) as usize;
                    let p0 = _mm_loadu_pd(tbase.add(2 * i0));
                    let p1 = _mm_loadu_pd(tbase.add(2 * i1));
                    let p2 = _mm_loadu_pd(tbase.add(2 * i2));
                    let p3 = _mm_loadu_pd(tbase.add(2 * i3));
                    let lo = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(p0), p2);
                    let hi = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(p1), p3);
                    let ta = _mm256_unpacklo_pd(lo, hi);
                    let tb = _mm256_unpackhi_pd(lo, hi);
                    // masked lanes (past the range, or beyond the support) give exact zeros
                    let f = _mm256_and_pd(_mm256_fmadd_pd(tb, frac, ta), inside);
                    let vol = _mm256_loadu_pd(pvol.add(j));
                    let pv = _mm256_loadu_pd(ppv.add(j));
                    let coef = _mm256_mul_pd(f, _mm256_fmadd_pd(vpi, vol, pv));
                    sax = _mm256_fmadd_pd(coef, dx, sax);
                    say = _mm256_fmadd_pd(coef, dy, say);
                    let dvx = _mm256_sub_pd(vxi, _mm256_loadu_pd(pvx.add(j)));
                    let dvy = _mm256_sub_pd(vyi, _mm256_loadu_pd(pvy.add(j)));
                    let dvdx = _mm256_fmadd_pd(dvy, dy, _mm256_mul_pd(dvx, dx));
                    sd = _mm256_fmadd_pd(_mm256_mul_pd(dvdx, f), vol, sd);
                    let rhoj = if VISC || DIFF {
                        _mm256_loadu_pd(prho.add(j))
                    } else {
                        vzero
                    };
                    if VISC {
                        let den =
                            _mm256_mul_pd(_mm256_add_pd(r2, veta2), _mm256_add_pd(vrhoi, rhoj));
                        let mu = _mm256_div_pd(_mm256_mul_pd(vh, _mm256_min_pd(dvdx, vzero)), den);
                        let cv = _mm256_mul_pd(f, mu);
                        svx = _mm256_fmadd_pd(cv, dx, svx);
                        svy = _mm256_fmadd_pd(cv, dy, svy);
                    }
                    if DIFF {
                        let t = _mm256_mul_pd(_mm256_sub_pd(rhoj, vrhoi), _mm256_mul_pd(f, vol));
                        sdiff = _mm256_add_pd(sdiff, t);
                    }
                }
                j += LANES;
            }
        }
        let mut ai = pp.gravity;
        unsafe {
            ai[0] -= hsum(sax) / rhoi;
            ai[1] -= hsum(say) / rhoi;
            if VISC {
                ai[0] += hsum(svx) * visc_scale;
                ai[1] += hsum(svy) * visc_scale;
            }
            let mut di = rhoi * hsum(sd);
            if DIFF {
                di += diff_scale * hsum(sdiff);
            }
            *d_out = di;
        }
        *a_out = ai;
        pairs += cnt.saturating_sub(1) as u64;
    }
    pairs
}
