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
//! its own extrema, so each of its roots is bracketed and found by bisection to full precision.

/// Natural frequency of the DRI model in rad/s.
pub const OMEGA: f64 = 52.9;
/// Damping ratio of the DRI model.
pub const ZETA: f64 = 0.224;
/// Standard gravity in m/s2, the DRI's unit.
pub const G: f64 = 9.80665;

/// The DRI model's state and its running maximum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dri {
    /// Deflection `x` in m.
    x: f64,
    /// Deflection rate `x'` in m/s.
    v: f64,
    /// Largest deflection so far (0 at rest).
    max_x: f64,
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

    fn v(&self, t: f64) -> f64 {
        let w = wd();
        let (sn, cs) = (w * t).sin_cos();
        let p = -S * self.ya + w * self.yb;
        let q = -S * self.yb - w * self.ya;
        self.a1 / (OMEGA * OMEGA) + (-S * t).exp() * (p * cs + q * sn)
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
    };

    /// Advances by `h > 0` s with the base acceleration `a0 + a1 tau` (m/s2, m/s3).
    pub fn advance(&mut self, a0: f64, a1: f64, h: f64) {
        let seg = Segment::new(self.x, self.v, a0, a1);
        let mut best = self.max_x.max(seg.x(h));
        let mut lo_end = 0.0;
        while lo_end < h {
            let hi_end = seg.next_break(lo_end, h);
            let (mut lo, mut hi) = (lo_end, hi_end);
            // A maximum of x where x' changes from positive to non-positive.
            if seg.v(lo) > 0.0 && seg.v(hi) <= 0.0 {
                loop {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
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
        self.x = seg.x(h);
        self.v = seg.v(h);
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
        })
    }
}
