//! Command-line options that choose the wheel/rail pair and place it on the track, shared by
//! every command that needs contact geometry.

use crate::contact::Material;
use crate::error::InputError;
use crate::geometry::ElasticSettings;
use crate::geometry::{ContactPair, RollModel, TrackLayout};
use crate::profile::{resolve_smoothed, ProfileKind};
use crate::simulate::static_wheel_load;
use crate::vehicle::Vehicle;
use clap::Args;

/// Wheel/rail pair and track layout.
#[derive(Debug, Clone, Args)]
pub struct PairArgs {
    /// Wheel profile: built-in name (s1002, szd) or a file (.csv, .prw, .dat).
    #[arg(long, default_value = "s1002")]
    pub wheel: String,
    /// Rail profile: built-in name (uic60, r65) or a file (.csv, .prr, .dat).
    #[arg(long, default_value = "uic60")]
    pub rail: String,
    /// Nominal rolling radius at the taping line [m] (HSFV1: 0.375).
    #[arg(long, default_value_t = 0.375, allow_hyphen_values = true)]
    pub r0: f64,
    /// Track gauge [m], measured between the gauge points.
    #[arg(long, default_value_t = 1.435, allow_hyphen_values = true)]
    pub gauge: f64,
    /// Depth of the gauge points below the rail's top-of-rail reference [m].
    #[arg(long, default_value_t = 0.014, allow_hyphen_values = true)]
    pub gauge_depth: f64,
    /// Distance between the flange back faces [m].
    #[arg(long, default_value_t = 1.360, allow_hyphen_values = true)]
    pub flange_back: f64,
    /// Rail inclination, as a ratio `1/40` or an angle in rad; `0` for none.
    #[arg(long, default_value = "1/40", value_parser = parse_inclination, allow_hyphen_values = true)]
    pub inclination: f64,
    /// Smoothing length of the wheel profile [m], along its arc length (0: as read).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub smooth_wheel: f64,
    /// Smoothing length of the rail profile [m], along its arc length (0: as read).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub smooth_rail: f64,
}

/// Parses `1/40` (a slope ratio) or a plain number (an angle in rad).
pub fn parse_inclination(text: &str) -> Result<f64, String> {
    let angle = match text.split_once('/') {
        Some((num, den)) => {
            let num: f64 = num
                .trim()
                .parse()
                .map_err(|_| format!("bad ratio numerator in `{text}`"))?;
            let den: f64 = den
                .trim()
                .parse()
                .map_err(|_| format!("bad ratio denominator in `{text}`"))?;
            if den == 0.0 {
                return Err(format!("zero denominator in `{text}`"));
            }
            (num / den).atan()
        }
        None => text
            .trim()
            .parse::<f64>()
            .map_err(|_| format!("`{text}` is neither a ratio like 1/40 nor an angle in rad"))?,
    };
    if angle.is_finite() && angle.abs() <= 0.2 {
        Ok(angle)
    } else {
        Err(format!("inclination `{text}` outside ±0.2 rad"))
    }
}

impl PairArgs {
    /// The track layout these options describe, with the given roll convention.
    pub fn layout(&self, roll: RollModel) -> TrackLayout {
        TrackLayout {
            gauge: self.gauge,
            gauge_depth: self.gauge_depth,
            inclination: self.inclination,
            flange_back: self.flange_back,
            r0_left: self.r0,
            r0_right: self.r0,
            roll,
        }
    }

    /// Reads both profiles and places them.
    pub fn pair(&self, roll: RollModel) -> Result<ContactPair, InputError> {
        let wheel = resolve_smoothed(&self.wheel, ProfileKind::Wheel, self.smooth_wheel)?;
        let rail = resolve_smoothed(&self.rail, ProfileKind::Rail, self.smooth_rail)?;
        ContactPair::new(&wheel, &rail, self.layout(roll))
    }
}

/// The elastic-contact settings for `--wheel-load` (default: the built-in HSFV1's static
/// wheel load) and `--patch-region` (default: HSFV1's) with HSFV1's wheel/rail material.
pub fn elastic_settings(
    wheel_load: Option<f64>,
    region: Option<crate::contact::PatchRegion>,
) -> Result<ElasticSettings, InputError> {
    let vehicle = Vehicle::hsfv1();
    let load = match wheel_load {
        Some(load) => load,
        None => static_wheel_load(&crate::model::Layout::of(&vehicle)?),
    };
    if !(load.is_finite() && load > 0.0 && load <= 1e6) {
        return Err(InputError::parameter(
            "--wheel-load",
            load,
            "expected a vertical wheel load in (0, 1e6] N",
        ));
    }
    let c = &vehicle.contact;
    let material = Material::from_shear_modulus(c.shear_modulus_pa, c.poisson_ratio);
    Ok(ElasticSettings {
        region: region.unwrap_or(c.patch_region),
        ..ElasticSettings::new(material, load)
    })
}
