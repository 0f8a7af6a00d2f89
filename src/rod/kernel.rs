//! The lattice update of one internal step, for every material law.
//!
//! Both characteristic pairs `(p, q) = (a, S)` and `(v, sigma)` obey the same linear system, so
//! one update serves both. The laws ([`super::law`]) give the update coefficients: the Maxwell
//! and elastic rods are a pure transport of the node variables `u = p + r q`, `d = p - r q`
//! (four operations per node and pair); the standard linear solid adds a memory field `w` per
//! node and two passes (what each node sends, then what each node keeps). The boundaries are
//! closed in scalar code by [`super::closure`].
//!
//! ```text
//!   t_{n+1}   d'u'    d'u'    d'u'        u' of node i comes from node i+1 (leftward),
//!              \ /     \ /     \ /        d' of node i from node i-1 (rightward),
//!               X       X       X         w' of node i from node i (the particle path)
//!              / \     / \     / \
//!   t_n       u d     u d     u d
//!            i-1      i      i+1
//! ```
//!
//! The velocity pair is carried relative to the base, `w = v - V(t)`: the base's velocity
//! increment `dV` over the step is subtracted from every new `p`, that is from both `u'` and `d'`
//! (`q'` and the memory are unchanged).
//!
//! The update is out of place (old lattice to new), so the lattice at the start of a
//! communication step stays intact for a rollback without a copy. The smallest stress and the
//! smallest total strain of the old lattice come out of the same sweep (`beta > 0`, so the
//! smallest `u - d` gives the stress).
//!
//! # Cost
//!
//! Counted in vector operations per four nodes and internal step (AVX2, loads and stores
//! included): the transport laws' acceleration pair takes 8 (two loads, four arithmetic, two
//! stores); their velocity pair 12 more with the shift and the stress minimum; the Maxwell rod's
//! viscous-strain field 6 on top (its load, renewal and store, the strain and its minimum: the
//! total strain depends on the node's stress history, so it is a field, renewed at every node
//! and step). The standard linear solid's two passes take 27 for the acceleration pair and 34
//! for the velocity pair (three fields read and written twice, the memory's share and renewal,
//! the strain): about 2.3 times the Maxwell rod's 26. One pass per step, which would keep the
//! arrivals in registers, still reads and writes three fields and needs at least 13 arithmetic
//! operations a pair: about 43 against 26, 1.65 times. Each step also has a fixed part (the
//! closures, the hooks, the peaks' bookkeeping: some 380 instructions for the Maxwell rod),
//! which weighs at N = 100 and not at N = 1000.
//!
//! One internal step multiplies the largest `|u|`, `|d|`, `|w|` of a pair by at most the law's
//! `growth` (1 for the transport laws, whose update is a convex combination) and adds at most
//! `inject |g|` (the acceleration pair, base input `g`) or `|dV|` (the velocity pair), up to
//! rounding. The rod keeps that bound and checks it before a step instead of looking for non-finite values after
//! it; only when the bound gets near overflow does it run [`finish`], which checks the lattices
//! themselves.
//!
//! Two variants run the update, chosen at run time: portable Rust for baseline x86-64 (the
//! reference) and explicit AVX2 for CPUs that have it. Rust never contracts to fused
//! multiply-adds, so both execute the same IEEE operations on every element in the same order
//! and give identical bits (tested for every remainder of the vector chunks).

use super::closure::{self, Head};
use super::law::{maxwell, sls, Coeffs, Memory, Strain};

mod cross;
pub(crate) use cross::{cross_steps, cross_track};

/// The node variables of one characteristic pair at one grid time (`N + 1` nodes each): of the
/// acceleration pair `(a, S)`, or of the velocity pair `(w, sigma)` with `w = v - v(0)` the
/// velocity relative to the base. (Under a sustained input the absolute velocity grows without
/// bound while the stresses stay bounded; carrying `w` keeps the stresses, differences of these,
/// free of the cancellation that absolute velocities would cause after a few seconds.)
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Pair {
    /// `p + r q`.
    pub u: Vec<f64>,
    /// `p - r q`.
    pub d: Vec<f64>,
    /// The memory `r m` of the laws that have one (empty for the others).
    pub w: Vec<f64>,
    /// The Maxwell rod's viscous strain field `f` (velocity pair only, else empty; see
    /// [`super::law::maxwell`]).
    pub f: Vec<f64>,
}

impl Pair {
    /// A pair at rest, with a memory field when `memory` and a viscous-strain field when
    /// `viscous`.
    pub fn at_rest(nodes: usize, memory: bool, viscous: bool) -> Pair {
        let field = |on: bool| vec![0.0; if on { nodes } else { 0 }];
        Pair {
            u: vec![0.0; nodes],
            d: vec![0.0; nodes],
            w: field(memory),
            f: field(viscous),
        }
    }

    pub fn fill_rest(&mut self) {
        for f in self.fields_mut() {
            f.fill(0.0);
        }
    }

    /// Every field, in the order of the FMU state.
    pub fn fields(&self) -> [&[f64]; 4] {
        [&self.u, &self.d, &self.w, &self.f]
    }

    /// Every field, mutable.
    pub fn fields_mut(&mut self) -> [&mut Vec<f64>; 4] {
        [&mut self.u, &mut self.d, &mut self.w, &mut self.f]
    }

    /// Whether every value is finite (for decoded states; the step keeps a bound instead).
    pub fn is_finite(&self) -> bool {
        self.fields()
            .iter()
            .all(|f| f.iter().all(|x| x.is_finite()))
    }

    /// The largest `|u|`, `|d|`, `|w|`.
    pub fn max_abs(&self) -> f64 {
        self.fields()
            .iter()
            .flat_map(|f| f.iter())
            .fold(0.0, |m: f64, x| m.max(x.abs()))
    }

    /// Re-expresses the pair for other coefficients (a changed viscosity): through `(p, q)` and
    /// the memory `m = w / r`.
    pub fn convert(&mut self, from: &Coeffs, to: &Coeffs) {
        // The viscous-strain field keeps eps = f + (ce / beta) s.
        let per_stress = |c: &Coeffs| match c.strain {
            Strain::Viscous { ce, .. } => ce / c.beta,
            _ => 0.0,
        };
        let df = per_stress(from) - per_stress(to);
        for (i, f) in self.f.iter_mut().enumerate() {
            *f += df * from.q(self.u[i], self.d[i]);
        }
        for (u, d) in self.u.iter_mut().zip(self.d.iter_mut()) {
            let (p, q) = (from.p(*u, *d), from.q(*u, *d));
            (*u, *d) = (p + to.r * q, p - to.r * q);
        }
        for w in self.w.iter_mut() {
            *w = to.r * (*w / from.r);
        }
    }

    /// The smallest `u - d` (of `q / beta`) over the nodes.
    pub fn min_difference(&self) -> f64 {
        let mut min = f64::INFINITY;
        for (u, d) in self.u.iter().zip(&self.d) {
            let x = u - d;
            min = if x < min { x } else { min };
        }
        min
    }
}

impl Coeffs {
    /// The `u'` that node `i` (`< N`) of `lat` receives in the next internal step, before the
    /// velocity shift.
    #[inline(always)]
    pub fn next_u(&self, lat: &Pair, i: usize) -> f64 {
        let (u, d) = (lat.u[i + 1], lat.d[i + 1]);
        match &self.mem {
            None => maxwell::leftward(self.e, u, d),
            Some(m) => {
                let (big_u, _) = sls::sent(self.e, m, u, d, u - d, lat.w[i + 1]);
                big_u - m.g * sls::kept(m, lat.u[i] - lat.d[i], lat.w[i])
            }
        }
    }

    /// The `d'` that node `i` (`> 0`) of `lat` receives in the next internal step, before the
    /// velocity shift.
    #[inline(always)]
    pub fn next_d(&self, lat: &Pair, i: usize) -> f64 {
        let (u, d) = (lat.u[i - 1], lat.d[i - 1]);
        match &self.mem {
            None => maxwell::rightward(self.e, u, d),
            Some(m) => {
                let (_, big_d) = sls::sent(self.e, m, u, d, u - d, lat.w[i - 1]);
                big_d + m.g * sls::kept(m, lat.u[i] - lat.d[i], lat.w[i])
            }
        }
    }
}

/// What [`finish`] finds in the final lattices of a communication step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Extremes {
    /// Whether every value is finite.
    pub finite: bool,
    /// The largest `|u|`, `|d|`, `|w|` of both pairs (meaningful when finite).
    pub max_abs: f64,
}

/// Which compiled variant of the lattice update runs. Both give identical bits. (An AVX-512
/// variant was tried: 8 % faster in a tight loop, but slower in a Python host's step loop, where
/// each step is a short burst of vector work between long stretches of interpreter code.)
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kernel {
    /// Baseline x86-64 (SSE2) or whatever the target offers by default.
    Portable,
    /// Four lanes per instruction (AVX2, no FMA), when the CPU has it.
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

    /// `self`, or the fastest variant below it that this CPU runs.
    pub fn supported(self) -> Kernel {
        self.min(Kernel::detect())
    }
}

/// The internal steps of one communication step and their lattices: it reads `start` and
/// writes `a`, then goes `a -> b -> a ...`, so that `start` stays intact for a rollback.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Order {
    pub start: usize,
    pub a: usize,
    pub b: usize,
    pub steps: u64,
}

impl Order {
    /// `steps` internal steps over the three lattices, starting from `start`.
    pub fn new(start: usize, steps: u64) -> Order {
        Order {
            start,
            a: (start + 1) % 3,
            b: (start + 2) % 3,
            steps,
        }
    }

    /// The lattice that the last internal step writes (`steps >= 1`).
    pub fn last(&self) -> usize {
        self.at(self.steps.saturating_sub(1)).1
    }

    /// `(from, to)` of internal step `k` (0-based).
    pub fn at(&self, k: u64) -> (usize, usize) {
        match k {
            0 => (self.start, self.a),
            k if k % 2 == 1 => (self.a, self.b),
            _ => (self.b, self.a),
        }
    }

    /// `(from, to)` of the internal step after the one from `from` to `to`: the same as
    /// [`Order::at`] of the next step, without the division.
    #[inline(always)]
    pub fn after(&self, _from: usize, to: usize) -> (usize, usize) {
        (to, if to == self.a { self.b } else { self.a })
    }
}

/// `pairs[from]` to read and `pairs[to]` to write (`from != to`).
#[inline(always)]
pub(crate) fn two(pairs: &mut [Pair; 3], from: usize, to: usize) -> (&Pair, &mut Pair) {
    if from < to {
        let (lo, hi) = pairs.split_at_mut(to);
        (&lo[from], &mut hi[0])
    } else {
        let (lo, hi) = pairs.split_at_mut(from);
        (&hi[0], &mut lo[to])
    }
}

/// The stress peak over the velocity lattices of some internal steps, in Pa: updated from each
/// lattice's extremes in time order, as the running peak of the whole run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Tracking {
    /// `beta`, from `u - d` to stress.
    pub beta: f64,
    /// The most compressive stress so far.
    pub peak: f64,
    /// The last new peak among these lattices: its node and the number of internal steps from
    /// the first of them to the one it is in.
    pub found: Option<(usize, u64)>,
    /// The most compressive total strain so far (negative), and where its last new value is,
    /// as `found`.
    pub strain: f64,
    pub strain_found: Option<(usize, u64)>,
    /// The node of the strain peak before these lattices, looked at first when a new one
    /// occurs (under a creeping load it stays at one node, usually the hip).
    pub strain_hint: usize,
    /// The most compressive stress at the hip so far.
    pub hip: f64,
}

impl Tracking {
    /// Folds the smallest `u - d` of the velocity pair `lat`, `min`, `k` internal steps after
    /// the first.
    #[inline(always)]
    pub fn fold(&mut self, min: f64, lat: &Pair, k: u64) {
        let lo = self.beta * min;
        if lo < self.peak {
            self.peak = lo;
            self.found = Some((node_of(lat, min), k));
        }
    }

    /// Folds the hip's stress of the velocity pair `lat`.
    #[inline(always)]
    pub fn fold_hip(&mut self, lat: &Pair) {
        let s = self.beta * (lat.u[0] - lat.d[0]);
        if s < self.hip {
            self.hip = s;
        }
    }

    /// Folds the total strains of the velocity pair `lat`, `k` internal steps after the first
    /// (`min` the smallest `u - d` of it), computed here. The sweeps give their lattices'
    /// strains themselves ([`Tracking::take_strain`]), in the pass that reads the fields.
    #[inline(always)]
    pub fn fold_strain(&mut self, law: &Strain, lat: &Pair, min: f64, k: u64) {
        let lo = match *law {
            // ce > 0: the smallest strain is at the smallest u - d.
            Strain::Elastic { ce } => ce * min,
            Strain::Viscous { ce, .. } => {
                strains(lat.u.len(), |i| lat.f[i] + ce * (lat.u[i] - lat.d[i]))
            }
            Strain::Memory { a1, a2 } => memory_strain(a1, a2, lat),
        };
        self.take_strain(law, lat, lo, min, k);
    }

    /// Takes `lo`, the smallest strain of `lat`, `k` internal steps after the first (`min` its
    /// smallest `u - d`).
    #[inline(always)]
    pub fn take_strain(&mut self, law: &Strain, lat: &Pair, lo: f64, min: f64, k: u64) {
        if lo < self.strain {
            self.strain = lo;
            let node = strain_node(law, lat, lo, min, self.strain_hint);
            self.strain_hint = node;
            self.strain_found = Some((node, k));
        }
    }
}

/// The smallest of `eps(i)` for `i < count`, folded per lane in a fixed order (the last chunk
/// overlapping: the fold is idempotent).
#[inline(always)]
fn strains(count: usize, eps: impl Fn(usize) -> f64) -> f64 {
    let mut acc = Acc::EMPTY;
    if count < LANES {
        (0..count).for_each(|i| acc.fold(i, eps(i)));
    } else {
        for_chunks(count, |o| (0..LANES).for_each(|l| acc.fold(l, eps(o + l))));
    }
    acc.reduce().0
}

/// The standard linear solid's smallest strain in `lat`: `eps = a1 x - a2 w`.
fn memory_strain(a1: f64, a2: f64, lat: &Pair) -> f64 {
    let count = lat.u.len();
    assert!(lat.d.len() == count && lat.w.len() == count);
    let (u, d, w) = (&lat.u[..count], &lat.d[..count], &lat.w[..count]);
    strains(count, |i| a1 * (u[i] - d[i]) - a2 * w[i])
}

/// A node of `lat` whose strain is `value` (found only when a new peak occurs): `hint` when it
/// is one, else the first; `min` is the smallest `u - d`, for the elastic rod.
fn strain_node(law: &Strain, lat: &Pair, value: f64, min: f64, hint: usize) -> usize {
    let eps = |i: usize| {
        let x = lat.u[i] - lat.d[i];
        match *law {
            Strain::Elastic { .. } => x,
            Strain::Viscous { ce, .. } => lat.f[i] + ce * x,
            Strain::Memory { a1, a2 } => a1 * x - a2 * lat.w[i],
        }
    };
    let target = match law {
        Strain::Elastic { .. } => min,
        _ => value,
    };
    if hint < lat.u.len() && eps(hint) == target {
        return hint;
    }
    (0..lat.u.len()).find(|&i| eps(i) == target).unwrap_or(0)
}

/// What the acceleration pair's internal steps need from the rod and give back to it.
pub(crate) trait AccelerationHooks {
    /// The input at the new grid time of internal step `k` (0-based).
    fn base_a(&self, k: u64) -> f64;
    /// The head acceleration after internal step `k`.
    fn head(&mut self, k: u64, a: f64);
    /// Internal step `k` has written `new` (the boundaries closed): the rod's corrections of
    /// it (the input jumps' fronts, `super::front`), before the head is read.
    #[inline(always)]
    fn amend(&mut self, _new: &mut Pair) {}
}

/// What the velocity pair's internal steps need from the rod and give back to it.
pub(crate) trait VelocityHooks {
    /// The base velocity's increment over internal step `k` (0-based), and the shift of every
    /// node's velocity relative to the base: the increment plus `g dt` when gravity acts on
    /// the rod (the increment alone otherwise).
    fn dv(&self, k: u64) -> (f64, f64);
    /// Internal step `k` is done: its `dv`, and the velocity of the base relative to the head
    /// before and after.
    fn velocity(&mut self, dv: f64, before: f64, after: f64);
}

/// Runs `order.steps` internal steps of the acceleration pair.
pub(crate) fn accelerate(
    kernel: Kernel,
    c: &Coeffs,
    head: Head,
    pairs: &mut [Pair; 3],
    order: Order,
    hooks: &mut impl AccelerationHooks,
) {
    match kernel.supported() {
        // SAFETY: `supported()` just checked that this CPU has AVX2, the one feature enabled.
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2 => unsafe { avx2::accelerate(c, head, pairs, order, hooks) },
        _ => portable_accelerate(c, head, pairs, order, hooks),
    }
}

/// Runs `order.steps` internal steps of the velocity pair; `tracking` receives the stress
/// extremes of every lattice but the last.
pub(crate) fn velocity(
    kernel: Kernel,
    c: &Coeffs,
    head: Head,
    pairs: &mut [Pair; 3],
    order: Order,
    hooks: &mut impl VelocityHooks,
    tracking: &mut Tracking,
) {
    match kernel.supported() {
        // SAFETY: `supported()` just checked that this CPU has AVX2, the one feature enabled.
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2 => unsafe { avx2::velocity(c, head, pairs, order, hooks, tracking) },
        _ => portable_velocity(c, head, pairs, order, hooks, tracking),
    }
}

// The fallbacks out of line, so that they do not lengthen the code that runs.
#[inline(never)]
fn portable_accelerate(
    c: &Coeffs,
    head: Head,
    pairs: &mut [Pair; 3],
    order: Order,
    hooks: &mut impl AccelerationHooks,
) {
    accelerate_impl::<PORTABLE>(c, head, pairs, order, hooks);
}

#[inline(never)]
fn portable_velocity(
    c: &Coeffs,
    head: Head,
    pairs: &mut [Pair; 3],
    order: Order,
    hooks: &mut impl VelocityHooks,
    tracking: &mut Tracking,
) {
    velocity_impl::<PORTABLE>(c, head, pairs, order, hooks, tracking);
}

/// The internal steps of the acceleration pair, for every law: the sweep, the head's closure,
/// the head acceleration to the hooks.
#[inline(always)]
fn accelerate_impl<const V: u8>(
    c: &Coeffs,
    head: Head,
    pairs: &mut [Pair; 3],
    order: Order,
    hooks: &mut impl AccelerationHooks,
) {
    let n = pairs[0].u.len() - 1;
    let (mut from, mut to) = (order.start, order.a);
    for k in 0..order.steps {
        let (old, new) = two(pairs, from, to);
        step::<false, false, V>(c, old, new, (hooks.base_a(k), 0.0));
        close_head(c, head, old, new, 0.0);
        hooks.amend(new);
        hooks.head(k, head.p(new.u[n], new.d[n]));
        (from, to) = order.after(from, to);
    }
}

/// The internal steps of the velocity pair, for every law: the sweep (with the shift), the
/// head's closure, the old lattice's peaks to `tracking`, the velocities to the hooks.
#[inline(always)]
fn velocity_impl<const V: u8>(
    c: &Coeffs,
    head: Head,
    pairs: &mut [Pair; 3],
    order: Order,
    hooks: &mut impl VelocityHooks,
    tracking: &mut Tracking,
) {
    let n = pairs[0].u.len() - 1;
    let (mut from, mut to) = (order.start, order.a);
    for k in 0..order.steps {
        let (old, new) = two(pairs, from, to);
        let (dv, shift) = hooks.dv(k);
        // v(0) - v(L) = -w(L).
        let before = -head.p(old.u[n], old.d[n]);
        // The first lattice may have been folded already (when the peaks were read); folding it
        // again changes nothing (the comparisons are strict).
        let (lo, strain) = step::<true, true, V>(c, old, new, (0.0, shift));
        close_head(c, head, old, new, shift);
        tracking.fold(lo, old, k);
        tracking.fold_hip(old);
        tracking.take_strain(&c.strain, old, strain, lo, k);
        hooks.velocity(dv, before, -head.p(new.u[n], new.d[n]));
        (from, to) = order.after(from, to);
    }
}

/// One internal step's sweep of a pair from `old` to `new` for the law of `c`: `base` the
/// prescribed `p` at the base, `shift` the velocity shift. With `TRACK`, returns the smallest
/// `u - d` and the smallest total strain of `old`.
#[inline(always)]
fn step<const SHIFT: bool, const TRACK: bool, const V: u8>(
    c: &Coeffs,
    old: &Pair,
    new: &mut Pair,
    bs: (f64, f64),
) -> (f64, f64) {
    if let Some(m) = &c.mem {
        return memory_sweep::<SHIFT, TRACK, V>(c.e, m, c.strain, old, new, bs);
    }
    let (ou, od) = (&old.u[..], &old.d[..]);
    let (nu, nd) = (&mut new.u[..], &mut new.d[..]);
    let (lo, strain) = match c.strain {
        Strain::Viscous { ce, cf } if TRACK => {
            let visc = Visc {
                of: &old.f,
                nf: &mut new.f,
                ce,
                cf,
            };
            sweep::<SHIFT, TRACK, true, V>(c.e, (ou, od), (nu, nd), bs, visc)
        }
        _ => sweep::<SHIFT, TRACK, false, V>(c.e, (ou, od), (nu, nd), bs, Visc::none()),
    };
    match c.strain {
        // ce > 0: the smallest strain is at the smallest u - d.
        Strain::Elastic { ce } => (lo, ce * lo),
        _ => (lo, strain),
    }
}

/// A head mass's closure over the free end that the sweeps close: the new `u'` of the head
/// node (its `d'` is the arrival) and, for a law with a memory, its memory renewed from it.
#[inline(always)]
fn close_head(c: &Coeffs, head: Head, old: &Pair, new: &mut Pair, dv: f64) {
    if head == Head::Free {
        return;
    }
    let n = old.u.len() - 1;
    let (u, _) = head.close(c.r, c.beta, (old.u[n], old.d[n]), new.d[n], dv);
    new.u[n] = u;
    if let Some(m) = &c.mem {
        // The sweep renewed it for u' = d', which kept it unchanged.
        new.w[n] = sls::renewed(m, new.w[n], new.u[n] - new.d[n]);
    }
}

/// The boundary nodes' part of pass 1 of [`memory_sweep`]: they send one way only; returns
/// their `u - d`.
#[inline(always)]
fn memory_ends_send(e: f64, m: &Memory, old: &Pair, new: &mut Pair) -> (f64, f64) {
    let n = old.u.len() - 1;
    let (ou, od, ow) = (&old.u, &old.d, &old.w);
    let (x0, xn) = (ou[0] - od[0], ou[n] - od[n]);
    new.d[1] = sls::sent(e, m, ou[0], od[0], x0, ow[0]).1;
    new.u[n - 1] = sls::sent(e, m, ou[n], od[n], xn, ow[n]).0;
    new.w[0] = sls::kept(m, x0, ow[0]);
    new.w[n] = sls::kept(m, xn, ow[n]);
    (x0, xn)
}

/// Pass 2 of [`memory_sweep`] for one interior node: the arrivals take the node's share, then
/// the memory is renewed.
#[inline(always)]
fn memory_arrive<const SHIFT: bool>(m: &Memory, shift: f64, u: &mut f64, d: &mut f64, w: &mut f64) {
    let gm = m.g * *w;
    let (mut a, mut b) = (*u - gm, *d + gm);
    if SHIFT {
        a -= shift;
        b -= shift;
    }
    (*u, *d) = (a, b);
    *w = sls::renewed(m, *w, a - b);
}

/// The boundary nodes' part of pass 2 of [`memory_sweep`]: the arrival, its share, the
/// closure, the memory.
#[inline(always)]
fn memory_ends_close<const SHIFT: bool>(m: &Memory, new: &mut Pair, base: f64, shift: f64) {
    let n = new.u.len() - 1;
    let (nu, nd, nw) = (&mut new.u, &mut new.d, &mut new.w);
    let mut a0 = nu[0] - m.g * nw[0];
    let mut bn = nd[n] + m.g * nw[n];
    if SHIFT {
        a0 -= shift;
        bn -= shift;
    }
    nu[0] = a0;
    nd[0] = closure::base(a0, base);
    nw[0] = sls::renewed(m, nw[0], a0 - nd[0]);
    nd[n] = bn;
    nu[n] = closure::free_head(bn);
    nw[n] = sls::renewed(m, nw[n], nu[n] - nd[n]);
}

/// Folds `x = u - d` and the strain `a1 x - a2 w` of every node into the per-lane minima, in
/// chunks of `LANES` (the last one overlapping: the folds are idempotent), as the vector pass 1
/// does.
#[inline(always)]
fn memory_track(
    (u, d, w): (&[f64], &[f64], &[f64]),
    (a1, a2): (f64, f64),
    (acc, strain): (&mut Acc, &mut Acc),
) {
    let count = u.len().min(d.len()).min(w.len());
    let mut node = |i: usize, lane: usize| {
        let x = u[i] - d[i];
        acc.fold(lane, x);
        strain.fold(lane, a1 * x - a2 * w[i]);
    };
    if count < LANES {
        (0..count).for_each(|i| node(i, i));
        return;
    }
    for_chunks(count, |o| (0..LANES).for_each(|l| node(o + l, l)));
}

/// The coefficients `(a1, a2)` of a memory law's strain `a1 x - a2 w`.
#[inline(always)]
fn memory_strain_coeffs(law: Strain) -> (f64, f64) {
    match law {
        Strain::Memory { a1, a2 } => (a1, a2),
        _ => (0.0, 0.0),
    }
}

/// One internal step of a pair with a memory field (the standard linear solid, see
/// [`super::law::sls`]) from `old` to `new`, in two passes over the nodes: each sends `U` left
/// and `D` right and keeps `r mu`; then each arrival takes its share `g r mu` of the node's
/// memory, the boundaries are closed, and the memory is renewed. Portable code that the compiler
/// vectorizes where it is inlined (the AVX2 entry points included): the same operations per
/// element in the same order on every variant. With `TRACK`, returns the smallest `u - d` and
/// the smallest strain (`law`) of the old lattice.
#[inline(always)]
fn memory_sweep<const SHIFT: bool, const TRACK: bool, const V: u8>(
    e: f64,
    m: &Memory,
    law: Strain,
    old: &Pair,
    new: &mut Pair,
    (base, shift): (f64, f64),
) -> (f64, f64) {
    let a = memory_strain_coeffs(law);
    #[cfg(target_arch = "x86_64")]
    if V == AVX2 && old.u.len() >= LANES + 2 {
        // SAFETY: V is AVX2 only inside the `avx2` module's entry points, which run on CPUs
        // that were checked to have AVX2.
        return unsafe { avx2::memory_sweep::<SHIFT, TRACK>(e, m, a, old, new, (base, shift)) };
    }
    portable_memory_sweep::<SHIFT, TRACK>(e, m, a, old, new, (base, shift))
}

/// [`memory_sweep`] in portable code: the reference for the operations and their order.
#[inline(always)]
fn portable_memory_sweep<const SHIFT: bool, const TRACK: bool>(
    e: f64,
    m: &Memory,
    (a1, a2): (f64, f64),
    old: &Pair,
    new: &mut Pair,
    (base, shift): (f64, f64),
) -> (f64, f64) {
    let len = old.u.len();
    assert!(len >= 2 && old.d.len() == len && old.w.len() == len);
    assert!(new.u.len() == len && new.d.len() == len && new.w.len() == len);
    let n = len - 1;
    let (ou, od, ow) = (&old.u[..], &old.d[..], &old.w[..]);
    let (mut acc, mut strain) = (Acc::EMPTY, Acc::EMPTY);
    // Pass 1, interior nodes j = 1 ..= n - 1: U to j - 1, D to j + 1, r mu kept at j.
    {
        let (nu, nd, nw) = (&mut new.u[..], &mut new.d[..], &mut new.w[..]);
        let (su, sd, sw) = (&ou[1..n], &od[1..n], &ow[1..n]);
        let (left, right) = (&mut nu[..n - 1], &mut nd[2..]);
        let keep = &mut nw[1..n];
        let sources = su.iter().zip(sd).zip(sw);
        let targets = left.iter_mut().zip(right.iter_mut()).zip(keep.iter_mut());
        for (((&u, &d), &w), ((l, r), k)) in sources.zip(targets) {
            let x = u - d;
            (*l, *r) = sls::sent(e, m, u, d, x, w);
            *k = sls::kept(m, x, w);
        }
        if TRACK {
            memory_track((su, sd, sw), (a1, a2), (&mut acc, &mut strain));
        }
    }
    let (x0, xn) = memory_ends_send(e, m, old, new);
    if TRACK {
        acc.fold(0, x0);
        acc.fold(0, xn);
        strain.fold(0, a1 * x0 - a2 * ow[0]);
        strain.fold(0, a1 * xn - a2 * ow[n]);
    }
    {
        let (nu, nd, nw) = (&mut new.u[1..n], &mut new.d[1..n], &mut new.w[1..n]);
        for ((u, d), w) in nu.iter_mut().zip(nd.iter_mut()).zip(nw.iter_mut()) {
            memory_arrive::<SHIFT>(m, shift, u, d, w);
        }
    }
    memory_ends_close::<SHIFT>(m, new, base, shift);
    if TRACK {
        (acc.reduce().0, strain.reduce().0)
    } else {
        (f64::INFINITY, f64::INFINITY)
    }
}

/// Checks the final lattices of a communication step (acceleration pair `acc`, velocity pair
/// `vel`) for non-finite values, and gives their largest magnitude. `x - x` is 0 for every finite `x` and NaN otherwise, and so is the
/// difference of two values unless one is not finite (or it overflows, which would make the
/// stress infinite). Only for steps whose bound is near overflow: one scalar pass.
#[allow(clippy::eq_op)]
pub(crate) fn finish(acc: &Pair, vel: &Pair) -> Extremes {
    let (mut bad, mut max_abs) = (0.0, 0.0_f64);
    for p in [acc, vel] {
        for (u, d) in p.u.iter().zip(&p.d) {
            let x = u - d;
            bad += x - x;
            max_abs = max_abs.max(u.abs()).max(d.abs());
        }
        for w in p.w.iter().chain(&p.f) {
            bad += w - w;
            max_abs = max_abs.max(w.abs());
        }
    }
    Extremes {
        finite: bad == 0.0,
        max_abs,
    }
}

/// The offsets of the chunks of `LANES` that cover `0 .. len` (`len >= LANES`): whole chunks,
/// then one that ends at `len` and overlaps the one before. The update is out of place and the
/// folds are idempotent, so the overlap computes the same values twice and changes nothing.
#[inline(always)]
fn for_chunks(len: usize, mut chunk: impl FnMut(usize)) {
    // A plain counted loop (an add, a compare and a branch a chunk), then the last chunk.
    let last = len - LANES;
    let mut o = 0;
    while o < last {
        chunk(o);
        o += LANES;
    }
    chunk(last);
}

/// Lanes of the per-lane extremes: two AVX2 vectors of four, for two independent chains.
const LANES: usize = 8;

/// The compiled variants, as the const parameter of the generic loops.
const PORTABLE: u8 = 0;
const AVX2: u8 = 1;

/// Per-lane running minimum and maximum, reduced in a fixed order, so that every compiled
/// variant folds the same values in the same way.
struct Acc {
    min: [f64; LANES],
    max: [f64; LANES],
}

impl Acc {
    const EMPTY: Acc = Acc {
        min: [f64::INFINITY; LANES],
        max: [f64::NEG_INFINITY; LANES],
    };

    /// `x < m ? x : m` and `x > m ? x : m`: the select pattern of the vector min and max.
    #[inline(always)]
    fn fold(&mut self, lane: usize, x: f64) {
        self.min[lane] = if x < self.min[lane] {
            x
        } else {
            self.min[lane]
        };
        self.max[lane] = if x > self.max[lane] {
            x
        } else {
            self.max[lane]
        };
    }

    #[inline(always)]
    fn reduce(&self) -> (f64, f64) {
        let (mut lo, mut hi) = (self.min[0], self.max[0]);
        for l in 1..LANES {
            lo = if self.min[l] < lo { self.min[l] } else { lo };
            hi = if self.max[l] > hi { self.max[l] } else { hi };
        }
        (lo, hi)
    }
}

/// One internal step of one pair from `(ou, od)` to `(nu, nd)`: every node sends `u'` left and
/// `d'` right, then the boundaries; `base` is the prescribed `p` at the base after the shift.
/// With `TRACK`, returns the smallest old `u - d`; with `VISC`, the smallest old strain.
#[inline(always)]
fn sweep<const SHIFT: bool, const TRACK: bool, const VISC: bool, const V: u8>(
    e: f64,
    old: (&[f64], &[f64]),
    new: (&mut [f64], &mut [f64]),
    (base, shift): (f64, f64),
    visc: Visc<'_>,
) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if V == AVX2 && old.0.len() >= LANES + 2 {
        // SAFETY: V is AVX2 only inside the `avx2` module's entry points, which run on CPUs
        // that were checked to have AVX2.
        return unsafe { avx2::sweep::<SHIFT, TRACK, VISC>(e, old, new, (base, shift), visc) };
    }
    portable_sweep::<SHIFT, TRACK, VISC>(e, old, new, (base, shift), visc)
}

/// The Maxwell rod's viscous-strain field in a sweep of the velocity pair (see
/// [`super::law::maxwell`]): the old field, the new one, and the coefficients of
/// `eps = f + ce x`, `f' = f + cf x`. Empty when the sweep has none.
pub(crate) struct Visc<'a> {
    of: &'a [f64],
    nf: &'a mut [f64],
    ce: f64,
    cf: f64,
}

impl Visc<'_> {
    fn none() -> Visc<'static> {
        Visc {
            of: &[],
            nf: &mut [],
            ce: 0.0,
            cf: 0.0,
        }
    }

    /// The renewal and the strain of node `i` with `u - d = x`.
    #[inline(always)]
    fn node(&mut self, i: usize, x: f64) -> f64 {
        let f = self.of[i];
        self.nf[i] = f + self.cf * x;
        f + self.ce * x
    }
}

/// [`sweep`] in portable code: the reference for the operations and their order.
#[inline(always)]
fn portable_sweep<const SHIFT: bool, const TRACK: bool, const VISC: bool>(
    e: f64,
    (ou, od): (&[f64], &[f64]),
    (nu, nd): (&mut [f64], &mut [f64]),
    (base, shift): (f64, f64),
    mut visc: Visc<'_>,
) -> (f64, f64) {
    // One check of every length up front, so that the indexing below needs none.
    let len = ou.len();
    assert!(len >= 2 && od.len() == len && nu.len() == len && nd.len() == len);
    if VISC {
        assert!(visc.of.len() == len && visc.nf.len() == len);
    }
    let n = len - 1;
    let (mut acc, mut strain) = (Acc::EMPTY, Acc::EMPTY);
    // Interior nodes j = 1 ..= n - 1 send u' to j - 1 and d' to j + 1.
    let m = n - 1;
    {
        let (su, sd) = (&ou[1..n], &od[1..n]);
        let (left, right) = (&mut nu[..m], &mut nd[2..]);
        let io = Interior {
            su,
            sd,
            left,
            right,
        };
        let v = if VISC {
            Visc {
                of: &visc.of[1..n],
                nf: &mut visc.nf[1..n],
                ..visc
            }
        } else {
            Visc::none()
        };
        interior::<SHIFT, TRACK, VISC>(e, shift, io, (&mut acc, &mut strain), v);
    }
    // The boundary nodes send one way only: the base to node 1, the head to node n - 1.
    let (_, to_right, x0) = send::<SHIFT>(e, shift, ou[0], od[0]);
    let (to_left, _, xn) = send::<SHIFT>(e, shift, ou[n], od[n]);
    nd[1] = to_right;
    nu[n - 1] = to_left;
    if TRACK {
        acc.fold(0, x0);
        acc.fold(0, xn);
    }
    if VISC {
        let (e0, en) = (visc.node(0, x0), visc.node(n, xn));
        strain.fold(0, e0);
        strain.fold(0, en);
    }
    nd[0] = closure::base(nu[0], base);
    nu[n] = closure::free_head(nd[n]);
    let lo = if TRACK { acc.reduce().0 } else { f64::INFINITY };
    (lo, strain.reduce().0)
}

/// What one interior node `(u, d)` sends: `u'` to the left, `d'` to the right (shifted), and
/// its `u - d`. The order of operations is the one every variant follows.
#[inline(always)]
fn send<const SHIFT: bool>(e: f64, shift: f64, u: f64, d: f64) -> (f64, f64, f64) {
    let diff = u - d;
    let x = e * diff;
    let (l, r) = (u - x, d + x);
    if SHIFT {
        (l - shift, r - shift, diff)
    } else {
        (l, r, diff)
    }
}

/// The interior sweep's slices: node `i + 1`'s old `(u, d)` are `su[i]`, `sd[i]`; it sends to
/// `left[i]` (node `i`) and `right[i]` (node `i + 2`).
struct Interior<'a> {
    su: &'a [f64],
    sd: &'a [f64],
    left: &'a mut [f64],
    right: &'a mut [f64],
}

fn interior<const SHIFT: bool, const TRACK: bool, const VISC: bool>(
    e: f64,
    shift: f64,
    io: Interior<'_>,
    (acc, strain): (&mut Acc, &mut Acc),
    mut visc: Visc<'_>,
) {
    let mut node = |i: usize, lane: usize| {
        let (l, r, diff) = send::<SHIFT>(e, shift, io.su[i], io.sd[i]);
        io.left[i] = l;
        io.right[i] = r;
        if TRACK {
            acc.fold(lane, diff);
        }
        if VISC {
            strain.fold(lane, visc.node(i, diff));
        }
    };
    let m = io.su.len();
    if m < LANES {
        (0..m).for_each(|i| node(i, i));
        return;
    }
    for_chunks(m, |o| (0..LANES).for_each(|l| node(o + l, l)));
}

/// The AVX2 variants: the internal steps of a pair (so that the check for AVX2 is made once per
/// call), and the sweep with the same operations per element as the portable one, four lanes
/// per instruction, two registers per chunk of `LANES` (`min_pd(x, m)` is `x < m ? x : m` and
/// `max_pd(x, m)` is `x > m ? x : m`, as in `Acc::fold`).
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{
        for_chunks, AccelerationHooks, Coeffs, Head, Memory, Order, Pair, Tracking, VelocityHooks,
        Visc, LANES,
    };
    use std::arch::x86_64::*;

    #[target_feature(enable = "avx2")]
    pub(super) fn accelerate(
        c: &Coeffs,
        head: Head,
        pairs: &mut [Pair; 3],
        order: Order,
        hooks: &mut impl AccelerationHooks,
    ) {
        super::accelerate_impl::<{ super::AVX2 }>(c, head, pairs, order, hooks);
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn velocity(
        c: &Coeffs,
        head: Head,
        pairs: &mut [Pair; 3],
        order: Order,
        hooks: &mut impl VelocityHooks,
        tracking: &mut Tracking,
    ) {
        super::velocity_impl::<{ super::AVX2 }>(c, head, pairs, order, hooks, tracking);
    }

    /// The whole of [`super::sweep`] for at least `LANES + 2` nodes, in one function without
    /// the portable code's intermediate structures: the interior in chunks of `LANES` (two
    /// registers of four), the boundaries in the same scalar code as the portable variant, and
    /// the extremes reduced in registers. Each element goes through the same operations in the
    /// same order; the extremes are the same values (a minimum does not depend on the order).
    #[target_feature(enable = "avx2")]
    pub(super) fn sweep<const SHIFT: bool, const TRACK: bool, const VISC: bool>(
        e: f64,
        (ou, od): (&[f64], &[f64]),
        (nu, nd): (&mut [f64], &mut [f64]),
        (base, shift): (f64, f64),
        mut visc: Visc<'_>,
    ) -> (f64, f64) {
        let len = ou.len();
        assert!(len >= LANES + 2 && od.len() == len && nu.len() == len && nd.len() == len);
        if VISC {
            assert!(visc.of.len() == len && visc.nf.len() == len);
        }
        let (n, m) = (len - 1, len - 2);
        let (ev, sv) = (_mm256_set1_pd(e), _mm256_set1_pd(shift));
        let (cev, cfv) = (_mm256_set1_pd(visc.ce), _mm256_set1_pd(visc.cf));
        let mut mn = [_mm256_set1_pd(f64::INFINITY); 2];
        let mut smn = [_mm256_set1_pd(f64::INFINITY); 2];
        // Interior nodes j = 1 ..= n - 1 (m of them) send u' to j - 1 and d' to j + 1.
        let (su, sd) = (ou[1..].as_ptr(), od[1..].as_ptr());
        let (left, right) = (nu.as_mut_ptr(), nd[2..].as_mut_ptr());
        // The viscous strain of the same nodes (empty slices unless VISC).
        let (sf, nf) = (
            visc.of.as_ptr().wrapping_add(1),
            visc.nf.as_mut_ptr().wrapping_add(1),
        );
        for_chunks(m, |o| {
            for h in 0..2 {
                let i = o + 4 * h;
                // SAFETY: for_chunks gives o + LANES <= m, so i + 4 <= m: su, sd read nodes
                // 1 + i .. 5 + i <= n, left writes nodes i .. i + 4 <= n - 1 and right nodes
                // 2 + i .. 6 + i <= n + 1 = len, all inside slices of length len (checked
                // above); the old and the new lattice are distinct borrows, as are nu and nd.
                unsafe {
                    let u = _mm256_loadu_pd(su.add(i));
                    let d = _mm256_loadu_pd(sd.add(i));
                    let diff = _mm256_sub_pd(u, d);
                    let x = _mm256_mul_pd(ev, diff);
                    let mut l = _mm256_sub_pd(u, x);
                    let mut r = _mm256_add_pd(d, x);
                    if SHIFT {
                        l = _mm256_sub_pd(l, sv);
                        r = _mm256_sub_pd(r, sv);
                    }
                    _mm256_storeu_pd(left.add(i), l);
                    _mm256_storeu_pd(right.add(i), r);
                    if TRACK {
                        mn[h] = _mm256_min_pd(diff, mn[h]);
                    }
                    if VISC {
                        // The fields have length len (checked above): nodes 1 + i .. 5 + i.
                        let f = _mm256_loadu_pd(sf.add(i));
                        _mm256_storeu_pd(nf.add(i), _mm256_add_pd(f, _mm256_mul_pd(cfv, diff)));
                        let eps = _mm256_add_pd(f, _mm256_mul_pd(cev, diff));
                        smn[h] = _mm256_min_pd(eps, smn[h]);
                    }
                }
            }
        });
        let (_, to_right, x0) = super::send::<SHIFT>(e, shift, ou[0], od[0]);
        let (to_left, _, xn) = super::send::<SHIFT>(e, shift, ou[n], od[n]);
        nd[1] = to_right;
        nu[n - 1] = to_left;
        nd[0] = super::closure::base(nu[0], base);
        nu[n] = super::closure::free_head(nd[n]);
        let strain = if VISC {
            let (e0, en) = (visc.node(0, x0), visc.node(n, xn));
            reduce(smn, e0, en)
        } else {
            f64::INFINITY
        };
        if !TRACK {
            return (f64::INFINITY, strain);
        }
        (reduce(mn, x0, xn), strain)
    }

    /// The per-lane minima of two registers and the two ends, reduced in a fixed order.
    #[target_feature(enable = "avx2")]
    fn reduce(mn: [__m256d; 2], x0: f64, xn: f64) -> f64 {
        let min = |x: f64, m: f64| if x < m { x } else { m };
        min(xn, min(x0, reduce_min(mn)))
    }

    /// The per-lane minima of two registers, reduced.
    #[target_feature(enable = "avx2")]
    fn reduce_min(mn: [__m256d; 2]) -> f64 {
        let lo = _mm256_min_pd(mn[0], mn[1]);
        let lo = _mm_min_pd(_mm256_castpd256_pd128(lo), _mm256_extractf128_pd::<1>(lo));
        _mm_cvtsd_f64(_mm_min_sd(lo, _mm_unpackhi_pd(lo, lo)))
    }

    /// [`super::memory_sweep`] for at least `LANES + 2` nodes: pass 1 in chunks of `LANES` (the
    /// last one overlapping, out of place), pass 2 in place in whole vectors of four and a scalar
    /// remainder (in place, an overlap would apply it twice), the ends in the portable scalar
    /// code. Each element goes through the same operations in the same order as in the portable
    /// variant.
    #[target_feature(enable = "avx2")]
    pub(super) fn memory_sweep<const SHIFT: bool, const TRACK: bool>(
        e: f64,
        m: &Memory,
        (a1, a2): (f64, f64),
        old: &Pair,
        new: &mut Pair,
        (base, shift): (f64, f64),
    ) -> (f64, f64) {
        let len = old.u.len();
        assert!(len >= LANES + 2 && old.d.len() == len && old.w.len() == len);
        assert!(new.u.len() == len && new.d.len() == len && new.w.len() == len);
        let count = len - 2;
        let (ev, gv, sv) = (
            _mm256_set1_pd(e),
            _mm256_set1_pd(m.g),
            _mm256_set1_pd(shift),
        );
        let (c1, c2, psi) = (
            _mm256_set1_pd(m.c1),
            _mm256_set1_pd(m.c2),
            _mm256_set1_pd(m.psi),
        );
        let (a1v, a2v) = (_mm256_set1_pd(a1), _mm256_set1_pd(a2));
        let mut mn = [_mm256_set1_pd(f64::INFINITY); 2];
        let mut smn = [_mm256_set1_pd(f64::INFINITY); 2];
        // Pass 1: interior nodes j = 1 ..= n - 1 (count of them) send U to j - 1 and D to
        // j + 1 and keep r mu; with TRACK, the extremes of x and of the strain a1 x - a2 w.
        let (su, sd, sw) = (
            old.u[1..].as_ptr(),
            old.d[1..].as_ptr(),
            old.w[1..].as_ptr(),
        );
        let (left, right) = (new.u.as_mut_ptr(), new.d[2..].as_mut_ptr());
        let keep = new.w[1..].as_mut_ptr();
        for_chunks(count, |o| {
            for h in 0..2 {
                let i = o + 4 * h;
                // SAFETY: for_chunks gives o + LANES <= count, so i + 4 <= count = len - 2: the
                // reads of nodes 1 + i .. 5 + i <= len - 1, the writes of nodes i .. i + 4 (u),
                // 2 + i .. 6 + i <= len (d) and 1 + i .. 5 + i (w) are inside the slices of
                // length len (checked above); old and new are distinct, as are their fields.
                unsafe {
                    let u = _mm256_loadu_pd(su.add(i));
                    let d = _mm256_loadu_pd(sd.add(i));
                    let w = _mm256_loadu_pd(sw.add(i));
                    let x = _mm256_sub_pd(u, d);
                    let t = _mm256_add_pd(_mm256_mul_pd(ev, x), _mm256_mul_pd(gv, w));
                    _mm256_storeu_pd(left.add(i), _mm256_sub_pd(u, t));
                    _mm256_storeu_pd(right.add(i), _mm256_add_pd(d, t));
                    let k = _mm256_sub_pd(_mm256_mul_pd(c1, w), _mm256_mul_pd(c2, x));
                    _mm256_storeu_pd(keep.add(i), k);
                    if TRACK {
                        mn[h] = _mm256_min_pd(x, mn[h]);
                        let eps = _mm256_sub_pd(_mm256_mul_pd(a1v, x), _mm256_mul_pd(a2v, w));
                        smn[h] = _mm256_min_pd(eps, smn[h]);
                    }
                }
            }
        });
        let (x0, xn) = super::memory_ends_send(e, m, old, new);
        let (e0, en) = (a1 * x0 - a2 * old.w[0], a1 * xn - a2 * old.w[len - 1]);
        // Pass 2: interior nodes 1 ..= n - 1 in place.
        let (pu, pd, pw) = (
            new.u[1..].as_mut_ptr(),
            new.d[1..].as_mut_ptr(),
            new.w[1..].as_mut_ptr(),
        );
        let mut i = 0;
        while i + 4 <= count {
            // SAFETY: i + 4 <= count = len - 2, so nodes 1 + i .. 5 + i <= len - 1 of the three
            // fields of `new`, each of length len, distinct vectors.
            unsafe {
                let w = _mm256_loadu_pd(pw.add(i));
                let gm = _mm256_mul_pd(gv, w);
                let mut a = _mm256_sub_pd(_mm256_loadu_pd(pu.add(i)), gm);
                let mut b = _mm256_add_pd(_mm256_loadu_pd(pd.add(i)), gm);
                if SHIFT {
                    a = _mm256_sub_pd(a, sv);
                    b = _mm256_sub_pd(b, sv);
                }
                _mm256_storeu_pd(pu.add(i), a);
                _mm256_storeu_pd(pd.add(i), b);
                let renewed = _mm256_sub_pd(w, _mm256_mul_pd(psi, _mm256_sub_pd(a, b)));
                _mm256_storeu_pd(pw.add(i), renewed);
            }
            i += 4;
        }
        for j in 1 + i..=count {
            let (mut u, mut d, mut w) = (new.u[j], new.d[j], new.w[j]);
            super::memory_arrive::<SHIFT>(m, shift, &mut u, &mut d, &mut w);
            (new.u[j], new.d[j], new.w[j]) = (u, d, w);
        }
        super::memory_ends_close::<SHIFT>(m, new, base, shift);
        if !TRACK {
            return (f64::INFINITY, f64::INFINITY);
        }
        (reduce(mn, x0, xn), reduce(smn, e0, en))
    }
}

/// The first node where `u - d` equals `value` (the node of a new stress extreme; found only
/// when one occurs, so that the sweep need not carry indices).
pub(crate) fn node_of(lat: &Pair, value: f64) -> usize {
    lat.u
        .iter()
        .zip(&lat.d)
        .position(|(u, d)| u - d == value)
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::Order;

    #[test]
    fn after_follows_at() {
        for start in 0..3 {
            let order = Order::new(start, 9);
            let mut step = order.at(0);
            for k in 1..9 {
                step = order.after(step.0, step.1);
                assert_eq!(step, order.at(k), "start {start}, step {k}");
            }
            assert_eq!(step.1, order.last());
            assert!([order.a, order.b].contains(&step.1) && step.1 != start);
        }
    }
}
