//! The material laws: what each contributes to the characteristic scheme.
//!
//! Every law of this rod is linear viscoelastic with the instantaneous modulus `E`, so the wave
//! speed is `c = sqrt(E / rho)` for all of them and the grid `dt = dx / c` is shared. With
//! velocity `v`, stress `s` and the law's viscous stress `q`, the momentum balance and the law give
//!
//! ```text
//!   v_t = s_x / rho,     v_x = s_t / E + nu q
//! ```
//!
//! where `nu q` is the viscous strain rate (`nu = 1 / (E tau)`, `tau` the relaxation time of the
//! law's Maxwell arm). Along the characteristics, with `Z = rho c`,
//!
//! ```text
//!   dx/dt = +c:  d(v - s/Z) = +c nu q dt,      dx/dt = -c:  d(v + s/Z) = -c nu q dt
//! ```
//!
//! and each law closes `q`:
//! - [`maxwell`]: `q = s` (the paper's rod; `nu = 0` is the elastic rod): two fields per node.
//! - [`sls`]: the standard linear solid, `s = E_inf eps + q`, `q_t + q / tau = (E - E_inf) eps_t`:
//!   a third field per node, carried along the particle path.
//!
//! - [`cross`]: the Maxwell rod with a dashpot whose viscosity falls with its strain rate (the
//!   Cross law): nonlinear, so the acceleration pair depends on the stress and runs in lockstep
//!   with the velocity pair; its powers come from [`num`].
//!
//! The same equations hold for the time derivatives `(a, S, q_t)`, so one update serves both
//! characteristic pairs of the rod (see `kernel`). A law gives the update coefficients
//! ([`Coeffs`]), how fast its wave fronts decay (for the head acceleration's corner correction,
//! [`Front`]) and how much one step can raise the largest node variable (for the value bound).
//! The boundaries are not the law's business: they act on the transport variables `u, d` that
//! every law shares (`closure`).
//!
//! Adding a law: a module with its derivation and a constructor of [`Coeffs`], a
//! [`crate::rod::Material`] variant that selects it in [`Coeffs::new`], and, when it needs more
//! than the memory field of [`Memory`], a sweep in `kernel`.

pub(crate) mod cross;
pub(crate) mod maxwell;
pub(crate) mod num;
pub(crate) mod sls;

use super::params::{Material, RodParams};

/// Update coefficients of one internal step, derived from the material law.
///
/// Every law carries `u = p + r q`, `d = p - r q` per node (`(p, q)` = `(v, s)` or `(a, S)`),
/// with `q = beta (u - d)`; the standard linear solid adds a memory field `w` ([`Memory`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Coeffs {
    /// `q = beta (u - d)`.
    pub beta: f64,
    /// `u = p + r q`, `d = p - r q`.
    pub r: f64,
    /// The share of `u - d` that a node moves from one transport variable to the other.
    pub e: f64,
    /// The memory field's coefficients, for the laws that have one.
    pub mem: Option<Memory>,
    /// How wave fronts decay along the rod.
    pub front: Front,
    /// An upper bound of the factor by which one internal step can raise the largest magnitude
    /// of the node variables (1 for the transport laws: the update is a convex combination).
    pub growth: f64,
    /// An upper bound of what the prescribed base value `p` adds to the largest magnitude in
    /// one step, per unit of `|p|` (2 for the transport laws: `d'[0] = 2 p - u'[0]`).
    pub inject: f64,
    /// How the total strain of a node follows from the velocity pair's variables.
    pub strain: Strain,
    /// The rate-dependent dashpot's constants, when the Maxwell rod has one ([`cross`]): then
    /// the node variables are those of that module, the velocity pair's `w` is the dashpot's
    /// rate and the acceleration pair's `w` its `p = (|r| / r_h)^n`.
    pub cross: Option<cross::Cross>,
}

/// The total strain `eps = U_x` of a node of the velocity pair, elastic and viscous parts
/// together (negative in compression), from its variables `x = u - d` (`= s / beta`) and `w`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Strain {
    /// `eps = ce x`: the elastic rod (`ce = beta / E`).
    Elastic { ce: f64 },
    /// `eps = f + ce x` with the node's viscous-strain field `f`, renewed as `f' = f + cf x`:
    /// the Maxwell rod, whose viscous strain `mu int s dt` has no closed form in the node's
    /// variables (see [`maxwell`]).
    Viscous { ce: f64, cf: f64 },
    /// `eps = a1 x - a2 w`: the standard linear solid (see [`sls`]).
    Memory { a1: f64, a2: f64 },
}

/// Coefficients of the memory field `w` of the standard linear solid (see [`sls`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Memory {
    /// What the memory moves into the transport variables: `U = u - e (u - d) - g w`.
    pub g: f64,
    /// The memory's particle-path update `mu = c1 w - c2 (u - d)`.
    pub c1: f64,
    pub c2: f64,
    /// `w' = mu - psi (u' - d')`.
    pub psi: f64,
}

/// A jump `J` and a slope change `dS` of the base input reach the head after the travel
/// `T = (2 j + 1) L / c` as a jump `w J` and a slope change `w (dS + J alpha lambda T / 2)`,
/// `w = 2 (-1)^j exp(-alpha T)`: the first two terms of the front's expansion in `1 / s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Front {
    /// Decay rate `alpha` in 1/s.
    pub alpha: f64,
    /// `lambda` in 1/s (`alpha` for the Maxwell rod).
    pub lambda: f64,
}

impl Coeffs {
    /// The coefficients of the rod's law on a grid of spacing `dx`.
    pub fn new(p: &RodParams, dx: f64) -> Coeffs {
        let z = p.density * p.wave_speed();
        match p.material {
            Material::Elastic => maxwell::coeffs(z, 0.0, p.youngs_modulus, dx),
            Material::Maxwell if p.cross_law() => {
                let mut c = maxwell::coeffs(z, 1.0 / p.viscosity, p.youngs_modulus, dx);
                // u = p + s/Z + (dx/2) r: beta = Z / 2 and r = 1 / Z would read the stress
                // without the rate; the rod reads it through `cross` instead.
                c.beta = 0.5 * z;
                c.r = 1.0 / z;
                c.cross = Some(cross::Cross::new(
                    z,
                    p.youngs_modulus,
                    p.viscosity,
                    p.half_viscosity_strain_rate,
                    p.viscosity_rate_exponent,
                    dx,
                ));
                c
            }
            Material::Maxwell => maxwell::coeffs(z, 1.0 / p.viscosity, p.youngs_modulus, dx),
            Material::StandardLinearSolid if p.cross_law() => {
                let mut c = sls::coeffs(&sls::Constants {
                    impedance: z,
                    youngs_modulus: p.youngs_modulus,
                    equilibrium_modulus: p.equilibrium_modulus,
                    viscosity: p.viscosity,
                    dx,
                    dt: dx / p.wave_speed(),
                });
                // As for the Maxwell rod: u = p + s/Z + (1 - theta) (dx/2) r, read through
                // `cross`; the linear memory's coefficients do not apply. No bound of the
                // nonlinear arm's growth is derived: every step is checked (see `cross`).
                c.beta = 0.5 * z;
                c.r = 1.0 / z;
                c.e = 0.0;
                c.mem = None;
                c.growth = f64::INFINITY;
                c.inject = 2.0;
                c.cross = Some(cross::Cross::sls(
                    z,
                    p.youngs_modulus,
                    p.equilibrium_modulus,
                    p.viscosity,
                    (p.half_viscosity_strain_rate, p.viscosity_rate_exponent),
                    dx,
                ));
                c
            }
            Material::StandardLinearSolid => sls::coeffs(&sls::Constants {
                impedance: z,
                youngs_modulus: p.youngs_modulus,
                equilibrium_modulus: p.equilibrium_modulus,
                viscosity: p.viscosity,
                dx,
                dt: dx / p.wave_speed(),
            }),
        }
    }

    /// `q` of a node from its `(u, d)`.
    #[inline(always)]
    pub fn q(&self, u: f64, d: f64) -> f64 {
        self.beta * (u - d)
    }

    /// `p` of a node from its `(u, d)`.
    #[inline(always)]
    pub fn p(&self, u: f64, d: f64) -> f64 {
        0.5 * (u + d)
    }
}
