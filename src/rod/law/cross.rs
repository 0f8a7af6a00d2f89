//! A strain-rate dependent dashpot (the Cross law) in the Maxwell rod and in the Maxwell arm of
//! the standard linear solid: the paper's first recommendation, "a viscous element in which the
//! viscosity is a function of the strain rate".
//!
//! # Law
//!
//! The dashpot's stress at its own strain rate `r` is
//!
//! ```text
//!   s = sigma(r) = eta(r) r,     eta(r) = eta0 / (1 + (|r| / r_h)^n)
//! ```
//!
//! with `eta0` the `viscosity` (the rate-zero one), `r_h` the `halfViscosityStrainRate` (the
//! viscosity has fallen to half there) and `n` the `viscosityRateExponent`. With `x = |r| / r_h`
//! and `p = x^n`, `q = 1 / (1 + p)`:
//!
//! ```text
//!   sigma(r)  = eta0 r q
//!   sigma'(r) = eta0 (1 + (1 - n) p) / (1 + p)^2 = eta0 q (1 - n (1 - q))
//! ```
//!
//! (`p q = 1 - q`; the second form never overflows). So
//! - for `0 < n < 1`, `sigma' > 0`: the stress grows strictly with the rate, and for large `x`
//!   like `eta0 r_h x^(1 - n)`, without bound, so the law can be inverted for every stress; the
//!   inverse grows like `s^(1 / (1 - n))`;
//! - at `n = 1`, `sigma' = eta0 q^2 > 0` but `sigma -> eta0 r_h`: the stress saturates, and a
//!   larger one has no rate at all (the dashpot would give way);
//! - above 1, `sigma' < 0` once `p > 1 / (n - 1)`: the stress falls with the rate, and the
//!   inverse is not unique.
//!
//! `sigma` is odd, and concave for `r > 0`: `sigma''(r) = -eta0 n x^(n - 1) ((1 + n) + (1 - n)
//! p) / (r_h (1 + p)^3) < 0`.
//!
//! The exponent is restricted to `0.05 <= n <= 0.9` ([`EXPONENT_MIN`], [`EXPONENT_MAX`]): below
//! 0.05 the law differs from the linear dashpot by a nearly constant factor `1 / 2` (a smaller
//! viscosity does the same, more cheaply); at 0.9 the inverse already grows like `s^10`, and
//! the dashpot's tangent viscosity `sigma'` falls like `(1 - n) eta0 x^-n`: closer to 1 the
//! effective relaxation time `sigma' / E` at the rod's stresses would fall below any internal
//! step the grid can afford, and the law approaches the saturation of `n = 1`.
//!
//! # Update
//!
//! In the rod `v_x = s_t / E + r(s)` (the dashpot's rate at the stress `s`), so along the
//! characteristics `d(v -+ s / Z) = +-c r dt`. The trapezoidal rule from `(i +- 1, n)` to
//! `(i, n + 1)` (`c dt = dx`), with the rate `r` carried at every node:
//!
//! ```text
//!   p' + s'/Z + (dx/2) r' = p[i+1] + s[i+1]/Z - (dx/2) r[i+1]
//!   p' - s'/Z - (dx/2) r' = p[i-1] - s[i-1]/Z + (dx/2) r[i-1]
//! ```
//!
//! So each node carries what arrived, `u = p + s/Z + (dx/2) r`, `d = p - s/Z - (dx/2) r`, and its
//! rate `r`, and sends `u - dx r` to the left and `d + dx r` to the right: the transport of the
//! linear Maxwell rod (`sigma(r) = eta0 r` gives its `u, d` and `e`). The new node closes
//! `s' = sigma(r')` with
//!
//! ```text
//!   u' - d' = (2/Z) sigma(r') + dx r'     <=>     sigma(r') + K r' = Y,
//!   K = Z dx / 2,  Y = (Z / 2) (u' - d')
//! ```
//!
//! whose left side is odd, strictly increasing and concave for `r' > 0`: one root, of the sign
//! of `Y`, with `|r'| >= |Y| / (eta0 + K)` (as `sigma(r) <= eta0 r`). Then `s' = (Z/2) (u' - d')
//! - K r'` (no evaluation of the law) and `p' = (u' + d') / 2`.
//!
//! [`Cross::root`] takes Newton steps from the node's own rate one step earlier (the particle path,
//! so the start is `O(dt)` away where the solution is smooth), or from 0 when that rate has the
//! other sign. On a concave increasing function a Newton step from above lands below the root,
//! and steps from below rise monotonically towards it without passing it; the result is kept at
//! or above the lower bound `|Y| / (eta0 + K)` (which is the Newton step from 0). So every
//! iterate lies in `[|Y| / (eta0 + K), root]`, and the error is squared at every step.
//!
//! The rod takes [`STEPS`] = 1 step: the start is `O(dt)` from the root, so the step leaves
//! `O(dt^2)` in `r'`, which enters the next values as `dx r'`, `O(dt^3)` per step: the scheme
//! stays second order (a linearly implicit trapezoidal rule; `tests/rod_cross.rs` measures the
//! order). More steps converge to the root to round-off from any start within a factor of 2 of
//! it (the module's tests), at one power per step.
//!
//! Value bound: `0 <= K |r'| <= |Y|` (`|r'|` at most the root), so `dx r' = lambda (u' - d')`
//! with `0 <= lambda <= 1` and, one step later, `u' - dx r' = (1 - lambda) u' + lambda d'`: a
//! convex combination, growth factor 1, as for the linear laws. The rod's bound covers `u, d` of
//! both pairs; the rate follows from them (`|r| <= |u - d| / dx`) and `p` from the rate, and
//! neither reaches a stress but through `K |r| <= |Y|`, so the stresses stay within `Z` times
//! the bound. The one-division forms of "Cost" multiply a rate by powers of `1 + p`: the rod
//! takes its unchecked steps with this law only while the bound keeps `u, d` below `1e100`
//! (then `|r| / r_h`, `(1 + p)^2` and those products stay far below overflow on every grid the
//! parameters allow), and checks every step for non-finite values above.
//!
//! # Cost
//!
//! Per node and internal step of the Maxwell rod: one division and one power, a square root for
//! the default exponent 0.5 and the project's `exp` and `ln` otherwise. With `P = 1 + p` the
//! law's `q = 1 / P`, `sigma' + K = D / P^2`, `D = eta0 (1 + (1 - n) p) + K P^2`, so the node's
//! `1 / D` at its grid time gives both its `lambda = K P^2 / D` (which it sends) and its next
//! Newton step `g / (sigma' + K) = (eta0 h + (K h - a) P) P / D` ([`Cross::send`],
//! [`Cross::arrive`]: the same step as [`Cross::root`] with one step, rounded otherwise). In
//! the standard linear solid's arm the node's own rate needs `P^2 / D_0` (with `K_0`) and its
//! next step `1 / D`, and the acceleration pair's new rate `P'^2 / D'` of the new `p`: three
//! divisions and one power ([`Arm::factors`], [`Arm::compliance`]); the free head keeps its
//! own scalar solve ([`Cross::root`]). The kernel's passes are plain loops without calls,
//! which the compiler vectorizes in the AVX2 variant (the same source compiled with AVX2
//! enabled: the same bits, tested); the stress and strain extremes fold in the first pass and
//! the largest `p` in the second, as integer keys ordered as the values (a minimum of floats is
//! not a reduction the compiler vectorizes): `benches/rod.rs` (`Cross0.5`, `Cross0.8`,
//! `SLSCross0.5`, `SLSCross0.8`, and their ratios to the linear Maxwell rod against issue 17's
//! targets).
//!
//! # The acceleration pair
//!
//! Differentiated in time the law gives `a_x = S_t / E + r'(s) S` with `r'(s) = 1 / sigma'(r)`:
//! the acceleration pair `(a, S)` no longer moves independently of the stress. It is kept as a
//! linear transport with the node's coefficient `phi = 1 / sigma'` at its grid time, taken from
//! the velocity pair's rate at the same node and time, so the two pairs run in lockstep (the
//! velocity pair does not lag behind for this law). The trapezoidal rule as above, with
//! `phi S` in place of `r`:
//!
//! ```text
//!   u_a = a + S/Z + (dx/2) phi S,   d_a = a - S/Z - (dx/2) phi S,
//!   sent:  u_a - lambda (u_a - d_a),  d_a + lambda (u_a - d_a),   lambda = dx / (2 sigma'/Z + dx)
//! ```
//!
//! (`0 < lambda < 1`: again a convex combination). Each relation is a trapezoidal rule with the
//! exact coefficients at both ends, so the head acceleration `a(L) = u_a = d_a` is second
//! order, and, as for the linear rod, a jump of the input travels as a jump. Between grid times
//! the head acceleration is interpolated as for the linear rod; the corner correction uses the
//! front decay of the rate-zero viscosity, `alpha = E / (2 eta0)`, which is exact for a front
//! running into the rod at rest (its first passage: `phi = 1 / eta0` ahead of it) and an
//! approximation for the reflections, which meet a stressed rod.
//!
//! # Strain
//!
//! The viscous strain integrates `r`; each node carries `f = eps_v - (dt/2) r`, renewed as
//! `f' = f + dt r` (the trapezoidal rule), so `eps = s / E + f + (dt/2) r`.
//!
//! # Relaxation
//!
//! The effective relaxation time at a node is `sigma'(r) / E` (in the standard linear solid's
//! arm `sigma'(r) / (E - E_inf)`), smallest at the largest rate: the rod records the largest
//! `p = (|r| / r_h)^n` reached, and the resolution check uses `eta0 (1 - n (1 - q)) q / E`
//! (or `/ (E - E_inf)`) there.
//!
//! # The standard linear solid
//!
//! With the dashpot in the Maxwell arm (a spring `E_1 = E - E_inf` in series with the dashpot)
//! and a spring `E_inf` in parallel, `theta = E_inf / E`: the arm's stress is `q = sigma(r)`,
//! `s = E_inf eps + q` and `q_t = E_1 (eps_t - r)`, so `s_t = E eps_t - E_1 r`, that is
//! `v_x = s_t / E + (1 - theta) r`. The memory `m = q - (1 - theta) s` has no derivative of `s`:
//! `m_t = E_1 eps_t - E_1 r - (1 - theta) (E eps_t - E_1 r) = -theta E_1 r` along the particle
//! path (`theta = 0` is the Maxwell rod, `m = 0`). The trapezoidal rule along the two
//! characteristics and the particle path to `(i, n + 1)`, with `k_s = (1 - theta) Z dx / 2` and
//! `h = theta E_1 dt / 2`:
//!
//! ```text
//!   p' + s'/Z + ((1 - theta) dx/2) r' = p[i+1] + s[i+1]/Z - ((1 - theta) dx/2) r[i+1]
//!   p' - s'/Z - ((1 - theta) dx/2) r' = p[i-1] - s[i-1]/Z + ((1 - theta) dx/2) r[i-1]
//!   m' = m[i] - h (r[i] + r')
//! ```
//!
//! So a node carries `u = p + s/Z + ((1 - theta) dx/2) r`, `d = p - s/Z - ((1 - theta) dx/2) r`,
//! its rate `r` and its memory `m`, sends `u - (1 - theta) dx r` left and `d + (1 - theta) dx r`
//! right, and keeps `mu = m - h r` on its particle path. With `x = u' - d'`,
//! `s' = (Z/2) x - k_s r'`, and `q' = m' + (1 - theta) s'` closes as
//!
//! ```text
//!   sigma(r') + K r' = Y,   K = h + (1 - theta) k_s,   Y = mu + (1 - theta) (Z / 2) x
//! ```
//!
//! the Maxwell rod's equation with another `K` and `Y` ([`Cross::root`]: the same Newton step,
//! the same bounds); then `m' = mu - h r'`. The free head has `s' = 0`: `x = (1 - theta) dx r'`
//! and `q' = m'`, so `sigma(r') + h r' = mu` (`K = h`; the same solve) and
//! `u' = d' + (1 - theta) dx r'`; the head's `p` is `(u' + d') / 2`. Under a held load the
//! static state `r = 0`, `m = -(1 - theta) s` is an exact fixed point (`Y = 0`), as for the
//! linear solid; the total strain is `(s - q) / E_inf = s / E - m / E_inf`.
//!
//! The acceleration pair `(a, S)` with the arm's `R = r_t = Q / sigma'(r)`, `Q = q_t`, and the
//! memory's rate `M = m_t = -theta E_1 R` is the same system, linear in `(a, S, M)` with the
//! node's `sigma'` from the velocity pair at the same grid time: a node carries `u_a, d_a` as
//! above (with `R`), `M` and the `p` of its rate; its `R` follows from its own variables,
//! `(sigma' + K_0) R = M + (1 - theta) (Z/2) (u_a - d_a)`, `K_0 = (1 - theta) k_s = K - h`, it
//! sends `u_a - (1 - theta) dx R`, `d_a + (1 - theta) dx R`, keeps `mu_a = M - h R`, and the
//! new node takes `R' = (mu_a + (1 - theta) (Z/2) x_a) / (sigma'(r') + K)` (at the head
//! `mu_a / (sigma'(r') + h)`) and `M' = mu_a - h R'`: explicit, given the velocity pair's new
//! rate, and every relation a trapezoidal rule with the exact coefficients at both ends, so the
//! head acceleration is second order as for the Maxwell rod. The corner correction uses the
//! linear solid's front at the rate-zero viscosity (exact on the first passage into the rod at
//! rest).
//!
//! Value bound: the nonlinear arm moves `(1 - theta) dx r = lambda (x + 2 m / ((1 - theta) Z))`
//! with `0 <= lambda <= 1` between the transport variables, which bounds a step's growth only by
//! a factor 2; no useful bound is derived. So the rod checks every step of this law (the
//! checked path of `Rod::advance`: the final lattices are scanned for non-finite values once per
//! communication step, and a non-finite result rolls the step back).

use super::num;

/// Smallest supported `viscosityRateExponent`.
pub const EXPONENT_MIN: f64 = 0.05;
/// Largest supported `viscosityRateExponent`.
pub const EXPONENT_MAX: f64 = 0.9;
/// Smallest supported `halfViscosityStrainRate` in 1/s.
pub const HALF_RATE_MIN: f64 = 1e-6;
/// Largest supported `halfViscosityStrainRate` in 1/s.
pub const HALF_RATE_MAX: f64 = 1e15;

/// Newton steps per node and internal step in the rod (see the module docs).
pub(crate) const STEPS: usize = 1;

/// The constants of the law on the rod's grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cross {
    /// `eta0` in Pa s.
    pub eta0: f64,
    /// `1 / r_h` in s.
    pub inv_rate: f64,
    /// `n`.
    pub n: f64,
    /// The interior solve's `K` in Pa s: `Z dx / 2` (Maxwell), `h + (1 - theta)^2 Z dx / 2`
    /// (standard linear solid).
    pub k: f64,
    /// `1 / (eta0 + K)`.
    pub inv_lin: f64,
    /// `Z / 2`, `2 / Z`.
    pub half_z: f64,
    pub two_over_z: f64,
    /// `dx`, `dt`, `dt / 2`, `1 / E`.
    pub dx: f64,
    pub dt: f64,
    pub half_dt: f64,
    pub inv_e: f64,
    /// The standard linear solid's arm, when the dashpot is in one ([`Arm`]).
    pub arm: Option<Arm>,
    /// `1 / (E - E_inf)` (`1 / E` for the Maxwell rod): the relaxation time per viscosity.
    pub inv_arm: f64,
}

/// The constants of the rate-dependent dashpot in the Maxwell arm of the standard linear solid
/// (see "The standard linear solid" in the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Arm {
    /// `(1 - theta) dx`: a node sends `u - (1 - theta) dx r`, `d + (1 - theta) dx r`.
    pub sdx: f64,
    /// `(1 - theta) Z / 2`: `Y = mu + (1 - theta) (Z / 2) (u' - d')`.
    pub half_zt: f64,
    /// `k_s = (1 - theta) Z dx / 2`: `s = (Z / 2) (u - d) - k_s r`.
    pub ks: f64,
    /// `h = theta (E - E_inf) dt / 2`: the memory's particle path `m' = m - h (r + r')`.
    pub h: f64,
    /// `K_0 = (1 - theta) k_s = K - h`: a node's rate from its own variables.
    pub k0: f64,
    /// `1 / (eta0 + h)`: the free head's lower bound (its `K` is `h`).
    pub head_inv_lin: f64,
    /// `1 / E_inf`.
    pub inv_e_inf: f64,
}

impl Cross {
    pub fn new(
        impedance: f64,
        youngs_modulus: f64,
        viscosity: f64,
        half_rate: f64,
        exponent: f64,
        dx: f64,
    ) -> Cross {
        let k = 0.5 * impedance * dx;
        let dt = dx * impedance / youngs_modulus;
        Cross {
            eta0: viscosity,
            inv_rate: 1.0 / half_rate,
            n: exponent,
            k,
            inv_lin: 1.0 / (viscosity + k),
            half_z: 0.5 * impedance,
            two_over_z: 2.0 / impedance,
            dx,
            dt,
            half_dt: 0.5 * dt,
            inv_e: 1.0 / youngs_modulus,
            arm: None,
            inv_arm: 1.0 / youngs_modulus,
        }
    }

    /// The law in the Maxwell arm of a standard linear solid with the equilibrium modulus
    /// `E_inf` (see the module docs).
    pub fn sls(
        impedance: f64,
        youngs_modulus: f64,
        equilibrium_modulus: f64,
        viscosity: f64,
        (half_rate, exponent): (f64, f64),
        dx: f64,
    ) -> Cross {
        let base = Cross::new(
            impedance,
            youngs_modulus,
            viscosity,
            half_rate,
            exponent,
            dx,
        );
        let theta = equilibrium_modulus / youngs_modulus;
        let one_minus = 1.0 - theta;
        let ks = one_minus * base.k;
        let h = 0.5 * theta * (youngs_modulus - equilibrium_modulus) * base.dt;
        let k0 = one_minus * ks;
        let k = h + k0;
        Cross {
            k,
            inv_lin: 1.0 / (viscosity + k),
            arm: Some(Arm {
                sdx: one_minus * dx,
                half_zt: one_minus * base.half_z,
                ks,
                h,
                k0,
                head_inv_lin: 1.0 / (viscosity + h),
                inv_e_inf: 1.0 / equilibrium_modulus,
            }),
            inv_arm: 1.0 / (youngs_modulus - equilibrium_modulus),
            ..base
        }
    }

    /// `p = (|r| / r_h)^n`.
    #[inline(always)]
    pub fn power(&self, r: f64) -> f64 {
        if self.n == 0.5 {
            (r.abs() * self.inv_rate).sqrt()
        } else {
            num::pow_unit(r.abs() * self.inv_rate, self.n)
        }
    }

    /// `q = 1 / (1 + p)`: `eta(r) / eta0`.
    #[inline(always)]
    pub fn share(p: f64) -> f64 {
        1.0 / (1.0 + p)
    }

    /// `sigma'(r)` from `q`.
    #[inline(always)]
    pub fn slope(&self, q: f64) -> f64 {
        self.eta0 * q * (1.0 - self.n * (1.0 - q))
    }

    /// The dashpot's stress `sigma(r)` from `r` and its `q`.
    #[inline(always)]
    pub fn stress_of(&self, r: f64, q: f64) -> f64 {
        self.eta0 * r * q
    }

    /// The acceleration pair's share `lambda = dx / (2 sigma' / Z + dx)` from `q`.
    #[inline(always)]
    pub fn lambda(&self, q: f64) -> f64 {
        self.dx / (self.two_over_z * self.slope(q) + self.dx)
    }

    /// The stress of a node of the velocity pair from its `(u, d)` and rate `r`.
    #[inline(always)]
    pub fn stress(&self, u: f64, d: f64, r: f64) -> f64 {
        self.half_z * (u - d) - self.k * r
    }

    /// The stress rate of a node of the acceleration pair from its `(u_a, d_a)` and the `q` of
    /// its rate: `S = (Z/2) (1 - lambda) (u_a - d_a)`.
    #[inline(always)]
    pub fn stress_rate(&self, u: f64, d: f64, q: f64) -> f64 {
        self.half_z * (1.0 - self.lambda(q)) * (u - d)
    }

    /// The total strain of a node of the velocity pair.
    #[inline(always)]
    pub fn strain(&self, u: f64, d: f64, r: f64, f: f64) -> f64 {
        self.stress(u, d, r) * self.inv_e + f + self.half_dt * r
    }

    /// What a node of the Maxwell rod with the `p` of its rate needs in one step, with one
    /// division: `(lambda, 1 / D)`, `D = eta0 (1 + (1 - n) p) + K (1 + p)^2`, so that
    /// `sigma' + K = D / (1 + p)^2` and `lambda = K / (sigma' + K) = K (1 + p)^2 / D` (see "Cost"
    /// in the module docs).
    #[inline(always)]
    pub fn send(&self, p: f64) -> (f64, f64) {
        let onep = 1.0 + p;
        let sq = onep * onep;
        let inv = 1.0 / (self.eta0 * (1.0 + (1.0 - self.n) * p) + self.k * sq);
        (self.k * sq * inv, inv)
    }

    /// The Maxwell rod's new rate `r'` and its `p` at a node with `u' - d' = x`: one Newton step
    /// from the node's old rate `r0` with its `p0` and the `1 / D` of [`Cross::send`], written
    /// with that one division (`g / (sigma' + K) = (eta0 h + (K h - a) (1 + p)) (1 + p) / D`);
    /// from the lower bound `a / (eta0 + K)` (the step from 0) when `r0` has the other sign.
    #[inline(always)]
    pub fn arrive<const SQRT: bool>(&self, x: f64, r0: f64, p0: f64, inv: f64) -> (f64, f64) {
        self.arrive_y::<SQRT>(self.half_z * x, (self.k, self.inv_lin), r0, p0, inv)
    }

    /// [`Cross::arrive`] for `sigma(r') + K r' = y` with `lin = (K, 1 / (eta0 + K))` and the
    /// `1 / D` of that `K`.
    #[inline(always)]
    pub fn arrive_y<const SQRT: bool>(
        &self,
        y: f64,
        (k, inv_lin): (f64, f64),
        r0: f64,
        p0: f64,
        inv: f64,
    ) -> (f64, f64) {
        let a = y.abs();
        let lower = a * inv_lin;
        let h = r0.abs();
        let onep = 1.0 + p0;
        let next = h - (self.eta0 * h + (k * h - a) * onep) * onep * inv;
        let same = r0 * y > 0.0;
        let h = if same && next > lower { next } else { lower };
        let p = if SQRT {
            (h * self.inv_rate).sqrt()
        } else {
            self.power(h)
        };
        (h.copysign(y), p)
    }

    /// The new rate `r'` and its `p` of a node with `u' - d' = x`, by `STEPS` Newton steps from
    /// the node's old rate `r0` with its `q0` (see the module docs).
    #[cfg(test)]
    pub fn solve<const STEPS: usize>(&self, x: f64, r0: f64, q0: f64) -> (f64, f64) {
        self.solve_with::<STEPS, false>(x, r0, q0)
    }

    /// [`Cross::solve`], with the power a square root when `SQRT` (for `n = 1/2`, where
    /// [`num::pow`] gives the same bits): code without calls or branches, which the compiler
    /// can vectorize.
    #[cfg(test)]
    pub fn solve_with<const STEPS: usize, const SQRT: bool>(
        &self,
        x: f64,
        r0: f64,
        q0: f64,
    ) -> (f64, f64) {
        self.root::<STEPS, SQRT>(self.half_z * x, (self.k, self.inv_lin), r0, q0)
    }

    /// The rate `r'` with `sigma(r') + K r' = y` and its `p`, by `STEPS` Newton steps from the
    /// old rate `r0` with its `q0`; `lin = (K, 1 / (eta0 + K))`.
    #[inline(always)]
    pub fn root<const STEPS: usize, const SQRT: bool>(
        &self,
        y: f64,
        (k, inv_lin): (f64, f64),
        r0: f64,
        q0: f64,
    ) -> (f64, f64) {
        let a = y.abs();
        let lower = a * inv_lin;
        // The start in magnitudes: the old rate if it has the sign of y, else 0 (q = 1).
        let same = r0 * y > 0.0;
        let (mut h, mut q) = if same { (r0.abs(), q0) } else { (0.0, 1.0) };
        let mut p = 0.0;
        for step in 0..STEPS {
            let g = self.stress_of(h, q) + k * h - a;
            let next = h - g / (self.slope(q) + k);
            h = if next > lower { next } else { lower };
            p = if SQRT {
                (h * self.inv_rate).sqrt()
            } else {
                self.power(h)
            };
            if step + 1 < STEPS {
                q = Self::share(p);
            }
        }
        (h.copysign(y), p)
    }
}

impl Arm {
    /// The stress of a node of the velocity pair from its `(u, d)` and rate `r`.
    #[inline(always)]
    pub fn stress(&self, x: &Cross, u: f64, d: f64, r: f64) -> f64 {
        x.half_z * (u - d) - self.ks * r
    }

    /// The total strain `(theta s - m) / E_inf = s / E - m / E_inf` of a node of the velocity
    /// pair with the memory `m`.
    #[inline(always)]
    pub fn strain(&self, x: &Cross, u: f64, d: f64, r: f64, m: f64) -> f64 {
        self.stress(x, u, d, r) * x.inv_e - m * self.inv_e_inf
    }

    /// What a node with the `p` of its rate needs in one step: `(P^2 / D_0, 1 / D)` with
    /// `P = 1 + p`, `D_0 = eta0 (1 + (1 - n) p) + K_0 P^2` and `D` the same with `K`, so that
    /// `1 / (sigma' + K_0) = P^2 / D_0` and `1 / D` serves the node's next Newton step
    /// ([`Cross::arrive_y`]): two divisions.
    #[inline(always)]
    pub fn factors(&self, x: &Cross, p: f64) -> (f64, f64) {
        let onep = 1.0 + p;
        let sq = onep * onep;
        let base = x.eta0 * (1.0 + (1.0 - x.n) * p);
        (sq / (base + self.k0 * sq), 1.0 / (base + x.k * sq))
    }

    /// `1 / (sigma' + K) = P^2 / D` of the `p` of a node's new rate: one division.
    #[inline(always)]
    pub fn compliance(&self, x: &Cross, p: f64) -> f64 {
        let onep = 1.0 + p;
        let sq = onep * onep;
        sq / (x.eta0 * (1.0 + (1.0 - x.n) * p) + x.k * sq)
    }

    /// A node's rate `R` of the acceleration pair from its `(u_a, d_a)`, memory `M` and the
    /// `P^2 / D_0` of its `p` ([`Arm::factors`]): `(sigma' + K_0) R = M + (1 - theta) (Z / 2)
    /// (u_a - d_a)`.
    #[inline(always)]
    pub fn rate(&self, u: f64, d: f64, m: f64, f0: f64) -> f64 {
        (m + self.half_zt * (u - d)) * f0
    }

    /// The stress rate `S = (Z / 2) (u_a - d_a) - k_s R` of a node of the acceleration pair with
    /// the `p` of its rate.
    #[inline(always)]
    pub fn stress_rate(&self, x: &Cross, u: f64, d: f64, m: f64, p: f64) -> f64 {
        let (f0, _) = self.factors(x, p);
        x.half_z * (u - d) - self.ks * self.rate(u, d, m, f0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's rod at N cells with the given law constants.
    fn law(cells: f64, half_rate: f64, n: f64) -> Cross {
        let (rho, e) = (1855.4, 1.197e6);
        let c = f64::sqrt(e / rho);
        Cross::new(rho * c, e, 1e5, half_rate, n, 0.762 / cells)
    }

    /// The residual of `sigma(r) + K r = Y` relative to `|Y|`.
    fn residual(c: &Cross, r: f64, y: f64) -> f64 {
        let q = Cross::share(c.power(r));
        (c.stress_of(r, q) + c.k * r - y).abs() / y.abs()
    }

    #[test]
    fn the_stress_grows_with_the_rate_below_exponent_one_and_not_above() {
        let c = law(100.0, 1.0, 0.5);
        for n in [EXPONENT_MIN, 0.5, EXPONENT_MAX] {
            let c = Cross { n, ..c };
            let mut last = 0.0;
            for j in 0..400 {
                let r = 10f64.powf(-6.0 + 0.04 * f64::from(j));
                let s = c.stress_of(r, Cross::share(c.power(r)));
                assert!(s > last, "n {n}, r {r}: {s} <= {last}");
                last = s;
                let q = Cross::share(c.power(r));
                assert!(c.slope(q) > 0.0);
            }
        }
        // n = 1.5: the stress falls above p = 2.
        let c = Cross { n: 1.5, ..c };
        let s = |r: f64| c.stress_of(r, Cross::share(c.power(r)));
        assert!(s(100.0) < s(10.0));
    }

    #[test]
    fn newton_from_within_a_factor_of_two_converges_to_round_off_in_six_steps() {
        // Over the exponent range, grids from 10 to 10^4 cells, half rates from 1e-3 to 1e6
        // and stresses from 1e-6 to 1e9 Pa (Y = (Z/2)(u - d) is a stress).
        let mut worst: f64 = 0.0;
        for n in [EXPONENT_MIN, 0.2, 0.5, 0.8, EXPONENT_MAX] {
            for cells in [10.0, 100.0, 1e4] {
                for half_rate in [1e-3, 1.0, 1e6] {
                    let c = law(cells, half_rate, n);
                    for j in 0..=30 {
                        let y = 10f64.powf(-6.0 + 0.5 * f64::from(j));
                        // The root, from many steps.
                        let (root, _) = c.solve::<60>(y / c.half_z, 0.0, 1.0);
                        for start in [0.5 * root, 2.0 * root, 0.0, -root] {
                            let q0 = Cross::share(c.power(start));
                            let (r, _) = c.solve::<6>(y / c.half_z, start, q0);
                            let rel = residual(&c, r, y);
                            worst = worst.max(rel);
                            assert!(rel < 1e-13 || start <= 0.0, "n {n} N {cells} y {y}: {rel}");
                            assert!(
                                r > 0.0 && r <= root * (1.0 + 1e-14),
                                "n {n} N {cells} y {y} start {start}: {r} vs {root}"
                            );
                        }
                    }
                }
            }
        }
        assert!(worst > 0.0, "some rounding must show");
    }

    #[test]
    fn one_step_from_a_start_near_the_root_squares_the_error() {
        for n in [EXPONENT_MIN, 0.5, EXPONENT_MAX] {
            let c = law(100.0, 1.0, n);
            let y = 1e5;
            let (root, _) = c.solve::<60>(y / c.half_z, 0.0, 1.0);
            let one = |delta: f64| {
                let start = root * (1.0 + delta);
                let (r, _) = c.solve::<1>(y / c.half_z, start, Cross::share(c.power(start)));
                ((r - root) / root).abs()
            };
            let (e1, e2) = (one(1e-2), one(1e-3));
            // Quadratic: a tenth of the start's error gives a hundredth of the result's.
            assert!(e2 < 0.02 * e1 && e1 < 1e-3, "n {n}: {e1} {e2}");
        }
    }

    #[test]
    fn the_step_stays_between_the_lower_bound_and_the_root() {
        let c = law(100.0, 1.0, 0.8);
        for y in [-1e7, -3e4, -1.0, 1e-3, 2e5] {
            let (root, _) = c.solve::<60>(y / c.half_z, 0.0, 1.0);
            for start in [-1e6, -1.0, 0.0, 1e-3, 1.0, 1e6] {
                let (r, _) = c.solve::<1>(y / c.half_z, start, Cross::share(c.power(start)));
                assert!(r * y > 0.0 && r.abs() <= root.abs() * (1.0 + 1e-15));
                assert!(c.k * r.abs() <= y.abs() * (1.0 + 1e-15));
                assert!(r.abs() >= y.abs() * c.inv_lin * (1.0 - 1e-15));
            }
        }
        assert_eq!(c.solve::<1>(0.0, 3.0, 0.5).0, 0.0);
    }

    #[test]
    fn the_one_division_step_is_the_newton_step() {
        // `send` and `arrive` against one step of `solve`, over the exponent range, grids,
        // half rates, stresses and starts: the same step, rounded otherwise.
        let mut worst: f64 = 0.0;
        for n in [EXPONENT_MIN, 0.5, 0.8, EXPONENT_MAX] {
            for cells in [10.0, 100.0, 1e4] {
                for half_rate in [1e-3, 1.0, 1e6] {
                    let c = law(cells, half_rate, n);
                    for j in 0..=30 {
                        let y = 10f64.powf(-6.0 + 0.5 * f64::from(j));
                        let (root, _) = c.solve::<60>(y / c.half_z, 0.0, 1.0);
                        for start in [0.5 * root, 0.9 * root, 2.0 * root, -root] {
                            let p0 = c.power(start);
                            let (want, _) = c.solve::<1>(y / c.half_z, start, Cross::share(p0));
                            let (_, inv) = c.send(p0);
                            let (got, p) = c.arrive::<false>(y / c.half_z, start, p0, inv);
                            let rel = ((got - want) / want).abs();
                            worst = worst.max(rel);
                            assert!(rel < 1e-12, "n {n} N {cells} y {y} start {start}: {rel}");
                            assert_eq!(p, c.power(got));
                        }
                    }
                }
            }
        }
        println!("one-division step against the Newton step: {worst:.1e} relative");
        // lambda = dx / (2 sigma' / Z + dx).
        let c = law(100.0, 1.0, 0.8);
        for p in [0.0, 0.3, 10.0, 1e6] {
            let (lambda, _) = c.send(p);
            let want = c.lambda(Cross::share(p));
            assert!(
                ((lambda - want) / want).abs() < 1e-14,
                "p {p}: {lambda} vs {want}"
            );
        }
    }

    #[test]
    fn a_large_half_rate_gives_the_linear_dashpot() {
        let c = law(100.0, 1e12, 0.5);
        let y = 1e5;
        let (r, _) = c.solve::<1>(y / c.half_z, 0.0, 1.0);
        assert_eq!(r, y * c.inv_lin);
    }
}
