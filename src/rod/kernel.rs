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
//! `k > 0` it is second order. The boundaries use the one characteristic that reaches them:
//! the base takes `p` from the input and `q' = 2 beta (p[1] - p') + 2 gamma q[1]`; the free head
//! takes `q' = 0` and `p' = p[N-1] - 2 alpha q[N-1]`.
//!
//! The loops are written over fixed-width lane groups so that the compiler vectorises them, and
//! the most compressive stress (with its node) and the most tensile stress are tracked in the same
//! pass. No fused multiply-add is used anywhere: the portable (SSE2) path and the AVX2 path, chosen
//! at run time, execute the same IEEE operations in the same order and give bit-identical results.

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
    /// Velocity `v`.
    pub v: Vec<f64>,
    /// Stress `sigma`.
    pub sig: Vec<f64>,
}

impl Lattice {
    pub fn at_rest(nodes: usize) -> Lattice {
        Lattice {
            a: vec![0.0; nodes],
            s: vec![0.0; nodes],
            v: vec![0.0; nodes],
            sig: vec![0.0; nodes],
        }
    }

    pub fn fill_rest(&mut self) {
        for x in [&mut self.a, &mut self.s, &mut self.v, &mut self.sig] {
            x.fill(0.0);
        }
    }

    /// Copies `other` into `self`, reusing the allocation when the sizes agree.
    pub fn copy_from(&mut self, other: &Lattice) {
        for (dst, src) in [
            (&mut self.a, &other.a),
            (&mut self.s, &other.s),
            (&mut self.v, &other.v),
            (&mut self.sig, &other.sig),
        ] {
            dst.clear();
            dst.extend_from_slice(src);
        }
    }

    pub fn is_finite(&self) -> bool {
        [&self.a, &self.s, &self.v, &self.sig]
            .iter()
            .all(|x| x.iter().all(|y| y.is_finite()))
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

/// Advances `old` by one internal step into `new`, with the base values of the new grid time.
pub(crate) fn step(
    kernel: Kernel,
    c: &Coeffs,
    old: &Lattice,
    new: &mut Lattice,
    base_a: f64,
    base_v: f64,
) -> Extremes {
    match kernel {
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2 if std::arch::is_x86_feature_detected!("avx2") => {
            // SAFETY: the CPU was just checked to support AVX2, the only feature `step_avx2` enables.
            unsafe { step_avx2(c, old, new, base_a, base_v) }
        }
        _ => step_generic(c, old, new, base_a, base_v),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn step_avx2(
    c: &Coeffs,
    old: &Lattice,
    new: &mut Lattice,
    base_a: f64,
    base_v: f64,
) -> Extremes {
    step_generic(c, old, new, base_a, base_v)
}

#[inline(always)]
fn step_generic(
    c: &Coeffs,
    old: &Lattice,
    new: &mut Lattice,
    base_a: f64,
    base_v: f64,
) -> Extremes {
    advance_pair::<false>(c, &old.a, &old.s, &mut new.a, &mut new.s, base_a);
    advance_pair::<true>(c, &old.v, &old.sig, &mut new.v, &mut new.sig, base_v)
}

/// Lanes per group in the vectorisable loop. Fixed in the source, not by the instruction set,
/// so that the order of the extreme search (and with it the reported node on ties) is the same
/// on every path.
const LANES: usize = 4;

/// Advances one pair `(p, q)`; with `TRACK` also returns the extremes of the new `q`.
#[inline(always)]
fn advance_pair<const TRACK: bool>(
    c: &Coeffs,
    p: &[f64],
    q: &[f64],
    pn: &mut [f64],
    qn: &mut [f64],
    base: f64,
) -> Extremes {
    let n = p.len() - 1;
    let mut ext = Extremes {
        min: f64::INFINITY,
        min_node: 0,
        max: f64::NEG_INFINITY,
    };

    // Base node first, so that it wins ties in the search below.
    pn[0] = base;
    qn[0] = c.base_q(base, p[1], q[1]);
    if TRACK {
        ext.min = qn[0];
        ext.max = qn[0];
    }

    if n >= 2 {
        let m = n - 1;
        let (pl, pr) = (&p[..m], &p[2..=n]);
        let (ql, qr) = (&q[..m], &q[2..=n]);
        let (pi, qi) = (&mut pn[1..n], &mut qn[1..n]);

        let (pl4, pl_tail) = pl.as_chunks::<LANES>();
        let (pr4, pr_tail) = pr.as_chunks::<LANES>();
        let (ql4, ql_tail) = ql.as_chunks::<LANES>();
        let (qr4, qr_tail) = qr.as_chunks::<LANES>();
        let (pi4, pi_tail) = pi.as_chunks_mut::<LANES>();
        let (qi4, qi_tail) = qi.as_chunks_mut::<LANES>();

        let mut lane_min = [f64::INFINITY; LANES];
        let mut lane_grp = [0usize; LANES];
        let mut lane_max = [f64::NEG_INFINITY; LANES];
        let groups = pl4
            .iter()
            .zip(pr4)
            .zip(ql4)
            .zip(qr4)
            .zip(pi4.iter_mut())
            .zip(qi4.iter_mut());
        for (grp, (((((pl, pr), ql), qr), po), qo)) in groups.enumerate() {
            for l in 0..LANES {
                let pv = c.interior_p(pl[l], pr[l], ql[l], qr[l]);
                let qv = c.interior_q(pl[l], pr[l], ql[l], qr[l]);
                po[l] = pv;
                qo[l] = qv;
                if TRACK {
                    if qv < lane_min[l] {
                        lane_min[l] = qv;
                        lane_grp[l] = grp;
                    }
                    if qv > lane_max[l] {
                        lane_max[l] = qv;
                    }
                }
            }
        }
        if TRACK {
            for l in 0..LANES {
                let node = 1 + lane_grp[l] * LANES + l;
                if lane_min[l] < ext.min || (lane_min[l] == ext.min && node < ext.min_node) {
                    ext.min = lane_min[l];
                    ext.min_node = node;
                }
                if lane_max[l] > ext.max {
                    ext.max = lane_max[l];
                }
            }
        }

        let done = pl4.len() * LANES;
        let tail = pl_tail
            .iter()
            .zip(pr_tail)
            .zip(ql_tail)
            .zip(qr_tail)
            .zip(pi_tail.iter_mut())
            .zip(qi_tail.iter_mut());
        for (j, (((((&pl, &pr), &ql), &qr), po), qo)) in tail.enumerate() {
            let pv = c.interior_p(pl, pr, ql, qr);
            let qv = c.interior_q(pl, pr, ql, qr);
            *po = pv;
            *qo = qv;
            if TRACK {
                if qv < ext.min {
                    ext.min = qv;
                    ext.min_node = 1 + done + j;
                }
                if qv > ext.max {
                    ext.max = qv;
                }
            }
        }
    }

    pn[n] = c.head_p(p[n - 1], q[n - 1]);
    qn[n] = 0.0;
    if TRACK {
        if 0.0 < ext.min {
            ext.min = 0.0;
            ext.min_node = n;
        }
        if 0.0 > ext.max {
            ext.max = 0.0;
        }
    }
    ext
}
