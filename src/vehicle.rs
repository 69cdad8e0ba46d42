//! Vehicle and track parameter sets: the [`Vehicle`] struct read from a TOML file (units in
//! every key name, SI inside), the embedded HSFV1 default, and the checks that reject a bad
//! file with its file name, line, field and value.
//!
//! The default file is `profiles/vehicles/hsfv1.toml`, embedded at build time so the binary
//! runs from anywhere. Readings of the reference table that it does not state (ours):
//! primary suspension values are **per axlebox**, the rail vertical mass sits **under each
//! wheel**, the track lateral mass **under each wheelset**.

pub mod layout;
mod locate;
pub mod overrides;
pub(crate) use locate::line_of_offset;
mod validate;

pub use layout::{
    Axis, BodyKind, BodySpec, Dof, ElementKind, ElementSpec, OneOrThree, MAX_BODIES, MAX_WHEELSETS,
};

use crate::error::InputError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The embedded default vehicle file (HSFV1).
pub const HSFV1_TOML: &str = include_str!("../profiles/vehicles/hsfv1.toml");

/// Name the embedded default is reported under in messages.
pub const HSFV1_FILE_NAME: &str = "profiles/vehicles/hsfv1.toml (built in)";

/// The built-in vehicles: name, and the text of `profiles/vehicles/NAME.toml`.
pub const PRESETS: [(&str, &str); 3] = [
    ("hsfv1", HSFV1_TOML),
    (
        "cooperrider",
        include_str!("../profiles/vehicles/cooperrider.toml"),
    ),
    ("coach", include_str!("../profiles/vehicles/coach.toml")),
];

/// A complete vehicle-track parameter set, SI units throughout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Human-readable name, used in output and plots.
    pub name: String,
    /// What every wheelset is (mass, inertias, wheel geometry).
    pub wheelset: Wheelset,
    /// The bodies, in state order (`[[body]]`).
    pub body: Vec<BodySpec>,
    /// The suspension elements (`[[element]]`).
    #[serde(default)]
    pub element: Vec<ElementSpec>,
    /// The track's flexibility under each wheelset; without it the track is rigid.
    pub track: Option<TrackDynamics>,
    /// The conical-wheel contact law's parameters (with `contact.law = "conical"`).
    pub conical: Option<ConicalContact>,
    /// Smoothing of the wheel and rail profiles before the contact tables are built
    /// (`[smoothing]`; none without it).
    #[serde(default)]
    pub smoothing: ProfileSmoothing,
    pub track_geometry: TrackGeometry,
    pub contact: ContactMaterial,
    pub environment: Environment,
}

/// Every wheelset of the vehicle (they are alike).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wheelset {
    /// m [kg].
    pub mass_kg: f64,
    /// I_x [kg m²].
    pub roll_inertia_kg_m2: f64,
    /// I_y, about the axle (spin) [kg m²].
    pub spin_inertia_kg_m2: f64,
    /// I_z [kg m²].
    pub yaw_inertia_kg_m2: f64,
    /// r0: rolling radius at the taping line [m].
    pub nominal_rolling_radius_m: f64,
    /// e0: half the lateral distance between the nominal contact points [m].
    pub contact_semi_distance_m: f64,
    /// Distance between the back faces of the two wheels [m].
    pub flange_back_spacing_m: f64,
}

/// Track flexibility: a rail vertical mass **under each wheel**, a lateral track mass
/// **under each wheelset** (the default, all zero, is only a placeholder for rigid track).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackDynamics {
    /// m_t [kg].
    pub rail_vertical_mass_kg: f64,
    /// k_t [N/m].
    pub rail_vertical_stiffness_n_per_m: f64,
    /// c_t [N s/m].
    pub rail_vertical_damping_n_s_per_m: f64,
    /// m_ty [kg].
    pub lateral_mass_kg: f64,
    /// k_ty [N/m].
    pub lateral_stiffness_n_per_m: f64,
    /// c_ty [N s/m].
    pub lateral_damping_n_s_per_m: f64,
}

/// Track cross-section geometry used by the contact tables and the cant rules.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackGeometry {
    /// Gauge between the rail heads' inner faces [m].
    pub gauge_m: f64,
    /// Depth below the top of the rails at which the gauge is measured [m].
    pub gauge_measuring_depth_m: f64,
    /// Rail inclination as a ratio (tangent of the rail's tilt towards the track centre;
    /// 1:40 = 0.025).
    pub rail_inclination_ratio: f64,
    /// s: distance between the rail-head centres, the base of cant H [m].
    pub rail_head_centre_distance_m: f64,
}

/// Smoothing lengths of the profiles (`[smoothing]`): each profile is smoothed along its arc
/// length by the smoothing spline of [`crate::profile::smooth_along_arc`] before the contact
/// tables are built; 0 leaves it as read.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ProfileSmoothing {
    /// L of the wheel profile [m].
    pub wheel_length_m: f64,
    /// L of the rail profile [m].
    pub rail_length_m: f64,
}

/// Wheel/rail material and friction for the contact mechanics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactMaterial {
    /// μ, dimensionless.
    pub friction_coefficient: f64,
    /// G [Pa].
    pub shear_modulus_pa: f64,
    /// ν, dimensionless.
    pub poisson_ratio: f64,
    /// Normal-contact model of the contact tables: `elastic` (default) or `rigid`.
    #[serde(default)]
    pub contact_model: crate::contact::ContactModel,
    /// What the creep forces see of an elastic patch: `shaped` (default) or `ellipse`.
    #[serde(default)]
    pub creep_patch: crate::contact::CreepPatch,
    /// How many contacts a wheel is: `patches` (each patch or contact point its own, the
    /// default) or `one`.
    #[serde(default)]
    pub wheel_contacts: crate::contact::WheelContacts,
    /// How an elastic patch's region is cut: `hertz-consistent` (default) or
    /// `kik-piotrowski`.
    #[serde(default)]
    pub patch_region: crate::contact::PatchRegion,
    /// The contact law of the dynamics: `tables` (default) or `conical` (needs `[conical]`).
    #[serde(default)]
    pub law: crate::contact::ContactLaw,
}

/// The conical-wheel law's parameters (`[conical]`, used with `contact.law = "conical"`):
/// conical wheels of conicity λ on the wheelset's nominal radius and contact semi-distance,
/// the heuristic creep law `F_R/(μN) = u − u²/3 + u³/27` (u < 3, then 1) of
/// `u = C ξ_R / (μN)` with `ξ_R = √((ξ_x/ψ)² + (ξ_y/φ)²)`, and a flange force `k0 (|y| − δ)`
/// beyond the dead band δ. Spin is neglected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConicalContact {
    /// λ, dimensionless.
    pub conicity: f64,
    /// N: the normal load on each wheel [N].
    pub normal_load_n: f64,
    /// C = G π a_e b_e, the creep-force scale [N].
    pub creep_force_scale_n: f64,
    /// ψ and φ: the longitudinal and lateral creepage normalisers (the linear creep
    /// coefficients are C/ψ and C/φ), dimensionless.
    pub creep_normalisers: [f64; 2],
    /// δ: the free lateral travel of the wheelset before its flange touches [m].
    pub flange_clearance_m: f64,
    /// k0: the flange's lateral stiffness beyond the dead band [N/m].
    pub flange_stiffness_n_per_m: f64,
}

/// Constants of the surroundings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// g [m/s²].
    pub gravity_m_per_s2: f64,
}

impl Vehicle {
    /// The built-in HSFV1 parameter set (checked by a test, so this never fails).
    pub fn hsfv1() -> Vehicle {
        Vehicle::from_toml_str(HSFV1_TOML, HSFV1_FILE_NAME)
            .expect("the embedded HSFV1 file is valid (tested)")
    }

    /// The built-in vehicle `name` (see [`PRESETS`]), if there is one.
    pub fn preset(name: &str) -> Option<Vehicle> {
        let (text, file) = Vehicle::preset_source(name)?;
        Some(
            Vehicle::from_toml_str(&text, &file).expect("the built-in vehicles are valid (tested)"),
        )
    }

    /// The text of the built-in vehicle `name` and the name messages give it.
    fn preset_source(name: &str) -> Option<(String, String)> {
        let (name, text) = PRESETS.iter().find(|(n, _)| *n == name)?;
        Some((
            text.to_string(),
            format!("profiles/vehicles/{name}.toml (built in)"),
        ))
    }

    /// A built-in vehicle by name, or else a vehicle file.
    pub fn named_or_file(name_or_path: &str) -> Result<Vehicle, InputError> {
        match Vehicle::preset(name_or_path) {
            Some(vehicle) => Ok(vehicle),
            None => Vehicle::from_file(Path::new(name_or_path)),
        }
    }

    /// Reads and validates a vehicle file.
    pub fn from_file(path: &Path) -> Result<Vehicle, InputError> {
        let (text, name) = Vehicle::read_file(path)?;
        Vehicle::from_toml_str(&text, &name)
    }

    /// The text of the vehicle file `path` and the name messages give it.
    fn read_file(path: &Path) -> Result<(String, String), InputError> {
        let bytes = std::fs::read(path).map_err(|err| InputError::io(path, err))?;
        let name = path.display().to_string();
        Ok((crate::profile::decode_utf8(&name, bytes)?, name))
    }

    /// The TOML text of a built-in vehicle or a vehicle file, and the name messages give it.
    pub fn source(name_or_path: &str) -> Result<(String, String), InputError> {
        match Vehicle::preset_source(name_or_path) {
            Some(source) => Ok(source),
            None => Vehicle::read_file(Path::new(name_or_path)),
        }
    }

    /// Vehicle TOML `text` with the values `overrides` set (see [`overrides`]), parsed and
    /// validated like a file; a bad set value is reported at its key's line with the value set.
    pub fn from_toml_with(
        text: &str,
        file_name: &str,
        overrides: &[(overrides::KeyPath, toml::Value)],
    ) -> Result<Vehicle, InputError> {
        if overrides.is_empty() {
            return Vehicle::from_toml_str(text, file_name);
        }
        let mut document: toml::Value =
            toml::from_str(text).map_err(|err| locate::toml_error(text, file_name, &err))?;
        for (path, value) in overrides {
            overrides::apply(&mut document, path, value)
                .map_err(|why| InputError::file(file_name, why))?;
        }
        let vehicle = Vehicle::deserialize(document).map_err(|err| {
            let set: Vec<String> = overrides
                .iter()
                .map(|(p, v)| format!("{p} = {v}"))
                .collect();
            InputError::file(
                file_name,
                format!("with {}: {}", set.join(", "), err.message()),
            )
        })?;
        validate::check(&vehicle).map_err(|bad| locate::field_error(text, file_name, bad))?;
        Ok(vehicle)
    }

    /// Parses and validates vehicle TOML `text`; `file_name` is used in error messages.
    pub fn from_toml_str(text: &str, file_name: &str) -> Result<Vehicle, InputError> {
        let vehicle: Vehicle =
            toml::from_str(text).map_err(|err| locate::toml_error(text, file_name, &err))?;
        validate::check(&vehicle).map_err(|bad| locate::field_error(text, file_name, bad))?;
        Ok(vehicle)
    }

    /// Checks every field: finite, physically possible, geometrically consistent.
    /// Errors name the dotted field path (`primary.lateral_stiffness_n_per_m`) and value.
    pub fn validate(&self) -> Result<(), InputError> {
        validate::check(self).map_err(|bad| bad.into_parameter_error())
    }
}

#[cfg(test)]
mod tests;
