//! Rod parameters in SI units, their validation, and the grid they imply.

use std::fmt;

/// Smallest supported number of cells.
pub const CELLS_MIN: u32 = 1;
/// Largest supported number of cells. The state is 8 arrays of `N + 1` doubles (6.4 MB at the
/// limit), and the cost of one simulated second grows as `N^2`, so finer grids are of no use to a
/// co-simulation host.
pub const CELLS_MAX: u32 = 100_000;

/// Constitutive law of the rod material.
#[repr(u8)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Material {
    /// Linear elastic rod (`mu = 0`), the model of Hess and Lombard (1958).
    Elastic = 0,
    /// Maxwell rod, a spring and a dashpot in series (`eps_t = sigma_t / E + mu sigma`), the
    /// model of the 1968 paper.
    Maxwell = 1,
}

impl Material {
    /// The material with the given index (`0` elastic, `1` Maxwell), as carried in FMU states.
    pub fn from_index(index: i64) -> Option<Material> {
        match index {
            0 => Some(Material::Elastic),
            1 => Some(Material::Maxwell),
            _ => None,
        }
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
    /// Number of cells `N`; the grid has `N + 1` nodes, `dx = L / N`, `dt = dx / c`.
    pub cells: u32,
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
            cells: 100,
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
    fn new(parameter: &'static str, message: String) -> Self {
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
        Ok(())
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

    /// `mu = 1 / viscosity` in 1/(Pa s), zero for the elastic rod.
    pub fn fluidity(&self) -> f64 {
        match self.material {
            Material::Elastic => 0.0,
            Material::Maxwell => 1.0 / self.viscosity,
        }
    }
}
