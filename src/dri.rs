//! The Dynamic Response Index (DRI) of the ejection-seat specifications: a single-degree-of-
//! freedom spine model driven by the same base acceleration as the rod,
//!
//! ```text
//!   x'' + 2 zeta omega x' + omega^2 x = a(t),    omega = 52.9 rad/s, zeta = 0.224,
//!   DRI = omega^2 max(x) / g,                     g = 9.80665 m/s2,
//! ```
//!
//! with `x` the spinal deflection (positive in compression for a positive, upward, base
//! acceleration) and `a` the kinematic base acceleration (0 at rest, gravity not included). A DRI
//! of 18 corresponds to about a 5 % risk of spinal injury (the limit of the seat specifications).
//!
//! Each communication step is solved exactly for the input `a0 + a1 tau` over `[0, h]`: with the
//! particular solution `x_p = (a0 + a1 tau) / omega^2 - 2 zeta a1 / omega^3`, the rest `y = x - x_p`
//! is a free damped oscillation `exp(-s tau) (A cos(wd tau) + B sin(wd tau))`, `s = zeta omega`,
//! `wd = omega sqrt(1 - zeta^2)`. The maximum within the step is taken where `x' = 0`:
//! `x' = a1 / omega^2 + exp(-s tau) R cos(wd tau - phi)` is monotone between the known times of
//! its own extrema, so each of its roots is bracketed and found by bisection.
//!
//! The step is linear in `(x, x', a0, a1)`: its matrix is kept for the last `h`, so that a host's
//! fixed step costs a few products instead of exponentials and sines. The search for a maximum
//! inside the step runs only when one can be there: when `x'` falls from positive to
//! non-positive over the step, or when `x''` is not clearly of one sign at both ends (then an
//! extremum of `x'` may lie inside). For a step shorter than half a period of the oscillation
//! (`pi / wd`, about 61 ms) `x''` has at most one root inside, so one sign at both ends proves
//! `x'` monotone and the end values decide.

/// Natural frequency of the DRI model in rad/s.
pub const OMEGA: f64 = 52.9;
/// Damping ratio of the DRI model.
pub const ZETA: f64 = 0.224;
/// Standard gravity in m/s2, the DRI's unit.
pub const G: f64 = 9.80665;

/// The DRI model's state and its running maximum.
#[derive(Clone, Copy, Debug)]
pub struct Dri {
    /// Deflection `x` in m.
    x: f64,
    /// Deflection rate `x'` in m/s.
    v: f64,
    /// Largest deflection so far (0 at rest).
    max_x: f64,
    /// The step's matrix for the last step size (not state: derived from `h` alone).
    map: StepMap,
}

impl PartialEq for Dri {
    fn eq(&self, other: &Dri) -> bool {
        self.to_array() == other.to_array()
    }
}

/// `[x(h), x'(h)] = m [x, x', a0, a1]` for one step size `h`.
#[derive(Clone, Copy, Debug)]
struct StepMap {
    h: f64,
    m: [[f64; 4]; 2],
}

impl StepMap {
    /// No step size yet (NaN never equals a step size).
    const NONE: StepMap = StepMap {
        h: f64::NAN,
        m: [[0.0; 4]; 2],
    };

    /// The columns are the exact solution for each unit initial value and input.
    fn new(h: f64) -> StepMap {
        let mut m = [[0.0; 4]; 2];
        for k in 0..4 {
            let mut e = [0.0; 4];
            e[k] = 1.0;
            let seg = Segment::new(e[0], e[1], e[2], e[3]);
            m[0][k] = seg.x(h);
            m[1][k] = seg.v(h);
        }
        StepMap { h, m }
    }

    fn apply(&self, y: [f64; 4]) -> (f64, f64) {
        let row = |r: &[f64; 4]| r[0] * y[0] + r[1] * y[1] + r[2] * y[2] + r[3] * y[3];
        (row(&self.m[0]), row(&self.m[1]))
    }
}

impl Default for Dri {
    fn default() -> Self {
        Dri::REST
    }
}

/// `x(tau)` and `x'(tau)` within one step.
struct Segment {
    a0: f64,
    a1: f64,
    /// Free-oscillation coefficients of `y = x - x_p`.
    ya: f64,
    yb: f64,
}

const S: f64 = ZETA * OMEGA;

fn wd() -> f64 {
    OMEGA * (1.0 - ZETA * ZETA).sqrt()
}

impl Segment {
    fn new(x0: f64, v0: f64, a0: f64, a1: f64) -> Segment {
        let w2 = OMEGA * OMEGA;
        let xp0 = a0 / w2 - 2.0 * ZETA * a1 / (w2 * OMEGA);
        let y0 = x0 - xp0;
        let yv0 = v0 - a1 / w2;
        Segment {
            a0,
            a1,
            ya: y0,
            yb: (yv0 + S * y0) / wd(),
        }
    }

    fn x(&self, t: f64) -> f64 {
        let w2 = OMEGA * OMEGA;
        let xp = (self.a0 + self.a1 * t) / w2 - 2.0 * ZETA * self.a1 / (w2 * OMEGA);
        let (sn, cs) = (wd() * t).sin_cos();
        xp + (-S * t).exp() * (self.ya * cs + self.yb * sn)
    }

    /// `x' = a1 / omega^2 + exp(-s t) (p cos(wd t) + q sin(wd t))`.
    fn p(&self) -> f64 {
        -S * self.ya + wd() * self.yb
    }

    fn q(&self) -> f64 {
        -S * self.yb - wd() * self.ya
    }

    fn v(&self, t: f64) -> f64 {
        let (sn, cs) = (wd() * t).sin_cos();
        self.a1 / (OMEGA * OMEGA) + (-S * t).exp() * (self.p() * cs + self.q() * sn)
    }

    /// The first time after `t` (or `h` if none before it) where the oscillatory part of `x'`
    /// has an extremum: `x'` is monotone between consecutive ones.
    fn next_break(&self, t: f64, h: f64) -> f64 {
        let w = wd();
        let p = -S * self.ya + w * self.yb;
        let q = -S * self.yb - w * self.ya;
        // d/dt [exp(-S t)(p cos + q sin)] = exp(-S t)(c1 cos(w t) + c2 sin(w t)), zero where
        // w t = atan2(-c1, c2) + k pi.
        let (c1, c2) = (w * q - S * p, -w * p - S * q);
        if c1 == 0.0 && c2 == 0.0 {
            return h;
        }
        let pi = std::f64::consts::PI;
        let base = (-c1).atan2(c2).rem_euclid(pi);
        let k = ((w * t - base) / pi).floor() + 1.0;
        let next = (base + k.max(0.0) * pi) / w;
        // Guard against rounding landing on `t` itself.
        let next = if next <= t {
            (base + (k.max(0.0) + 1.0) * pi) / w
        } else {
            next
        };
        next.min(h)
    }
}

impl Dri {
    /// At rest, no deflection seen.
    pub const REST: Dri = Dri {
        x: 0.0,
        v: 0.0,
        max_x: 0.0,
        map: StepMap::NONE,
    };

    /// Advances by `h > 0` s with the base acceleration `a0 + a1 tau` (m/s2, m/s3).
    pub fn advance(&mut self, a0: f64, a1: f64, h: f64) {
        if self.map.h != h {
            self.map = StepMap::new(h);
        }
        let (x1, v1) = self.map.apply([self.x, self.v, a0, a1]);
        let w2 = OMEGA * OMEGA;
        // x'' at both ends, and how far from 0 rounding could put it.
        let acc = |x: f64, v: f64, a: f64| {
            let (d, s) = (2.0 * ZETA * OMEGA * v, w2 * x);
            (a - d - s, 1e-9 * (a.abs() + d.abs() + s.abs()))
        };
        let (c0, e0) = acc(self.x, self.v, a0);
        let (c1, e1) = acc(x1, v1, a0 + a1 * h);
        let one_sign = (c0 > e0 && c1 > e1) || (c0 < -e0 && c1 < -e1);
        let falls = self.v > 0.0 && v1 <= 0.0;
        // x' = a1 / w2 + its oscillation, whose amplitude only decays: `r0` at the start.
        let seg = Segment::new(self.x, self.v, a0, a1);
        let drift = a1 / w2;
        let r0 = (seg.p() * seg.p() + seg.q() * seg.q()).sqrt();
        // Over the step x rises by at most h max(x', 0) above its start.
        let bound = self.x.max(x1) + h * (drift + r0).max(0.0) * (1.0 + 1e-12);
        let quiet = bound <= self.max_x // the step cannot raise the maximum
            || drift - r0 > 0.0 // x' > 0 throughout
            || drift + r0 <= 0.0 // x' <= 0 throughout
            || (h < std::f64::consts::PI / wd() && one_sign && !falls); // x' monotone
        if quiet {
            // The maximum over the step is at one of its ends.
            self.max_x = self.max_x.max(x1);
            self.x = x1;
            self.v = v1;
            return;
        }
        self.advance_searching(a0, a1, h, (x1, v1));
    }

    /// The general step: the maximum inside the step, between the monotone pieces of `x'`.
    /// (Rare: out of line, so that the usual step stays short.)
    #[cold]
    #[inline(never)]
    fn advance_searching(&mut self, a0: f64, a1: f64, h: f64, (x1, v1): (f64, f64)) {
        let seg = Segment::new(self.x, self.v, a0, a1);
        let mut best = self.max_x.max(x1);
        let mut lo_end = 0.0;
        while lo_end < h {
            let hi_end = seg.next_break(lo_end, h);
            let (mut lo, mut hi) = (lo_end, hi_end);
            // A maximum of x where x' changes from positive to non-positive.
            if seg.v(lo) > 0.0 && seg.v(hi) <= 0.0 {
                // x is flat at its maximum: a bracket of 2^-30 h leaves an error of about
                // x'' (1e-9 h)^2 / 2, far below rounding.
                let width = h * (1.0 / (1u64 << 30) as f64);
                loop {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi || hi - lo <= width {
                        break;
                    }
                    if seg.v(mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                best = best.max(seg.x(lo)).max(seg.x(hi));
            }
            lo_end = hi_end;
        }
        self.max_x = best;
        self.x = x1;
        self.v = v1;
    }

    /// The running Dynamic Response Index, `omega^2 max(x) / g` (dimensionless).
    pub fn index(&self) -> f64 {
        OMEGA * OMEGA * self.max_x / G
    }

    /// The current deflection `x` in m.
    pub fn deflection(&self) -> f64 {
        self.x
    }

    /// The current deflection rate `x'` in m/s.
    pub fn deflection_rate(&self) -> f64 {
        self.v
    }

    /// All state as numbers, for FMU states: `[x, x', max x]`.
    pub fn to_array(&self) -> [f64; 3] {
        [self.x, self.v, self.max_x]
    }

    /// The inverse of [`Dri::to_array`]; `None` unless every number is finite.
    pub fn from_array(a: [f64; 3]) -> Option<Dri> {
        a.iter().all(|x| x.is_finite()).then_some(Dri {
            x: a[0],
            v: a[1],
            max_x: a[2],
            map: StepMap::NONE,
        })
    }
}
