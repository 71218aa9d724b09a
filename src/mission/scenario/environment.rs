//! `[environment]`: the one description of the orbital environment, with its defaults, and its
//! builder. Scenario files, Python's `cfsr.Environment` and the browser's `Environment` all
//! describe an environment with it ([`EnvironmentSpec::from_table`]) and build it with
//! [`EnvironmentSpec::build`] (docs/scenario.md, docs/model.md#orbital-environment).

use serde::{Deserialize, Serialize};

use super::ScenarioError;
use crate::core::orbit::{
    Atmosphere, Drag, Environment, RelativeGravity, SolarRadiation, TargetOrbit, ASTRONOMICAL_UNIT,
};

/// `[environment]`; `enabled = false` simulates in free space (inertial frame, no orbit).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentSpec {
    /// Orbit and environment on (default) or free space.
    pub enabled: bool,
    /// Differential gravity on every body.
    pub relative_gravity: RelativeGravity,
    /// Gravity-gradient torques.
    pub gravity_gradient: bool,
    /// J2 difference (and J2 on the target).
    pub j2: bool,
    /// `[environment.drag]`: drag on the base and on the target (absent: none).
    pub drag: Option<DragSpec>,
    /// `[environment.srp]`: solar radiation pressure on the base and on the target (absent: none).
    pub srp: Option<SrpSpec>,
}

impl Default for EnvironmentSpec {
    fn default() -> Self {
        Self {
            enabled: true,
            relative_gravity: RelativeGravity::Nonlinear,
            gravity_gradient: true,
            j2: false,
            drag: None,
            srp: None,
        }
    }
}

/// `[environment.drag]`: the base's drag at its centre of pressure minus the target's drag
/// acceleration on every body, in an exponential atmosphere that co-rotates with the Earth
/// (docs/model.md#drag).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct DragSpec {
    /// Drag coefficient of the base, `C_d`.
    pub cd: f64,
    /// Reference area of the base (m²).
    pub area_m2: f64,
    /// Centre of pressure, base frame (m).
    pub center_of_pressure_b_m: [f64; 3],
    /// The target's ballistic coefficient `C_d A / m` (m²/kg).
    pub target_ballistic_coefficient_m2_per_kg: f64,
    /// Density at the reference altitude (kg/m³).
    pub rho0_kg_per_m3: f64,
    /// Reference altitude above the equatorial radius (m).
    pub h0_m: f64,
    /// Scale height (m).
    pub scale_height_m: f64,
}

impl Default for DragSpec {
    fn default() -> Self {
        let a = Atmosphere::LEO_500KM;
        Self {
            cd: 2.2,
            area_m2: 0.0,
            center_of_pressure_b_m: [0.0; 3],
            target_ballistic_coefficient_m2_per_kg: 0.0,
            rho0_kg_per_m3: a.reference_density,
            h0_m: a.reference_altitude,
            scale_height_m: a.scale_height,
        }
    }
}

impl DragSpec {
    /// The core's drag model.
    pub fn model(&self) -> Drag {
        Drag {
            atmosphere: Atmosphere {
                reference_density: self.rho0_kg_per_m3,
                reference_altitude: self.h0_m,
                scale_height: self.scale_height_m,
            },
            drag_coefficient: self.cd,
            area: self.area_m2,
            center_of_pressure_b: self.center_of_pressure_b_m.into(),
            target_ballistic_coefficient: self.target_ballistic_coefficient_m2_per_kg,
        }
    }
}

/// `[environment.srp]`: cannonball solar radiation pressure on the base at its centre of
/// pressure minus the target's on every body, with a cylindrical Earth shadow and a fixed Sun
/// direction (docs/model.md#srp).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SrpSpec {
    /// Reflectivity coefficient of the base, `C_r` (1 absorbing … 2 mirror).
    pub cr: f64,
    /// Area of the base (m²).
    pub area_m2: f64,
    /// Centre of pressure, base frame (m).
    pub center_of_pressure_b_m: [f64; 3],
    /// Direction from the Earth to the Sun, ECI (normalised).
    pub sun_direction_eci: [f64; 3],
    /// Sun distance (m).
    pub sun_distance_m: f64,
    /// The target's `C_r A / m` (m²/kg).
    pub target_area_to_mass_m2_per_kg: f64,
}

impl Default for SrpSpec {
    fn default() -> Self {
        Self {
            cr: 1.5,
            area_m2: 0.0,
            center_of_pressure_b_m: [0.0; 3],
            sun_direction_eci: [1.0, 0.0, 0.0],
            sun_distance_m: ASTRONOMICAL_UNIT,
            target_area_to_mass_m2_per_kg: 0.0,
        }
    }
}

impl SrpSpec {
    /// The core's solar radiation pressure model.
    pub fn model(&self) -> SolarRadiation {
        SolarRadiation {
            sun_direction_eci: self.sun_direction_eci.into(),
            sun_distance: self.sun_distance_m,
            reflectivity: self.cr,
            area: self.area_m2,
            center_of_pressure_b: self.center_of_pressure_b_m.into(),
            target_area_to_mass: self.target_area_to_mass_m2_per_kg,
        }
    }
}

impl EnvironmentSpec {
    /// The `[environment]` section in `table` (its keys, e.g. `relative_gravity`, `drag.cd`),
    /// checked key by key as in a scenario file: the error names `environment.KEY`.
    pub fn from_table(table: toml::Table) -> Result<Self, ScenarioError> {
        let mut scenario = toml::Table::new();
        scenario.insert("environment".into(), toml::Value::Table(table));
        super::check::check_table(&mut scenario)?;
        let section = scenario.remove("environment").unwrap_or_else(|| toml::Value::Table(toml::Table::new()));
        section
            .try_into()
            .map_err(|e: toml::de::Error| ScenarioError::Syntax { line: None, message: e.message().to_owned() })
    }

    /// The environment about `orbit` (whatever `enabled` says).
    pub fn build(&self, orbit: TargetOrbit) -> Result<Environment, crate::core::Error> {
        Environment::new(orbit, self.relative_gravity, self.gravity_gradient)
            .with_j2(self.j2)
            .with_drag(self.drag.as_ref().map(DragSpec::model))
            .and_then(|e| e.with_srp(self.srp.as_ref().map(SrpSpec::model)))
    }
}
