//! The material law as update coefficients, and the lattice update of one internal step.
//!
//! Both characteristic pairs `(p, q) = (a, S)` and `(v, sigma)` obey the same linear system
//! `p_t = q_x / rho`, `p_x = q_t / E + mu q`, so one update serves both. Integrating the
//! compatibility relations along the two characteristics from `(i - 1, n)` and `(i + 1, n)` to
//! `(i, n + 1)` with the trapezoidal rule for the source term `c mu q` gives, with
//! `Z = rho c` and `k = mu dx / 2`,
//!
//! ```text
//!   p' + q'/Z = p[i+1] + q[i+1]/Z - k (q[i+1] + q')      (dx/dt = -c)
//!   p' - q'/Z = p[i-1] - q[i-1]/Z + k (q[i-1] + q')      (dx/dt = +c)
//! ```
//!
//! and solved for the new node:
//!
//! ```text
//!   p' = (p[i+1] + p[i-1]) / 2 + alpha (q[i+1] - q[i-1]),   alpha = (1/Z - k) / 2
//!   q' = beta (p[i+1] - p[i-1]) + gamma (q[i+1] + q[i-1]),  beta  = 1 / (2 (1/Z + k))
//!                                                            gamma = (1/Z - k) beta
//! ```
//!
//! For `k = 0` (elastic) this is the exact shift of the Riemann invariants `p -+ q/Z`; for
//! `k > 0` it is second order. The velocity pair is carried relative to the base,
//! `w = v - V(t)`: both invariants then lose the base's velocity increment `dV` over the step,
//! which subtracts `dV` from `p'` and leaves `q'` unchanged (the base value is `w = 0`, and its
//! stress comes from `base_q(dV, w[1], sigma[1])`). The boundaries use the one characteristic that reaches them:
//! the base takes `p` from the input and `q' = 2 beta (p[1] - p') + 2 gamma q[1]`; the free head
//! takes `q' = 0` and `p' = p[N-1] - 2 alpha q[N-1]`.
//!
//! The most compressive stress (with its node) and the most tensile stress are tracked in the
//! same pass as the update. No fused multiply-add is used anywhere: the portable path and the AVX2
//! path (explicit intrinsics, chosen at run time) execute the same IEEE operations in the same
//! order on every node and give bit-identical results.

/// Update coefficients of one internal step, derived from the material law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Coeffs {
    pub alpha: f64,
    pub beta: f64,
    pub gamma: f64,
}

impl Coeffs {
    /// Coefficients of the Maxwell law (`mu = 0` gives the elastic rod) on a grid of spacing `dx`.
    pub fn maxwell(impedance: f64, mu: f64, dx: f64) -> Coeffs {
        let inv_z = 1.0 / impedance;
        let k = 0.5 * mu * dx;
        let beta = 1.0 / (2.0 * (inv_z + k));
        Coeffs {
            alpha: 0.5 * (inv_z - k),
            beta,
            gamma: (inv_z - k) * beta,
        }
    }

    /// New `p` at an interior node from its neighbours at the previous grid time.
    #[inline(always)]
    pub fn interior_p(&self, pl: f64, pr: f64, ql: f64, qr: f64) -> f64 {
        0.5 * (pr + pl) + self.alpha * (qr - ql)
    }

    /// New `q` at an interior node from its neighbours at the previous grid time.
    #[inline(always)]
    pub fn interior_q(&self, pl: f64, pr: f64, ql: f64, qr: f64) -> f64 {
        self.beta * (pr - pl) + self.gamma * (qr + ql)
    }

    /// New `q` at the base, where `p` is prescribed, from node 1 at the previous grid time.
    #[inline(always)]
    pub fn base_q(&self, p_base: f64, p1: f64, q1: f64) -> f64 {
        2.0 * self.beta * (p1 - p_base) + 2.0 * self.gamma * q1
    }

    /// New `p` at the free head (`q = 0`), from node `N - 1` at the previous grid time.
    #[inline(always)]
    pub fn head_p(&self, p_prev: f64, q_prev: f64) -> f64 {
        p_prev - 2.0 * self.alpha * q_prev
    }
}

/// The nodal values of both characteristic pairs at one grid time (`N + 1` nodes each).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Lattice {
    /// Acceleration `a`.
    pub a: Vec<f64>,
    /// Stress rate `S = sigma_t`.
    pub s: Vec<f64>,
    /// Velocity relative to the base, `w = v - v(0)`. Under a sustained input the absolute
    /// velocity grows without bound while the stresses stay bounded; carrying `w` keeps the
    /// stresses (differences of velocities) free of the cancellation that absolute velocities
    /// would cause after a few seconds.
    pub w: Vec<f64>,
    /// Stress `sigma`.
    pub sig: Vec<f64>,
}

impl Lattice {
    pub fn at_rest(nodes: usize) -> Lattice {
        Lattice {
            a: vec![0.0; nodes],
            s: vec![0.0; nodes],
            w: vec![0.0; nodes],
            sig: vec![0.0; nodes],
        }
    }

    pub fn fill_rest(&mut self) {
        for x in [&mut self.a, &mut self.s, &mut self.w, &mut self.sig] {
            x.fill(0.0);
        }
    }

    /// Copies `other` into `self`, reusing the allocation when the sizes agree.
    pub fn copy_from(&mut self, other: &Lattice) {
        for (dst, src) in [
            (&mut self.a, &other.a),
            (&mut self.s, &other.s),
            (&mut self.w, &other.w),
            (&mut self.sig, &other.sig),
        ] {
            dst.clear();
            dst.extend_from_slice(src);
        }
    }

    /// Whether every value is finite (once per communication step, so it must be cheap).
    pub fn is_finite(&self, kernel: Kernel) -> bool {
        match kernel {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 if std::arch::is_x86_feature_detected!("avx2") => {
                // SAFETY: the CPU was just checked to support AVX2, the only feature enabled.
                unsafe { self.is_finite_avx2() }
            }
            _ => self.is_finite_portable(),
        }
    }

    /// An integer or-fold over the exponent bits without early exit, so that it vectorises.
    #[inline(always)]
    fn is_finite_portable(&self) -> bool {
        const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
        let flags = |x: &[f64]| {
            x.iter().fold(0u64, |acc, y| {
                acc | u64::from(y.to_bits() & EXPONENT == EXPONENT)
            })
        };
        (flags(&self.a) | flags(&self.s) | flags(&self.w) | flags(&self.sig)) == 0
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn is_finite_avx2(&self) -> bool {
        self.is_finite_portable()
    }
}

/// Stress extremes over the nodes of one grid time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Extremes {
    /// Most compressive (most negative) stress.
    pub min: f64,
    /// Its node (the first one on a tie).
    pub min_node: usize,
    /// Most tensile stress.
    pub max: f64,
}

/// Which compiled variant of the lattice update runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Baseline x86-64 (SSE2) or whatever the target offers by default.
    Portable,
    /// The same code compiled with AVX2 enabled (no FMA), chosen when the CPU has it.
    Avx2,
}

impl Kernel {
    /// The fastest variant this CPU runs.
    pub fn detect() -> Kernel {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                return Kernel::Avx2;
            }
        }
        Kernel::Portable
    }
}

/// Advances the lattice in place by one internal step: `base_a` is the input at the new grid
/// time, `dv` the base velocity's increment over the step. Updating in place (each node's old value is read before it is overwritten) halves the
/// working set, so the whole lattice of N = 1000 stays in the level-1 cache.
pub(crate) fn step(
    kernel: Kernel,
    c: &Coeffs,
    lat: &mut Lattice,
    base_a: f64,
    dv: f64,
) -> Extremes {
    match kernel {
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2 if std::arch::is_x86_feature_detected!("avx2") => {
            // SAFETY: the CPU was just checked to support AVX2, the only feature these enable.
            unsafe { avx2::advance_both(c, lat, base_a, dv) }
        }
        _ => {
            advance_pair::<false>(c, &mut lat.a, &mut lat.s, base_a, 0.0);
            advance_pair::<true>(c, &mut lat.w, &mut lat.sig, 0.0, dv)
        }
    }
}

/// Folds one more node into the extremes; strict comparisons keep the first node on ties.
#[inline(always)]
fn track(ext: &mut Extremes, q: f64, node: usize) {
    if q < ext.min {
        ext.min = q;
        ext.min_node = node;
    }
    if q > ext.max {
        ext.max = q;
    }
}

/// The boundary nodes' new values, from the old values next to them (read before the sweep):
/// `p = base` at the base, a free head, and every new `p` lowered by `shift`.
#[inline(always)]
fn boundaries(
    c: &Coeffs,
    p: &mut [f64],
    q: &mut [f64],
    (base, shift): (f64, f64),
    old1: (f64, f64),
    oldn1: (f64, f64),
) {
    let n = p.len() - 1;
    p[0] = base;
    q[0] = c.base_q(base + shift, old1.0, old1.1);
    p[n] = c.head_p(oldn1.0, oldn1.1) - shift;
    q[n] = 0.0;
}

/// Advances one pair `(p, q)` in place; with `TRACK` also returns the extremes of the new `q`.
/// Portable variant: one scan, carrying the left neighbour's old value in a register.
#[inline(always)]
fn advance_pair<const TRACK: bool>(
    c: &Coeffs,
    p: &mut [f64],
    q: &mut [f64],
    base: f64,
    shift: f64,
) -> Extremes {
    let n = p.len() - 1;
    let (old1, oldn1) = ((p[1], q[1]), (p[n - 1], q[n - 1]));
    let mut ext = Extremes {
        min: f64::INFINITY,
        min_node: 0,
        max: f64::NEG_INFINITY,
    };
    if TRACK {
        // Node order base, interior, head: the first node wins ties, as in the AVX2 variant.
        track(&mut ext, c.base_q(base + shift, old1.0, old1.1), 0);
    }
    let mut left = (p[0], q[0]);
    for i in 1..n {
        let (pl, ql) = left;
        let (pr, qr) = (p[i + 1], q[i + 1]);
        left = (p[i], q[i]);
        let qv = c.interior_q(pl, pr, ql, qr);
        p[i] = c.interior_p(pl, pr, ql, qr) - shift;
        q[i] = qv;
        if TRACK {
            track(&mut ext, qv, i);
        }
    }
    boundaries(c, p, q, (base, shift), old1, oldn1);
    if TRACK {
        track(&mut ext, q[n], n);
    }
    ext
}

/// The AVX2 variant: four nodes per instruction, the same operations in the same order as the
/// portable variant (no FMA), and the extremes tracked per lane in the same pass, with the first
/// node kept on ties, so both variants return identical bits.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{boundaries, track, Coeffs, Extremes, Lattice};
    use std::arch::x86_64::*;

    const LANES: usize = 4;

    /// Per-lane running minimum (with the group it came from) and maximum.
    #[derive(Clone, Copy)]
    struct Acc {
        min: __m256d,
        grp: __m256d,
        max: __m256d,
    }

    impl Acc {
        #[target_feature(enable = "avx2")]
        fn new() -> Acc {
            Acc {
                min: _mm256_set1_pd(f64::INFINITY),
                grp: _mm256_setzero_pd(),
                max: _mm256_set1_pd(f64::NEG_INFINITY),
            }
        }

        /// Strict comparisons, as in the portable scan: a later equal value never replaces.
        /// (`min_pd(q, m)` is `q < m ? q : m` and `max_pd(q, m)` is `q > m ? q : m`.)
        #[target_feature(enable = "avx2")]
        #[inline]
        fn fold(&mut self, q: __m256d, group: __m256d) {
            let less = _mm256_cmp_pd::<_CMP_LT_OQ>(q, self.min);
            self.grp = _mm256_blendv_pd(self.grp, group, less);
            self.min = _mm256_min_pd(q, self.min);
            self.max = _mm256_max_pd(q, self.max);
        }

        /// Folds the lanes into `ext`; of equal minima the lowest node wins.
        #[target_feature(enable = "avx2")]
        fn reduce(&self, ext: &mut Extremes) {
            let (mut mins, mut grps, mut maxs) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            // SAFETY: each array holds exactly four f64, the width of one unaligned store.
            unsafe {
                _mm256_storeu_pd(mins.as_mut_ptr(), self.min);
                _mm256_storeu_pd(grps.as_mut_ptr(), self.grp);
                _mm256_storeu_pd(maxs.as_mut_ptr(), self.max);
            }
            for l in 0..LANES {
                let node = 1 + grps[l] as usize * LANES + l;
                if mins[l] < ext.min || (mins[l] == ext.min && node < ext.min_node) {
                    ext.min = mins[l];
                    ext.min_node = node;
                }
                if maxs[l] > ext.max {
                    ext.max = maxs[l];
                }
            }
        }
    }

    /// Old values that the scalar tail needs (nodes `from ..= n`), saved before the vector
    /// sweep overwrites node `from`.
    struct Tail {
        from: usize,
        p: [f64; LANES + 2],
        q: [f64; LANES + 2],
    }

    impl Tail {
        fn save(p: &[f64], q: &[f64], from: usize) -> Tail {
            let mut t = Tail {
                from,
                p: [0.0; LANES + 2],
                q: [0.0; LANES + 2],
            };
            for (k, i) in (from..p.len()).enumerate() {
                t.p[k] = p[i];
                t.q[k] = q[i];
            }
            t
        }

        /// Updates the interior nodes after the vector groups, tracking them if asked.
        fn finish(
            &self,
            c: &Coeffs,
            p: &mut [f64],
            q: &mut [f64],
            shift: f64,
            ext: Option<&mut Extremes>,
        ) {
            let n = p.len() - 1;
            let mut ext = ext;
            for i in self.from + 1..n {
                let k = i - self.from;
                let (pl, pr) = (self.p[k - 1], self.p[k + 1]);
                let (ql, qr) = (self.q[k - 1], self.q[k + 1]);
                let qv = c.interior_q(pl, pr, ql, qr);
                p[i] = c.interior_p(pl, pr, ql, qr) - shift;
                q[i] = qv;
                if let Some(e) = ext.as_deref_mut() {
                    track(e, qv, i);
                }
            }
        }
    }

    /// The update of four interior nodes from their left and right neighbours, in the order of
    /// [`Coeffs::interior_p`] and [`Coeffs::interior_q`].
    #[target_feature(enable = "avx2")]
    #[inline]
    fn update(
        k: &[__m256d; 4],
        pl: __m256d,
        pr: __m256d,
        ql: __m256d,
        qr: __m256d,
    ) -> (__m256d, __m256d) {
        let [half, alpha, beta, gamma] = *k;
        let pv = _mm256_add_pd(
            _mm256_mul_pd(half, _mm256_add_pd(pr, pl)),
            _mm256_mul_pd(alpha, _mm256_sub_pd(qr, ql)),
        );
        let qv = _mm256_add_pd(
            _mm256_mul_pd(beta, _mm256_sub_pd(pr, pl)),
            _mm256_mul_pd(gamma, _mm256_add_pd(qr, ql)),
        );
        (pv, qv)
    }

    /// Advances both pairs in one sweep: `(a, S)` untracked and `(w, sigma)` with its extremes.
    /// Interleaving the two independent pairs gives the processor two dependency chains per
    /// group.
    #[target_feature(enable = "avx2")]
    pub(super) fn advance_both(c: &Coeffs, lat: &mut Lattice, base_a: f64, dv: f64) -> Extremes {
        let Lattice { a, s, w: v, sig } = lat;
        let n = a.len() - 1;
        assert!(n >= 1 && s.len() == n + 1 && v.len() == n + 1 && sig.len() == n + 1);
        let old_a = ((a[1], s[1]), (a[n - 1], s[n - 1]));
        let old_v = ((v[1], sig[1]), (v[n - 1], sig[n - 1]));
        let m = n - 1; // interior nodes 1 ..= m
        let groups = m / LANES;
        let tail_a = Tail::save(a, s, groups * LANES);
        let tail_v = Tail::save(v, sig, groups * LANES);

        let shift = _mm256_set1_pd(dv);
        let one = _mm256_set1_pd(1.0);
        let k = [
            _mm256_set1_pd(0.5),
            _mm256_set1_pd(c.alpha),
            _mm256_set1_pd(c.beta),
            _mm256_set1_pd(c.gamma),
        ];
        let mut acc = Acc::new();
        // The group index as a vector, for the blend that records where each lane's minimum is.
        let mut gvec = _mm256_setzero_pd();
        if groups > 0 {
            let (ap, sp) = (a.as_mut_ptr(), s.as_mut_ptr());
            let (vp, gp) = (v.as_mut_ptr(), sig.as_mut_ptr());
            // SAFETY: group g reads nodes 4g + 2 ..= 4g + 5 and, when a group g + 1 exists,
            // 4g + 4 ..= 4g + 7 (then g + 1 < groups = m / 4, so 4g + 7 < m), and writes nodes
            // 4g + 1 ..= 4g + 4; with g < groups every index is <= m + 1 = n, inside all four
            // slices of length n + 1 (checked above), which are distinct allocations. Both loads
            // come before group g's store overwrites nodes 4g + 1 ..= 4g + 4, so every update
            // reads old values only, as the portable scan does.
            unsafe {
                let mut al = _mm256_loadu_pd(ap);
                let mut sl = _mm256_loadu_pd(sp);
                let mut vl = _mm256_loadu_pd(vp);
                let mut gl = _mm256_loadu_pd(gp);
                // One group: loads its right neighbours and (when `$next`) the next group's left
                // neighbours before storing, then folds the new stresses into the extremes.
                macro_rules! group {
                    ($g:expr, $next:expr) => {{
                        let i = $g * LANES;
                        let ar = _mm256_loadu_pd(ap.add(i + 2));
                        let sr = _mm256_loadu_pd(sp.add(i + 2));
                        let vr = _mm256_loadu_pd(vp.add(i + 2));
                        let gr = _mm256_loadu_pd(gp.add(i + 2));
                        let next = if $next {
                            (
                                _mm256_loadu_pd(ap.add(i + LANES)),
                                _mm256_loadu_pd(sp.add(i + LANES)),
                                _mm256_loadu_pd(vp.add(i + LANES)),
                                _mm256_loadu_pd(gp.add(i + LANES)),
                            )
                        } else {
                            (al, sl, vl, gl)
                        };
                        // The acceleration pair has no shift: `x - 0.0 == x` for every x, so
                        // skipping it matches the portable variant's subtraction bit for bit.
                        let (anew, snew) = update(&k, al, ar, sl, sr);
                        let (vnew, gnew) = update(&k, vl, vr, gl, gr);
                        let vnew = _mm256_sub_pd(vnew, shift);
                        _mm256_storeu_pd(ap.add(i + 1), anew);
                        _mm256_storeu_pd(sp.add(i + 1), snew);
                        _mm256_storeu_pd(vp.add(i + 1), vnew);
                        _mm256_storeu_pd(gp.add(i + 1), gnew);
                        acc.fold(gnew, gvec);
                        gvec = _mm256_add_pd(gvec, one);
                        (al, sl, vl, gl) = next;
                    }};
                }
                // Every group but the last loads the next group's left neighbours.
                for g in 0..groups - 1 {
                    group!(g, true);
                }
                group!(groups - 1, false);
                // The carried neighbours and index of a group that does not exist.
                let _ = (al, sl, vl, gl, gvec);
            }
        }
        tail_a.finish(c, a, s, 0.0, None);
        let mut ext = Extremes {
            min: f64::INFINITY,
            min_node: 0,
            max: f64::NEG_INFINITY,
        };
        track(&mut ext, c.base_q(dv, old_v.0 .0, old_v.0 .1), 0);
        tail_v.finish(c, v, sig, dv, Some(&mut ext));
        boundaries(c, a, s, (base_a, 0.0), old_a.0, old_a.1);
        boundaries(c, v, sig, (0.0, dv), old_v.0, old_v.1);
        // Ties between lanes and the nodes tracked so far go to the lower node.
        if groups > 0 {
            acc.reduce(&mut ext);
        }
        track(&mut ext, sig[n], n);
        ext
    }
}
