//! The rate-dependent Maxwell rod's internal steps (see [`crate::rod::law::cross`]): both pairs
//! in lockstep, since the nonlinear dashpot couples them.

use super::{
    for_chunks, two, Acc, AccelerationHooks, Kernel, Order, Pair, Tracking, VelocityHooks, LANES,
};
use crate::rod::closure;
use crate::rod::law::cross::{self, Arm, Cross};

/// The stress and strain extremes of the rate-dependent Maxwell rod's velocity lattice `lat`
/// into `tracking`, `k` internal steps after the first (see [`super::law::cross`]).
pub(crate) fn cross_track(x: &Cross, lat: &Pair, tracking: &mut Tracking, k: u64) {
    let (mut lo, mut node, mut hi) = (f64::INFINITY, 0, f64::NEG_INFINITY);
    let (mut elo, mut enode) = (f64::INFINITY, 0);
    if let Some(arm) = &x.arm {
        return arm_track(x, arm, lat, tracking, k);
    }
    for i in 0..lat.u.len() {
        let s = x.stress(lat.u[i], lat.d[i], lat.w[i]);
        if s < lo {
            (lo, node) = (s, i);
        }
        if s > hi {
            hi = s;
        }
        let eps = x.strain(lat.u[i], lat.d[i], lat.w[i], lat.f[i]);
        if eps < elo {
            (elo, enode) = (eps, i);
        }
    }
    if lo < tracking.peak {
        tracking.peak = lo;
        tracking.found = Some((node, k));
    }
    let abs = hi.max(-lo);
    if abs > tracking.max_abs {
        tracking.max_abs = abs;
    }
    let hip = x.stress(lat.u[0], lat.d[0], lat.w[0]);
    if hip < tracking.hip {
        tracking.hip = hip;
    }
    if elo < tracking.strain {
        tracking.strain = elo;
        tracking.strain_hint = enode;
        tracking.strain_found = Some((enode, k));
    }
}

/// [`cross_track`] for the dashpot in the standard linear solid's arm.
fn arm_track(x: &Cross, arm: &Arm, lat: &Pair, tracking: &mut Tracking, k: u64) {
    let (mut lo, mut node, mut hi) = (f64::INFINITY, 0, f64::NEG_INFINITY);
    let (mut elo, mut enode) = (f64::INFINITY, 0);
    for i in 0..lat.u.len() {
        let s = arm.stress(x, lat.u[i], lat.d[i], lat.w[i]);
        if s < lo {
            (lo, node) = (s, i);
        }
        if s > hi {
            hi = s;
        }
        let eps = arm.strain(x, lat.u[i], lat.d[i], lat.w[i], lat.f[i]);
        if eps < elo {
            (elo, enode) = (eps, i);
        }
    }
    if lo < tracking.peak {
        tracking.peak = lo;
        tracking.found = Some((node, k));
    }
    let abs = hi.max(-lo);
    if abs > tracking.max_abs {
        tracking.max_abs = abs;
    }
    let hip = arm.stress(x, lat.u[0], lat.d[0], lat.w[0]);
    if hip < tracking.hip {
        tracking.hip = hip;
    }
    if elo < tracking.strain {
        tracking.strain = elo;
        tracking.strain_hint = enode;
        tracking.strain_found = Some((enode, k));
    }
}

/// The internal steps of both pairs of the rate-dependent Maxwell rod, in lockstep (see
/// [`super::law::cross`]): the velocity pair's lattices `vel` in `vel_order`, the acceleration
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
        cross_track(x, vo, tracking, k);
        cross_send(x, ao, an, vo, vn, shift);
        // The closures: the base's prescribed p (0 relative to the base, the input for the
        // acceleration pair), the free head's s = 0.
        vn.d[0] = closure::base(vn.u[0], 0.0);
        an.d[0] = closure::base(an.u[0], base);
        vn.u[n] = closure::free_head(vn.d[n]);
        an.u[n] = closure::free_head(an.d[n]);
        let pmax = cross_arrive::<SQRT>(x, vo, an, vn);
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
/// acceleration pair `u_a - lambda x_a`, `d_a + lambda x_a`), renews its viscous-strain field,
/// and leaves its `q` in the acceleration pair's new `w` for pass 2.
#[inline(always)]
fn cross_send(x: &Cross, ao: &Pair, an: &mut Pair, vo: &Pair, vn: &mut Pair, shift: f64) {
    let len = ao.u.len();
    assert!(len >= 2 && ao.d.len() == len && ao.w.len() == len);
    assert!(an.u.len() == len && an.d.len() == len && an.w.len() == len);
    assert!(vo.u.len() == len && vo.d.len() == len && vo.w.len() == len && vo.f.len() == len);
    assert!(vn.u.len() == len && vn.d.len() == len && vn.w.len() == len && vn.f.len() == len);
    let n = len - 1;
    // Interior nodes send both ways (the same operations as `send_one` below, written out so
    // that the loop has no calls).
    {
        let (ou, od, ow, oa, ob, op) = (
            &vo.u[..],
            &vo.d[..],
            &vo.w[..],
            &ao.u[..],
            &ao.d[..],
            &ao.w[..],
        );
        let (vl, vr) = (&mut vn.u[..n - 1], &mut vn.d[2..]);
        let (al, ar) = (&mut an.u[..n - 1], &mut an.d[2..]);
        let aq = &mut an.w[1..n];
        for j in 0..n - 1 {
            let i = j + 1;
            let r = ow[i];
            let q = Cross::share(op[i]);
            let lambda = x.lambda(q);
            let xa = oa[i] - ob[i];
            let t = x.dx * r;
            vl[j] = (ou[i] - t) - shift;
            vr[j] = (od[i] + t) - shift;
            al[j] = oa[i] - lambda * xa;
            ar[j] = ob[i] + lambda * xa;
            aq[j] = q;
        }
    }
    let send_one = |i: usize| {
        let r = vo.w[i];
        let q = Cross::share(ao.w[i]);
        let lambda = x.lambda(q);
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
    for i in 0..len {
        vn.f[i] = vo.f[i] + x.dt * vo.w[i];
    }
}

/// Pass 2 of [`cross_steps`]: every node's new rate and its `p`, from its old rate and `q`;
/// returns the largest `p` (folded per lane, as the extremes).
#[inline(always)]
fn cross_arrive<const SQRT: bool>(x: &Cross, vo: &Pair, an: &mut Pair, vn: &mut Pair) -> f64 {
    let len = vo.u.len();
    assert!(vo.w.len() == len && an.w.len() == len);
    assert!(vn.u.len() == len && vn.d.len() == len && vn.w.len() == len);
    let (nu, nd, nw, ow, aw) = (
        &vn.u[..len],
        &vn.d[..len],
        &mut vn.w[..len],
        &vo.w[..len],
        &mut an.w[..len],
    );
    for i in 0..len {
        let (r, p) = x.solve_with::<{ cross::STEPS }, SQRT>(nu[i] - nd[i], ow[i], aw[i]);
        nw[i] = r;
        aw[i] = p;
    }
    // p >= 0, and the order of a maximum does not matter.
    let mut acc = Acc::EMPTY;
    if len < LANES {
        (0..len).for_each(|i| acc.fold(i, aw[i]));
    } else {
        for_chunks(len, |o| (0..LANES).for_each(|l| acc.fold(l, aw[o + l])));
    }
    acc.reduce().1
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
        arm_track(x, arm, vo, tracking, k);
        arm_send(x, arm, ao, an, vo, vn, shift);
        vn.d[0] = closure::base(vn.u[0], 0.0);
        an.d[0] = closure::base(an.u[0], base);
        let pmax = arm_arrive::<SQRT>(x, arm, vo, an, vn);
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
/// `(U_a, D_a, mu_a, q)` of the acceleration pair (`mu = m - h r`, the memory's particle path
/// before the new rate).
#[inline(always)]
fn arm_sent(x: &Cross, arm: &Arm, o: (&Pair, &Pair), i: usize, shift: f64) -> [f64; 7] {
    let (ao, vo) = o;
    let r = vo.w[i];
    let t = arm.sdx * r;
    let q = Cross::share(ao.w[i]);
    let ra = arm.rate(x, ao.u[i], ao.d[i], ao.f[i], q);
    let ta = arm.sdx * ra;
    [
        (vo.u[i] - t) - shift,
        (vo.d[i] + t) - shift,
        vo.f[i] - arm.h * r,
        ao.u[i] - ta,
        ao.d[i] + ta,
        ao.f[i] - arm.h * ra,
        q,
    ]
}

/// Pass 1 of [`arm_loop`]: every node sends; its particle path leaves `mu` in the new `f` of
/// both pairs and `q` in the acceleration pair's new `w`, for pass 2.
#[inline(always)]
fn arm_send(x: &Cross, arm: &Arm, ao: &Pair, an: &mut Pair, vo: &Pair, vn: &mut Pair, shift: f64) {
    let len = ao.u.len();
    assert!(len >= 2 && ao.d.len() == len && ao.w.len() == len && ao.f.len() == len);
    assert!(an.u.len() == len && an.d.len() == len && an.w.len() == len && an.f.len() == len);
    assert!(vo.u.len() == len && vo.d.len() == len && vo.w.len() == len && vo.f.len() == len);
    assert!(vn.u.len() == len && vn.d.len() == len && vn.w.len() == len && vn.f.len() == len);
    let n = len - 1;
    for i in 1..n {
        let [vu, vd, vm, au, ad, am, q] = arm_sent(x, arm, (ao, vo), i, shift);
        (vn.u[i - 1], vn.d[i + 1], vn.f[i]) = (vu, vd, vm);
        (an.u[i - 1], an.d[i + 1], an.f[i], an.w[i]) = (au, ad, am, q);
    }
    let [_, vd, vm, _, ad, am, q] = arm_sent(x, arm, (ao, vo), 0, shift);
    (vn.d[1], vn.f[0], an.d[1], an.f[0], an.w[0]) = (vd, vm, ad, am, q);
    let [vu, _, vm, au, _, am, q] = arm_sent(x, arm, (ao, vo), n, shift);
    (vn.u[n - 1], vn.f[n], an.u[n - 1], an.f[n], an.w[n]) = (vu, vm, au, am, q);
}

/// Pass 2 of [`arm_loop`]: every node's new rate, memory and `p`, then the acceleration
/// pair's rate and memory from the new `sigma'`; the free head (`s' = 0`) closes `u'` from its
/// rate. Returns the largest `p`.
#[inline(always)]
fn arm_arrive<const SQRT: bool>(
    x: &Cross,
    arm: &Arm,
    vo: &Pair,
    an: &mut Pair,
    vn: &mut Pair,
) -> f64 {
    let len = vn.u.len();
    assert!(vo.w.len() == len);
    assert!(an.u.len() == len && an.d.len() == len && an.w.len() == len && an.f.len() == len);
    assert!(vn.d.len() == len && vn.w.len() == len && vn.f.len() == len);
    let n = len - 1;
    let mut peak: f64 = 0.0;
    // The head's stress vanishes: sigma(r') + h r' = mu (K = h), then u' = d' + (1 - theta) dx r'.
    let (k_head, k_body) = ((arm.h, arm.head_inv_lin), (x.k, x.inv_lin));
    for i in 0..len {
        let head = i == n;
        let (y, lin) = if head {
            (vn.f[i], k_head)
        } else {
            (vn.f[i] + arm.half_zt * (vn.u[i] - vn.d[i]), k_body)
        };
        let q0 = an.w[i];
        let (r, p) = x.root::<{ cross::STEPS }, SQRT>(y, lin, vo.w[i], q0);
        let mu = vn.f[i];
        vn.w[i] = r;
        vn.f[i] = mu - arm.h * r;
        an.w[i] = p;
        peak = peak.max(p);
        let slope = x.slope(Cross::share(p)) + lin.0;
        let mu_a = an.f[i];
        let ra = if head {
            mu_a / slope
        } else {
            (mu_a + arm.half_zt * (an.u[i] - an.d[i])) / slope
        };
        an.f[i] = mu_a - arm.h * ra;
        if head {
            vn.u[i] = vn.d[i] + arm.sdx * r;
            an.u[i] = an.d[i] + arm.sdx * ra;
        }
    }
    peak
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
