//! The rate-dependent Maxwell rod's internal steps (see [`crate::rod::law::cross`]): both pairs
//! in lockstep, since the nonlinear dashpot couples them.

use super::{two, AccelerationHooks, Kernel, Order, Pair, Tracking, VelocityHooks};
use crate::rod::closure;
use crate::rod::law::cross::{self, Arm, Cross};

/// The stress and strain extremes of the rate-dependent rod's velocity lattice `lat` into
/// `tracking`, `k` internal steps after the first (see [`crate::rod::law::cross`]): for the
/// lattice a communication step ends on. The internal steps fold the same values in their
/// pass 1 ([`cross_send`], [`arm_send`]) and [`record`] them.
pub(crate) fn cross_track(x: &Cross, lat: &Pair, tracking: &mut Tracking, k: u64) {
    let mut lows = Lows::EMPTY;
    for i in 0..lat.u.len() {
        lows.fold(stress_strain(x, lat, i));
    }
    record(x, lat, lows.values(), tracking, k);
}

/// The stress and total strain of node `i` of the velocity lattice `lat`: with the standard
/// linear solid's arm [`Arm::stress`] and [`Arm::strain`] (`f` the memory), else the Maxwell
/// rod's [`Cross::stress`] and [`Cross::strain`] (`f` the viscous-strain field).
#[inline(always)]
fn stress_strain(x: &Cross, lat: &Pair, i: usize) -> (f64, f64) {
    let (u, d, w, f) = (lat.u[i], lat.d[i], lat.w[i], lat.f[i]);
    match &x.arm {
        Some(arm) => (arm.stress(x, u, d, w), arm.strain(x, u, d, w, f)),
        None => (x.stress(u, d, w), x.strain(u, d, w, f)),
    }
}

/// Takes the smallest stress and strain `(lo, elo)` of `lat`, `k` internal steps after the
/// first, into `tracking`, with the node of a new peak only when one occurs: for the stress the
/// first node with that value (as a scan in order would give), for the strain the node of the
/// last strain peak when it has the value (under a creeping load it stays there), else the
/// first (as the linear laws do, `Tracking::take_strain`).
fn record(x: &Cross, lat: &Pair, (lo, elo): (f64, f64), tracking: &mut Tracking, k: u64) {
    let len = lat.u.len();
    let s = |i: usize| stress_strain(x, lat, i).0;
    let e = |i: usize| stress_strain(x, lat, i).1;
    if lo < tracking.peak {
        tracking.peak = lo;
        tracking.found = Some(((0..len).position(|i| s(i) == lo).unwrap_or(0), k));
    }
    let hip = s(0);
    if hip < tracking.hip {
        tracking.hip = hip;
    }
    if elo < tracking.strain {
        let hint = tracking.strain_hint;
        let enode = if hint < len && e(hint) == elo {
            hint
        } else {
            (0..len).position(|i| e(i) == elo).unwrap_or(0)
        };
        tracking.strain = elo;
        tracking.strain_hint = enode;
        tracking.strain_found = Some((enode, k));
    }
}

/// The internal steps of both pairs of the rate-dependent Maxwell rod, in lockstep (see
/// [`crate::rod::law::cross`]): the velocity pair's lattices `vel` in `vel_order`, the acceleration
/// pair's `acc` in `acc_order`; the acceleration pair's `w` carries the velocity pair's
/// `p = (|r| / r_h)^n` at the same grid time. A free head (the parameters refuse a head mass
/// with this law). The same source for every variant: the AVX2 one is the portable code
/// compiled with AVX2 enabled (the compiler vectorizes the passes; Rust contracts nothing into
/// fused multiply-adds, so every element goes through the same IEEE operations: the same bits).
#[allow(clippy::too_many_arguments)]
pub(crate) fn cross_steps(
    kernel: Kernel,
    x: &Cross,
    acc: (&mut [Pair; 3], Order),
    vel: (&mut [Pair; 3], Order),
    ah: &mut impl AccelerationHooks,
    vh: &mut impl VelocityHooks,
    tracking: &mut Tracking,
    peak_p: &mut f64,
) {
    match kernel.supported() {
        // SAFETY: `supported()` just checked that this CPU has AVX2, the one feature enabled.
        #[cfg(target_arch = "x86_64")]
        Kernel::Avx2 => unsafe { avx2::cross_steps(x, acc, vel, ah, vh, tracking, peak_p) },
        _ => portable_cross_steps(x, acc, vel, ah, vh, tracking, peak_p),
    }
}

#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn portable_cross_steps(
    x: &Cross,
    acc: (&mut [Pair; 3], Order),
    vel: (&mut [Pair; 3], Order),
    ah: &mut impl AccelerationHooks,
    vh: &mut impl VelocityHooks,
    tracking: &mut Tracking,
    peak_p: &mut f64,
) {
    cross_steps_impl(x, acc, vel, ah, vh, tracking, peak_p);
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn cross_steps_impl(
    x: &Cross,
    acc: (&mut [Pair; 3], Order),
    vel: (&mut [Pair; 3], Order),
    ah: &mut impl AccelerationHooks,
    vh: &mut impl VelocityHooks,
    tracking: &mut Tracking,
    peak_p: &mut f64,
) {
    match (&x.arm, x.n == 0.5) {
        (Some(arm), true) => arm_loop::<true>(x, arm, acc, vel, (ah, vh), tracking, peak_p),
        (Some(arm), false) => arm_loop::<false>(x, arm, acc, vel, (ah, vh), tracking, peak_p),
        (None, true) => cross_loop::<true>(x, acc, vel, ah, vh, tracking, peak_p),
        (None, false) => cross_loop::<false>(x, acc, vel, ah, vh, tracking, peak_p),
    }
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn cross_loop<const SQRT: bool>(
    x: &Cross,
    (acc, acc_order): (&mut [Pair; 3], Order),
    (vel, vel_order): (&mut [Pair; 3], Order),
    ah: &mut impl AccelerationHooks,
    vh: &mut impl VelocityHooks,
    tracking: &mut Tracking,
    peak_p: &mut f64,
) {
    let n = acc[0].u.len() - 1;
    let (mut af, mut at) = (acc_order.start, acc_order.a);
    let (mut vf, mut vt) = (vel_order.start, vel_order.a);
    for k in 0..acc_order.steps {
        let (ao, an) = two(acc, af, at);
        let (vo, vn) = two(vel, vf, vt);
        let (dv, shift) = vh.dv(k);
        let base = ah.base_a(k);
        let before = -vo.d[n];
        let lows = cross_send(x, ao, an, vo, vn, shift);
        record(x, vo, lows, tracking, k);
        // The closures: the base's prescribed p (0 relative to the base, the input for the
        // acceleration pair), the free head's s = 0.
        vn.d[0] = closure::base(vn.u[0], 0.0);
        an.d[0] = closure::base(an.u[0], base);
        vn.u[n] = closure::free_head(vn.d[n]);
        an.u[n] = closure::free_head(an.d[n]);
        let pmax = cross_arrive::<SQRT>(x, (ao, vo), an, vn);
        if pmax > *peak_p {
            *peak_p = pmax;
        }
        ah.head(k, an.d[n]);
        vh.velocity(dv, before, -vn.d[n]);
        (af, at) = acc_order.after(af, at);
        (vf, vt) = vel_order.after(vf, vt);
    }
}

/// Pass 1 of [`cross_steps`]: every node sends (the velocity pair `u - dx r`, `d + dx r`, the
/// acceleration pair `u_a - lambda x_a`, `d_a + lambda x_a`), renews its viscous-strain field
/// in the same loop, and leaves its `1 / D` ([`Cross::send`]) in the acceleration pair's new
/// `w` for pass 2. Returns the smallest stress and strain of the old velocity lattice (folded
/// as [`key`]s in the same loop).
#[inline(always)]
fn cross_send(
    x: &Cross,
    ao: &Pair,
    an: &mut Pair,
    vo: &Pair,
    vn: &mut Pair,
    shift: f64,
) -> (f64, f64) {
    let mut lows = Lows::EMPTY;
    let len = ao.u.len();
    assert!(len >= 2 && ao.d.len() == len && ao.w.len() == len);
    assert!(an.u.len() == len && an.d.len() == len && an.w.len() == len);
    assert!(vo.u.len() == len && vo.d.len() == len && vo.w.len() == len && vo.f.len() == len);
    assert!(vn.u.len() == len && vn.d.len() == len && vn.w.len() == len && vn.f.len() == len);
    let n = len - 1;
    // Interior nodes send both ways (the same operations as `send_one` below, written out so
    // that the loop has no calls).
    {
        let (ou, od, ow, of, oa, ob, op) = (
            &vo.u[..len],
            &vo.d[..len],
            &vo.w[..len],
            &vo.f[..len],
            &ao.u[..len],
            &ao.d[..len],
            &ao.w[..len],
        );
        let (vl, vr, nf) = (&mut vn.u[..n - 1], &mut vn.d[2..], &mut vn.f[1..n]);
        let (al, ar) = (&mut an.u[..n - 1], &mut an.d[2..]);
        let aq = &mut an.w[1..n];
        for j in 0..n - 1 {
            let i = j + 1;
            let r = ow[i];
            lows.fold((x.stress(ou[i], od[i], r), x.strain(ou[i], od[i], r, of[i])));
            let (lambda, inv) = x.send(op[i]);
            let xa = oa[i] - ob[i];
            let t = x.dx * r;
            vl[j] = (ou[i] - t) - shift;
            vr[j] = (od[i] + t) - shift;
            nf[j] = of[i] + x.dt * r;
            al[j] = oa[i] - lambda * xa;
            ar[j] = ob[i] + lambda * xa;
            aq[j] = inv;
        }
    }
    let send_one = |i: usize| {
        let r = vo.w[i];
        let (lambda, q) = x.send(ao.w[i]);
        let xa = ao.u[i] - ao.d[i];
        let t = x.dx * r;
        (
            (vo.u[i] - t) - shift,
            (vo.d[i] + t) - shift,
            ao.u[i] - lambda * xa,
            ao.d[i] + lambda * xa,
            q,
        )
    };
    let (_, vd, _, ad, q) = send_one(0);
    (vn.d[1], an.d[1], an.w[0]) = (vd, ad, q);
    let (vu, _, au, _, q) = send_one(n);
    (vn.u[n - 1], an.u[n - 1], an.w[n]) = (vu, au, q);
    for i in [0, n] {
        lows.fold(stress_strain(x, vo, i));
        vn.f[i] = vo.f[i] + x.dt * vo.w[i];
    }
    lows.values()
}

/// The smallest stress and strain of a lattice's nodes, folded as [`key`]s.
#[derive(Clone, Copy)]
struct Lows(i64, i64);

impl Lows {
    const EMPTY: Lows = Lows(i64::MAX, i64::MAX);

    /// Folds a node's stress and strain `(s, e)`.
    #[inline(always)]
    fn fold(&mut self, (s, e): (f64, f64)) {
        self.0 = self.0.min(key(s));
        self.1 = self.1.min(key(e));
    }

    /// The smallest stress and strain.
    #[inline(always)]
    fn values(self) -> (f64, f64) {
        (value(self.0), value(self.1))
    }
}

/// A key of `v` whose order as an `i64` is the order of the values (`-0` just below `+0`, NaNs
/// beyond the infinities): the minimum of keys is a reduction the compiler vectorizes in a plain
/// loop, which that of floats is not (its result would depend on the order for NaNs and zeros).
#[inline(always)]
fn key(v: f64) -> i64 {
    let b = v.to_bits() as i64;
    b ^ ((b >> 63) & i64::MAX)
}

/// The value of a [`key`].
#[inline(always)]
fn value(k: i64) -> f64 {
    f64::from_bits((k ^ ((k >> 63) & i64::MAX)) as u64)
}

/// Pass 2 of [`cross_steps`]: every node's new rate and its `p`, from its old rate, the old
/// `p` and the `1 / D` of pass 1; returns the largest `p` (folded as a [`key`]).
#[inline(always)]
fn cross_arrive<const SQRT: bool>(
    x: &Cross,
    (ao, vo): (&Pair, &Pair),
    an: &mut Pair,
    vn: &mut Pair,
) -> f64 {
    let len = vo.u.len();
    assert!(vo.w.len() == len && an.w.len() == len && ao.w.len() == len);
    assert!(vn.u.len() == len && vn.d.len() == len && vn.w.len() == len);
    let (nu, nd, nw, ow, op, aw) = (
        &vn.u[..len],
        &vn.d[..len],
        &mut vn.w[..len],
        &vo.w[..len],
        &ao.w[..len],
        &mut an.w[..len],
    );
    let mut high = i64::MIN;
    for i in 0..len {
        let (r, p) = x.arrive::<SQRT>(nu[i] - nd[i], ow[i], op[i], aw[i]);
        nw[i] = r;
        aw[i] = p;
        high = high.max(key(p));
    }
    value(high)
}

/// [`cross_steps`] for the dashpot in the standard linear solid's arm (see "The standard linear
/// solid" in [`crate::rod::law::cross`]): the velocity pair's `w` is the rate, its `f` the
/// memory `m`; the acceleration pair's `w` is the `p` of the velocity pair's rate, its `f` the
/// memory's rate `M`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn arm_loop<const SQRT: bool>(
    x: &Cross,
    arm: &Arm,
    (acc, acc_order): (&mut [Pair; 3], Order),
    (vel, vel_order): (&mut [Pair; 3], Order),
    (ah, vh): (&mut impl AccelerationHooks, &mut impl VelocityHooks),
    tracking: &mut Tracking,
    peak_p: &mut f64,
) {
    let n = acc[0].u.len() - 1;
    let (mut af, mut at) = (acc_order.start, acc_order.a);
    let (mut vf, mut vt) = (vel_order.start, vel_order.a);
    for k in 0..acc_order.steps {
        let (ao, an) = two(acc, af, at);
        let (vo, vn) = two(vel, vf, vt);
        let (dv, shift) = vh.dv(k);
        let base = ah.base_a(k);
        let before = -0.5 * (vo.u[n] + vo.d[n]);
        let lows = arm_send(x, arm, ao, an, vo, vn, shift);
        record(x, vo, lows, tracking, k);
        vn.d[0] = closure::base(vn.u[0], 0.0);
        an.d[0] = closure::base(an.u[0], base);
        let pmax = arm_arrive::<SQRT>(x, arm, (ao, vo), an, vn);
        if pmax > *peak_p {
            *peak_p = pmax;
        }
        ah.head(k, 0.5 * (an.u[n] + an.d[n]));
        vh.velocity(dv, before, -0.5 * (vn.u[n] + vn.d[n]));
        (af, at) = acc_order.after(af, at);
        (vf, vt) = vel_order.after(vf, vt);
    }
}

/// What node `i` of the arm's lattices sends: `(U, D, mu)` of the velocity pair and
/// `(U_a, D_a, mu_a, 1 / D)` of the acceleration pair (`mu = m - h r`, the memory's particle
/// path before the new rate; `1 / D` of [`Arm::factors`]), from the node's `(u, d, r, m)` and
/// `(u_a, d_a, p, M)`.
#[inline(always)]
fn arm_sent(x: &Cross, arm: &Arm, v: [f64; 4], a: [f64; 4], shift: f64) -> [f64; 7] {
    let [u, d, r, m] = v;
    let [ua, da, p, ma] = a;
    let t = arm.sdx * r;
    let (f0, q) = arm.factors(x, p);
    let ra = arm.rate(ua, da, ma, f0);
    let ta = arm.sdx * ra;
    [
        (u - t) - shift,
        (d + t) - shift,
        m - arm.h * r,
        ua - ta,
        da + ta,
        ma - arm.h * ra,
        q,
    ]
}

/// Pass 1 of [`arm_loop`]: every node sends; its particle path leaves `mu` in the new `f` of
/// both pairs and `1 / D` in the acceleration pair's new `w`, for pass 2. Returns the smallest
/// stress and strain of the old velocity lattice (folded as [`key`]s in the same loop).
#[inline(always)]
fn arm_send(
    x: &Cross,
    arm: &Arm,
    ao: &Pair,
    an: &mut Pair,
    vo: &Pair,
    vn: &mut Pair,
    shift: f64,
) -> (f64, f64) {
    let mut lows = Lows::EMPTY;
    let len = ao.u.len();
    assert!(len >= 2 && ao.d.len() == len && ao.w.len() == len && ao.f.len() == len);
    assert!(an.u.len() == len && an.d.len() == len && an.w.len() == len && an.f.len() == len);
    assert!(vo.u.len() == len && vo.d.len() == len && vo.w.len() == len && vo.f.len() == len);
    assert!(vn.u.len() == len && vn.d.len() == len && vn.w.len() == len && vn.f.len() == len);
    let n = len - 1;
    let at = |i: usize| {
        (
            [vo.u[i], vo.d[i], vo.w[i], vo.f[i]],
            [ao.u[i], ao.d[i], ao.w[i], ao.f[i]],
        )
    };
    {
        // The interior, written on slices so that the loop has no bounds checks or calls.
        let (ou, od, ow, of) = (&vo.u[..len], &vo.d[..len], &vo.w[..len], &vo.f[..len]);
        let (oa, ob, op, om) = (&ao.u[..len], &ao.d[..len], &ao.w[..len], &ao.f[..len]);
        let (vl, vr, vm) = (&mut vn.u[..n - 1], &mut vn.d[2..], &mut vn.f[1..n]);
        let (al, ar) = (&mut an.u[..n - 1], &mut an.d[2..]);
        let (am, aq) = (&mut an.f[1..n], &mut an.w[1..n]);
        for j in 0..n - 1 {
            let i = j + 1;
            let (u, d, r, m) = (ou[i], od[i], ow[i], of[i]);
            lows.fold((arm.stress(x, u, d, r), arm.strain(x, u, d, r, m)));
            let v = [ou[i], od[i], ow[i], of[i]];
            let a = [oa[i], ob[i], op[i], om[i]];
            let [vu, vd, mu, au, ad, ma, q] = arm_sent(x, arm, v, a, shift);
            (vl[j], vr[j], vm[j]) = (vu, vd, mu);
            (al[j], ar[j], am[j], aq[j]) = (au, ad, ma, q);
        }
    }
    let (v, a) = at(0);
    let [_, vd, vm, _, ad, am, q] = arm_sent(x, arm, v, a, shift);
    (vn.d[1], vn.f[0], an.d[1], an.f[0], an.w[0]) = (vd, vm, ad, am, q);
    let (v, a) = at(n);
    let [vu, _, vm, au, _, am, q] = arm_sent(x, arm, v, a, shift);
    (vn.u[n - 1], vn.f[n], an.u[n - 1], an.f[n], an.w[n]) = (vu, vm, au, am, q);
    for i in [0, n] {
        lows.fold(stress_strain(x, vo, i));
    }
    lows.values()
}

/// Pass 2 of [`arm_loop`]: every node's new rate, memory and `p`, then the acceleration
/// pair's rate and memory from the new `sigma'`; the free head (`s' = 0`) closes `u'` from its
/// rate. Returns the largest `p` (folded as a [`key`]).
#[inline(always)]
fn arm_arrive<const SQRT: bool>(
    x: &Cross,
    arm: &Arm,
    (ao, vo): (&Pair, &Pair),
    an: &mut Pair,
    vn: &mut Pair,
) -> f64 {
    let len = vn.u.len();
    assert!(vo.w.len() == len && ao.w.len() == len);
    assert!(an.u.len() == len && an.d.len() == len && an.w.len() == len && an.f.len() == len);
    assert!(vn.d.len() == len && vn.w.len() == len && vn.f.len() == len);
    let n = len - 1;
    let mut high = i64::MIN;
    {
        let (nu, nd, nw, nf) = (&vn.u[..n], &vn.d[..n], &mut vn.w[..n], &mut vn.f[..n]);
        let (ua, da, aw, af) = (&an.u[..n], &an.d[..n], &mut an.w[..n], &mut an.f[..n]);
        let (ow, op) = (&vo.w[..n], &ao.w[..n]);
        for i in 0..n {
            let (mu, mu_a) = (nf[i], af[i]);
            let y = mu + arm.half_zt * (nu[i] - nd[i]);
            let lin = (x.k, x.inv_lin);
            let (r, p) = x.arrive_y::<SQRT>(y, lin, ow[i], op[i], aw[i]);
            let ra = (mu_a + arm.half_zt * (ua[i] - da[i])) * arm.compliance(x, p);
            (nw[i], nf[i], aw[i], af[i]) = (r, mu - arm.h * r, p, mu_a - arm.h * ra);
            high = high.max(key(p));
        }
    }
    // The head's stress vanishes: sigma(r') + h r' = mu (K = h), then u' = d' + (1 - theta) dx r'
    // (scalar code, with its own K).
    let (mu, mu_a) = (vn.f[n], an.f[n]);
    let head = (arm.h, arm.head_inv_lin);
    let (r, p) = x.root::<{ cross::STEPS }, SQRT>(mu, head, vo.w[n], Cross::share(ao.w[n]));
    let ra = mu_a / (x.slope(Cross::share(p)) + arm.h);
    (vn.w[n], vn.f[n], an.w[n], an.f[n]) = (r, mu - arm.h * r, p, mu_a - arm.h * ra);
    vn.u[n] = vn.d[n] + arm.sdx * r;
    an.u[n] = an.d[n] + arm.sdx * ra;
    value(high.max(key(p)))
}

/// The AVX2 entry point: the portable code compiled with AVX2 enabled.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{AccelerationHooks, Cross, Order, Pair, Tracking, VelocityHooks};

    #[target_feature(enable = "avx2")]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn cross_steps(
        x: &Cross,
        acc: (&mut [Pair; 3], Order),
        vel: (&mut [Pair; 3], Order),
        ah: &mut impl AccelerationHooks,
        vh: &mut impl VelocityHooks,
        tracking: &mut Tracking,
        peak_p: &mut f64,
    ) {
        super::cross_steps_impl(x, acc, vel, ah, vh, tracking, peak_p);
    }
}

#[cfg(test)]
mod tests {
    use super::{key, value};

    #[test]
    fn keys_are_ordered_as_the_values_and_give_them_back() {
        let sorted = [
            f64::NEG_INFINITY,
            -f64::MAX,
            -1e5,
            -1.0,
            -f64::MIN_POSITIVE,
            -5e-324,
            -0.0,
            0.0,
            5e-324,
            f64::MIN_POSITIVE,
            1.0,
            2.5e7,
            f64::MAX,
            f64::INFINITY,
        ];
        for w in sorted.windows(2) {
            assert!(key(w[0]) < key(w[1]), "{} {}", w[0], w[1]);
        }
        for x in sorted {
            assert_eq!(value(key(x)).to_bits(), x.to_bits());
        }
        // NaNs lie beyond the infinities, by their sign: unlike a float fold, which skips them, a
        // NaN with the sign bit (what 0/0 gives on x86) wins the minimum and a positive one the
        // maximum of `p`, so that step records no new peak (its comparisons are false). Only the
        // checked path can meet one, and it rolls a step with non-finite lattices back.
        assert!(key(f64::NAN) > key(f64::INFINITY));
        assert!(key(-f64::NAN) < key(f64::NEG_INFINITY));
    }
}
