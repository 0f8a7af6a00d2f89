//! The standard linear solid (Zener): a spring `E_inf` in parallel with a Maxwell arm (a spring
//! `E - E_inf` and a dashpot `viscosity` in series).
//!
//! # Law
//!
//! ```text
//!   s = E_inf eps + q,     q_t + q / tau = (E - E_inf) eps_t,     tau = viscosity / (E - E_inf)
//! ```
//!
//! `E` is the instantaneous modulus (so `c = sqrt(E / rho)` as for the Maxwell rod), `E_inf` the
//! equilibrium one: under a held load the stress relaxes to `E_inf eps`, so the rod has a static
//! state and stops creeping. With `theta = E_inf / E`: `s_t = E eps_t - q / tau`, so
//! `v_x = eps_t = s_t / E + nu q` with `nu = 1 / (E tau) = (1 - theta) / viscosity`, and
//! `q_t = (1 - theta) s_t - theta q / tau`. The memory `m = q - (1 - theta) s` therefore obeys
//!
//! ```text
//!   m_t = -gamma q,     gamma = theta / tau,     q = m + (1 - theta) s
//! ```
//!
//! along the particle path: no derivative of `s`, so `m` is continuous across wave fronts.
//! `theta = 0` is the Maxwell rod (`m = 0` from rest), `theta = 1` the elastic one.
//!
//! # Update
//!
//! The three relations are integrated by the trapezoidal rule from the old grid time to the new
//! node `(i, n + 1)`: the characteristics from `i + 1` and `i - 1` and the particle path from
//! `i`, with `k = nu dx / 2` (as `c dt = dx`) and `h = gamma dt / 2`:
//!
//! ```text
//!   p' + s'/Z = p[i+1] + s[i+1]/Z - k (q[i+1] + q')
//!   p' - s'/Z = p[i-1] - s[i-1]/Z + k (q[i-1] + q')
//!   m'        = m[i] - h (q[i] + q')
//! ```
//!
//! The third gives `q' = mu[i] + phi s'` with `mu = (m - h q) / (1 + h)` (old values at node
//! `i`) and `phi = (1 - theta) / (1 + h)`. With `r = 1/Z + k phi`, the first two become
//! transports of `u = p + r s`, `d = p - r s` as for the Maxwell rod, plus a share of the
//! memory of the node they arrive at:
//!
//! ```text
//!   u'[i] = U[i+1] - k mu[i],     U = p + s/Z - k q
//!   d'[i] = D[i-1] + k mu[i],     D = p - s/Z + k q
//!   m'[i] = mu[i] - psi s'[i],    psi = 1 - theta - phi = (1 - theta) h / (1 + h)
//! ```
//!
//! The memory is carried as `w = r m`, in the units of `u` and `d` (a velocity or an
//! acceleration), so that the three fields have comparable magnitudes. In the node variables,
//! with `x = u - d` (`= 2 r s`, `r q = w + (1 - theta) x / 2`) and `g = k / r`:
//!
//! ```text
//!   U = u - e x - g w,   D = d + e x + g w,     e  = g (phi + 1 - theta) / 2
//!   r mu = c1 w - c2 x,                          c1 = (1 - h) / (1 + h),
//!                                                c2 = h (1 - theta) / (2 (1 + h))
//!   u' = U[i+1] - g (r mu),   d' = D[i-1] + g (r mu),   w' = r mu - (psi / 2) (u' - d')
//! ```
//!
//! For `theta = 0` this is the Maxwell update (`h = 0`, `phi = 1`, `e = g = 2 k beta`, `w = 0`).
//! Every relation is a trapezoidal rule, so the scheme is second order; it is not exact for
//! `theta = 1` only because that limit has no arm (`k = 0`, and then it is exact).
//!
//! The boundaries act on `u'`, `d'` as for every law (`closure`); the memory of a boundary node
//! follows from its closed `u'`, `d'` by the same `w'` formula (at the free head `u' = d'`).
//!
//! # Steady state
//!
//! Under a held base acceleration `A` the static state `p = 0`, `q = 0`, `s = -rho A (L - x)`,
//! `m = -(1 - theta) s` is an exact fixed point of the discrete update of the velocity pair
//! (carried relative to the base, whose velocity grows by `A dt` a step): then
//! `U = r (1 - g phi) s`, `r mu = -r phi s`, and
//! `u'[i] - u[i] = r (1 - g phi) (s[i+1] - s[i]) - A dt = 0` because `r (1 - g phi) = 1/Z` and
//! `rho dx / Z = dt`.
//!
//! # Strain
//!
//! The total strain follows from the node's variables: `eps = (s - q) / E_inf =
//! (theta s - m) / E_inf`.
//!
//! # Fronts
//!
//! With `b = 1 / tau`, `E*(s) = E - (E - E_inf) b / (s + b)` and the free rod's head
//! acceleration `g^ / cosh(gamma L)`, `gamma = s sqrt(rho / E*(s))`. Expanding
//! `gamma T c = s T + (T / 2) delta + T (delta b / 2 - 3 delta^2 / 8) / s + ...` with
//! `delta = (1 - theta) b` gives the decay `alpha = delta / 2` and the slope term
//! `alpha lambda / 2 = (1 - theta) (1 + 3 theta) b^2 / 8` (`lambda = alpha` for `theta = 0`).
//!
//! # Value bound
//!
//! In the largest magnitude `B` of `u, d, w`: `|U|, |D| <= (1 + g) B`, `|r mu| <= (c1 + 2 c2) B`,
//! so `|u'|, |d'| <= (1 + g + g (c1 + 2 c2)) B` and
//! `|w'| <= (c1 + 2 c2) (1 + psi g) B + psi (1 + g) B` (interior), and at the base, where
//! `d'[0] = 2 p - u'[0]`, `|w'[0]| <= (c1 + 2 c2) B + psi (|u'[0]| + |p|)`. The largest of these
//! factors is [`super::Coeffs::growth`]; the input enters with at most `(2 + psi) |p|`.

use super::{Coeffs, Front, Memory, Strain};

/// The constants the update depends on.
pub(crate) struct Constants {
    pub impedance: f64,
    pub youngs_modulus: f64,
    pub equilibrium_modulus: f64,
    pub viscosity: f64,
    pub dx: f64,
    pub dt: f64,
}

/// The relaxation time `tau = viscosity / (E - E_inf)` of the Maxwell arm, in s.
pub(crate) fn relaxation_time(
    youngs_modulus: f64,
    equilibrium_modulus: f64,
    viscosity: f64,
) -> f64 {
    viscosity / (youngs_modulus - equilibrium_modulus)
}

/// The update coefficients (see the module docs).
pub(crate) fn coeffs(k: &Constants) -> Coeffs {
    let theta = k.equilibrium_modulus / k.youngs_modulus;
    let one_minus = 1.0 - theta;
    let b = 1.0 / relaxation_time(k.youngs_modulus, k.equilibrium_modulus, k.viscosity);
    let nu = one_minus / k.viscosity;
    let kk = 0.5 * nu * k.dx;
    let h = 0.5 * theta * b * k.dt;
    let phi = one_minus / (1.0 + h);
    let r = 1.0 / k.impedance + kk * phi;
    let g = kk / r;
    let c1 = (1.0 - h) / (1.0 + h);
    let c2 = h * one_minus / (2.0 * (1.0 + h));
    let psi = 0.5 * one_minus * h / (1.0 + h);
    let alpha = 0.5 * one_minus * b;
    let m1 = c1.abs() + 2.0 * c2.abs();
    let transport = 1.0 + g;
    let growth = (transport + g * m1)
        .max(m1 * (1.0 + 2.0 * psi * g) + 2.0 * psi * transport)
        .max(m1 + 2.0 * psi * (transport + g * m1));
    Coeffs {
        beta: 1.0 / (2.0 * r),
        r,
        e: 0.5 * g * (phi + one_minus),
        mem: Some(Memory { g, c1, c2, psi }),
        front: Front {
            alpha,
            // alpha lambda / 2 = (1 - theta) (1 + 3 theta) b^2 / 8.
            lambda: 0.25 * one_minus * (1.0 + 3.0 * theta) * b * b / alpha,
        },
        growth,
        inject: 2.0 + 2.0 * psi,
        // eps = (s - q) / E_inf = (theta s - m) / E_inf, s = beta x, m = w / r.
        strain: Strain::Memory {
            a1: 1.0 / (2.0 * r) / k.youngs_modulus,
            a2: 1.0 / (r * k.equilibrium_modulus),
        },
        cross: None,
    }
}

/// `r mu` of a node: the part of its memory that the particle path keeps.
#[inline(always)]
pub(crate) fn kept(m: &Memory, x: f64, w: f64) -> f64 {
    m.c1 * w - m.c2 * x
}

/// What a node `(u, d, w)` with `x = u - d` sends: `U` to the left and `D` to the right.
#[inline(always)]
pub(crate) fn sent(e: f64, m: &Memory, u: f64, d: f64, x: f64, w: f64) -> (f64, f64) {
    let t = e * x + m.g * w;
    (u - t, d + t)
}

/// The new memory of a node from its kept part `r mu` and its new `u' - d'`.
#[inline(always)]
pub(crate) fn renewed(m: &Memory, kept: f64, x_new: f64) -> f64 {
    kept - m.psi * x_new
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(equilibrium_modulus: f64) -> Constants {
        let (rho, e) = (1855.4, 1.197e6);
        let c = f64::sqrt(e / rho);
        let dx = 0.762 / 100.0;
        Constants {
            impedance: rho * c,
            youngs_modulus: e,
            equilibrium_modulus,
            viscosity: 1e5,
            dx,
            dt: dx / c,
        }
    }

    #[test]
    fn zero_equilibrium_modulus_gives_the_maxwell_coefficients() {
        let k = paper(0.0);
        let sls = coeffs(&k);
        let mx =
            super::super::maxwell::coeffs(k.impedance, 1.0 / k.viscosity, k.youngs_modulus, k.dx);
        let m = sls.mem.unwrap();
        for (a, b) in [
            (sls.beta, mx.beta),
            (sls.r, mx.r),
            (sls.e, mx.e),
            (m.g, mx.e),
        ] {
            assert!((a - b).abs() <= 1e-15 * b.abs(), "{a} vs {b}");
        }
        assert_eq!((m.c1, m.c2, m.psi), (1.0, 0.0, 0.0));
        assert!((sls.front.alpha - mx.front.alpha).abs() <= 1e-15 * mx.front.alpha);
        assert!((sls.front.lambda - mx.front.lambda).abs() <= 1e-12 * mx.front.lambda);
    }

    #[test]
    fn the_static_state_is_a_fixed_point() {
        // Static stress s at node i and s + ds at node i + 1 (p = 0, q = 0): the velocity pair's
        // u' must exceed u by ds / Z, which the base's velocity increment A dt = ds / Z cancels,
        // and the memory must stay.
        let k = paper(0.4e6);
        let c = coeffs(&k);
        let m = c.mem.unwrap();
        let theta = k.equilibrium_modulus / k.youngs_modulus;
        let node = |s: f64| (c.r * s, -c.r * s, -c.r * (1.0 - theta) * s);
        let (s, ds) = (-3.0e4, -250.0);
        let (ui, di, wi) = node(s);
        let (ur, dr, wr) = node(s + ds);
        let (big_u, _) = sent(c.e, &m, ur, dr, ur - dr, wr);
        let mu = kept(&m, ui - di, wi);
        let rise = (big_u - m.g * mu) - ui;
        let expected = ds / k.impedance;
        assert!(
            (rise - expected).abs() <= 1e-9 * expected.abs(),
            "{rise} vs {expected}"
        );
        let w_new = renewed(&m, mu, ui - di);
        assert!((w_new - wi).abs() <= 1e-12 * wi.abs(), "{w_new} vs {wi}");
    }

    #[test]
    fn one_step_grows_the_largest_magnitude_by_at_most_the_growth_factor() {
        let c = coeffs(&paper(0.4e6));
        let m = c.mem.unwrap();
        assert!(c.growth > 1.0 && c.growth < 1.01, "{}", c.growth);
        // Every sign pattern of the nine old values at the bound 1, interior node.
        for bits in 0..512u32 {
            let v = |i: u32| if bits >> i & 1 == 1 { 1.0 } else { -1.0 };
            let (ur, dr, wr) = (v(0), v(1), v(2));
            let (uc, dc, wc) = (v(3), v(4), v(5));
            let (ul, dl, wl) = (v(6), v(7), v(8));
            let (big_u, _) = sent(c.e, &m, ur, dr, ur - dr, wr);
            let (_, big_d) = sent(c.e, &m, ul, dl, ul - dl, wl);
            let mu = kept(&m, uc - dc, wc);
            let (un, dn) = (big_u - m.g * mu, big_d + m.g * mu);
            let wn = renewed(&m, mu, un - dn);
            for x in [un, dn, wn] {
                assert!(x.abs() <= c.growth * (1.0 + 1e-15), "{x} > {}", c.growth);
            }
        }
    }
}
