//! Rod parameters in SI units, their validation, and the grid they imply.

use std::fmt;

/// The range of the internal step `dt = L / (N c)` in s: below it a simulated second takes
/// more than 1e9 internal steps (a step would never return), above it the grid has no meaning
/// for a spine.
pub const INTERNAL_STEP_RANGE: (f64, f64) = (1e-9, 1e3);

/// The shortest relaxation time of a dashpot in s: below it the update's coefficients lose
/// every digit (and `1 / viscosity` overflows for the smallest viscosities).
pub const RELAXATION_MIN: f64 = 1e-12;

/// The largest magnitude allowed for the scales of the outputs (the masses, the modulus times
/// the area, the wave speed), far below overflow so that no output can become
/// infinite from the parameters alone.
pub const SCALE_MAX: f64 = 1e100;

/// The smallest head mass in kg other than 0 (a free end): a lighter one is a free end to every
/// digit, and its closure's coefficient `A dt / (2 M)` would overflow.
pub const HEAD_MASS_MIN: f64 = 1e-6;

/// The smallest `equilibriumModulus / youngsModulus` of the standard linear solid.
pub const EQUILIBRIUM_RATIO_MIN: f64 = 1e-9;

/// Smallest supported number of cells.
pub const CELLS_MIN: u32 = 1;
/// Largest supported number of cells. The state is 8 arrays of `N + 1` doubles (6.4 MB at the
/// limit), and the cost of one simulated second grows as `N^2`, so finer grids are of no use to a
/// co-simulation host.
pub const CELLS_MAX: u32 = 100_000;

/// Constitutive law of the rod material, numbered as the FMUs' `material` enumeration (the one
/// numbering, also in FMU states).
#[repr(u8)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Material {
    /// Linear elastic rod (`mu = 0`), the model of Hess and Lombard (1958).
    Elastic = 1,
    /// Maxwell rod, a spring and a dashpot in series (`eps_t = sigma_t / E + mu sigma`), the
    /// model of the 1968 paper. No static stiffness: under a held load it creeps.
    Maxwell = 2,
    /// Standard linear solid: a spring `E_inf` in parallel with a Maxwell arm (spring
    /// `E - E_inf`, dashpot `viscosity`); it settles to a static state under a held load.
    StandardLinearSolid = 3,
}

impl Material {
    /// Every material, in the order of their numbers.
    pub const ALL: [Material; 3] = [
        Material::Elastic,
        Material::Maxwell,
        Material::StandardLinearSolid,
    ];

    /// The material with the given number (`1` elastic, `2` Maxwell, `3` standard linear solid).
    pub fn from_number(number: i64) -> Option<Material> {
        Material::ALL.into_iter().find(|m| *m as i64 == number)
    }

    /// Its number, as in the FMUs' enumeration.
    pub fn number(self) -> i64 {
        self as i64
    }
}

/// Physical and numerical parameters of the rod, all in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodParams {
    /// Rod length `L` in m (hip at `x = 0`, head at `x = L`).
    pub length: f64,
    /// Density `rho` in kg/m3.
    pub density: f64,
    /// Young's modulus `E` in Pa.
    pub youngs_modulus: f64,
    /// Viscosity `1/mu` of the Maxwell dashpot in Pa s (ignored by the elastic material, but
    /// still validated so that switching material never meets a nonsensical value).
    pub viscosity: f64,
    /// Constitutive law.
    pub material: Material,
    /// Equilibrium modulus `E_inf` of the standard linear solid in Pa (`0 < E_inf < E`; ignored
    /// by the other materials, and only checked when that material is chosen).
    pub equilibrium_modulus: f64,
    /// Number of cells `N`; the grid has `N + 1` nodes, `dx = L / N`, `dt = dx / c`.
    pub cells: u32,
    /// Cross-section area `A` of the rod in m2: the rod's mass `rho A L`, the hip force
    /// `-A sigma(0)`, and, with a head mass, the head's equation `M a(L) = -A sigma(L)`.
    pub cross_section_area: f64,
    /// Mass `M` of the head at `x = L` in kg (0: the paper's free end).
    pub head_mass: f64,
    /// Whether gravity acts on the rod (and the head) as a body force, from the static 1 g
    /// state (the occupant sitting): the stresses and strains are then totals. Needs a
    /// material with a static state (not the Maxwell rod).
    pub gravity_preload: bool,
    /// Whether the Maxwell rod's dashpot follows the Cross law `eta(r) = viscosity / (1 +
    /// (|r| / half_viscosity_strain_rate)^viscosity_rate_exponent)` of its strain rate `r`
    /// (see `law::cross`); off: the linear dashpot, every result unchanged.
    pub rate_dependent_viscosity: bool,
    /// The dashpot strain rate in 1/s at which the viscosity has fallen to half.
    pub half_viscosity_strain_rate: f64,
    /// The Cross law's exponent `n` (between 0.05 and 0.9).
    pub viscosity_rate_exponent: f64,
}

impl Default for RodParams {
    /// The paper's constants: 2.5 ft, 3.6 slug/ft3, the fitted average 2.5e4 lbf/ft2 and 1e6 P,
    /// converted to SI.
    fn default() -> Self {
        RodParams {
            length: 0.762,
            density: 1855.4,
            youngs_modulus: 1.197e6,
            viscosity: 1e5,
            material: Material::Maxwell,
            equilibrium_modulus: 0.4e6,
            cells: 100,
            cross_section_area: 0.0212,
            head_mass: 0.0,
            gravity_preload: false,
            rate_dependent_viscosity: false,
            half_viscosity_strain_rate: 1.0,
            viscosity_rate_exponent: 0.5,
        }
    }
}

/// A parameter outside its valid range. The message states the violated constraint.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// Name of the offending parameter, as in the model description.
    pub parameter: &'static str,
    message: String,
}

impl ParamError {
    pub(crate) fn new(parameter: &'static str, message: String) -> Self {
        ParamError { parameter, message }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParamError {}

/// Checks that a physical constant is finite and strictly positive.
pub(crate) fn check_positive(name: &'static str, unit: &str, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() {
        return Err(ParamError::new(
            name,
            format!("{name} must be a finite number > 0 {unit}, got {value}"),
        ));
    }
    if value <= 0.0 {
        return Err(ParamError::new(
            name,
            format!("{name} must be > 0 {unit}, got {value}"),
        ));
    }
    Ok(())
}

impl RodParams {
    /// Checks every parameter; the first violated constraint is returned.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("length", "m", self.length)?;
        check_positive("density", "kg/m3", self.density)?;
        check_positive("youngsModulus", "Pa", self.youngs_modulus)?;
        check_positive("viscosity", "Pa s", self.viscosity)?;
        if !(CELLS_MIN..=CELLS_MAX).contains(&self.cells) {
            return Err(ParamError::new(
                "cells",
                format!(
                    "cells must be between {CELLS_MIN} and {CELLS_MAX}, got {}",
                    self.cells
                ),
            ));
        }
        if self.material == Material::StandardLinearSolid {
            self.check_equilibrium_modulus()?;
        }
        check_positive("crossSectionArea", "m2", self.cross_section_area)?;
        if self.gravity_preload && self.material == Material::Maxwell {
            return Err(ParamError::new(
                "gravityPreload",
                "gravityPreload needs a material with a static state, and the Maxwell rod has \
                 none (it creeps without bound under its own weight): choose Elastic or \
                 StandardLinearSolid, or turn gravityPreload off"
                    .to_string(),
            ));
        }
        if !(self.head_mass.is_finite() && self.head_mass >= 0.0) {
            return Err(ParamError::new(
                "headMass",
                format!(
                    "headMass must be a finite number >= 0 kg (0: a free head end), got {}",
                    self.head_mass
                ),
            ));
        }
        if self.rate_dependent_viscosity {
            self.check_rate_dependence()?;
        }
        let c = self.wave_speed();
        let z = self.density * c;
        if !(c.is_finite() && c > 0.0 && z.is_finite() && z > 0.0) {
            return Err(ParamError::new(
                "youngsModulus",
                format!(
                    "youngsModulus / density must give a finite wave speed > 0 m/s, got {c} m/s"
                ),
            ));
        }
        self.check_derived()
    }

    /// The quantities derived from several parameters: the internal step, the relaxation time
    /// and the scales of the outputs, each refusal naming the parameters and the range.
    fn check_derived(&self) -> Result<(), ParamError> {
        let dt = self.internal_step_size();
        let (lo, hi) = INTERNAL_STEP_RANGE;
        if !(dt >= lo && dt <= hi) {
            return Err(ParamError::new(
                "cells",
                format!(
                    "length / (cells sqrt(youngsModulus / density)) gives internalStepSize = \
                     {dt:e} s, outside [{lo:e}, {hi:e}] s"
                ),
            ));
        }
        let tau = self.relaxation_time();
        if self.material != Material::Elastic && (tau.is_nan() || tau < RELAXATION_MIN) {
            return Err(ParamError::new(
                "viscosity",
                format!(
                    "viscosity and the moduli give a relaxation time of {tau:e} s, below \
                     {RELAXATION_MIN:e} s"
                ),
            ));
        }
        if self.head_mass > 0.0 && self.head_mass < HEAD_MASS_MIN {
            return Err(ParamError::new(
                "headMass",
                format!(
                    "headMass must be 0 (a free head end) or at least {HEAD_MASS_MIN:e} kg, got {:e} kg",
                    self.head_mass
                ),
            ));
        }
        let scales = [
            (
                "density crossSectionArea length (the rod's mass)",
                self.spine_mass(),
            ),
            ("headMass", self.head_mass),
            (
                "1 / sqrt(youngsModulus density) (the inverse impedance)",
                1.0 / (self.density * self.wave_speed()),
            ),
            (
                "1 / youngsModulus (the compliance)",
                1.0 / self.youngs_modulus,
            ),
            (
                "headMass / crossSectionArea (the head's stress per unit acceleration)",
                self.head_mass / self.cross_section_area,
            ),
            (
                "youngsModulus crossSectionArea (the force scale)",
                self.youngs_modulus * self.cross_section_area,
            ),
            (
                "sqrt(youngsModulus / density) (the wave speed)",
                self.wave_speed(),
            ),
        ];
        for (what, value) in scales {
            if value.is_nan() || value > SCALE_MAX {
                return Err(ParamError::new(
                    "crossSectionArea",
                    format!("{what} = {value:e} is beyond {SCALE_MAX:e}"),
                ));
            }
        }
        Ok(())
    }

    fn check_rate_dependence(&self) -> Result<(), ParamError> {
        use super::law::cross::{EXPONENT_MAX, EXPONENT_MIN, HALF_RATE_MAX, HALF_RATE_MIN};
        let r = self.half_viscosity_strain_rate;
        if !(HALF_RATE_MIN..=HALF_RATE_MAX).contains(&r) {
            return Err(ParamError::new(
                "halfViscosityStrainRate",
                format!(
                    "halfViscosityStrainRate must be between {HALF_RATE_MIN:e} and \
                     {HALF_RATE_MAX:e} 1/s, got {r}"
                ),
            ));
        }
        let n = self.viscosity_rate_exponent;
        if !(EXPONENT_MIN..=EXPONENT_MAX).contains(&n) {
            return Err(ParamError::new(
                "viscosityRateExponent",
                format!(
                    "viscosityRateExponent must be between {EXPONENT_MIN} and {EXPONENT_MAX} \
                     (the dashpot's stress must grow without bound with its strain rate), got {n}"
                ),
            ));
        }
        if self.material == Material::Elastic {
            return Err(ParamError::new(
                "rateDependentViscosity",
                "rateDependentViscosity needs a dashpot: choose material Maxwell or \
                 StandardLinearSolid, or turn rateDependentViscosity off"
                    .to_string(),
            ));
        }
        if self.head_mass > 0.0 {
            return Err(ParamError::new(
                "rateDependentViscosity",
                "rateDependentViscosity is implemented for a free head only so far (headMass = \
                 0), or turn rateDependentViscosity off"
                    .to_string(),
            ));
        }
        Ok(())
    }

    /// Whether the rate-dependent (Cross) dashpot is in use.
    pub fn cross_law(&self) -> bool {
        self.rate_dependent_viscosity && self.material != Material::Elastic
    }

    fn check_equilibrium_modulus(&self) -> Result<(), ParamError> {
        let (e_inf, e) = (self.equilibrium_modulus, self.youngs_modulus);
        if !(e_inf > 0.0 && e_inf < e) {
            return Err(ParamError::new(
                "equilibriumModulus",
                format!(
                    "equilibriumModulus must be > 0 Pa and below youngsModulus ({e} Pa) for the \
                     standard linear solid, got {e_inf} Pa"
                ),
            ));
        }
        if e_inf < EQUILIBRIUM_RATIO_MIN * e {
            return Err(ParamError::new(
                "equilibriumModulus",
                format!(
                    "equilibriumModulus must be at least {EQUILIBRIUM_RATIO_MIN:e} youngsModulus \
                     ({:e} Pa) for the standard linear solid (below that it is the Maxwell rod to \
                     every digit, and its static strain overflows), got {e_inf:e} Pa",
                    EQUILIBRIUM_RATIO_MIN * e
                ),
            ));
        }
        Ok(())
    }

    /// The relaxation time in s of the material's dashpot: `viscosity / E` for the Maxwell rod,
    /// `viscosity / (E - E_inf)` for the standard linear solid's arm, infinite for the elastic
    /// rod.
    pub fn relaxation_time(&self) -> f64 {
        match self.material {
            Material::Elastic => f64::INFINITY,
            Material::Maxwell => self.viscosity / self.youngs_modulus,
            Material::StandardLinearSolid => super::law::sls::relaxation_time(
                self.youngs_modulus,
                self.equilibrium_modulus,
                self.viscosity,
            ),
        }
    }

    /// Whether two parameter sets agree in the fixed parameters (everything but the viscosity,
    /// the one tunable), to the bit.
    pub fn same_fixed(&self, other: &RodParams) -> bool {
        let (a, b) = (self, other);
        a.length.to_bits() == b.length.to_bits()
            && a.density.to_bits() == b.density.to_bits()
            && a.youngs_modulus.to_bits() == b.youngs_modulus.to_bits()
            && a.equilibrium_modulus.to_bits() == b.equilibrium_modulus.to_bits()
            && a.material == b.material
            && a.cells == b.cells
            && a.cross_section_area.to_bits() == b.cross_section_area.to_bits()
            && a.head_mass.to_bits() == b.head_mass.to_bits()
            && a.gravity_preload == b.gravity_preload
            && a.rate_dependent_viscosity == b.rate_dependent_viscosity
            && a.half_viscosity_strain_rate.to_bits() == b.half_viscosity_strain_rate.to_bits()
            && a.viscosity_rate_exponent.to_bits() == b.viscosity_rate_exponent.to_bits()
    }

    /// The rod's mass `rho A L` in kg.
    pub fn spine_mass(&self) -> f64 {
        self.density * self.cross_section_area * self.length
    }

    /// The modulus that carries a static load: `E` (elastic), `E_inf` (standard linear
    /// solid), none (0) for the Maxwell rod.
    pub fn static_modulus(&self) -> f64 {
        match self.material {
            Material::Elastic => self.youngs_modulus,
            Material::Maxwell => 0.0,
            Material::StandardLinearSolid => self.equilibrium_modulus,
        }
    }

    /// The mass the pelvis carries, `rho A L + M`, in kg.
    pub fn carried_mass(&self) -> f64 {
        self.spine_mass() + self.head_mass
    }

    /// Wave speed `c = sqrt(E / rho)` in m/s.
    pub fn wave_speed(&self) -> f64 {
        (self.youngs_modulus / self.density).sqrt()
    }

    /// Time `L / c` in s for a wave to travel from hip to head.
    pub fn wave_travel_time(&self) -> f64 {
        self.length / self.wave_speed()
    }

    /// Internal step `dt = dx / c` in s: the characteristics through neighbouring nodes meet
    /// exactly one step later.
    pub fn internal_step_size(&self) -> f64 {
        self.wave_travel_time() / f64::from(self.cells)
    }

    /// The viscous compliance rate `nu` in 1/(Pa s): the viscous strain rate per unit of the
    /// viscous stress, `1 / (E tau)` (`mu = 1 / viscosity` for the Maxwell rod, zero for the
    /// elastic rod, `(1 - E_inf / E) / viscosity` for the standard linear solid).
    pub fn fluidity(&self) -> f64 {
        match self.material {
            Material::Elastic => 0.0,
            Material::Maxwell => 1.0 / self.viscosity,
            Material::StandardLinearSolid => {
                (1.0 - self.equilibrium_modulus / self.youngs_modulus) / self.viscosity
            }
        }
    }
}
