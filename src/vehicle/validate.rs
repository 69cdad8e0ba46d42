//! The physical checks on a parsed [`Vehicle`]: one rule per field (finite, positive, in a
//! range) and the consistency of the geometry. A failure names the dotted field path.

mod layout;

use super::Vehicle;
use crate::error::InputError;

/// A field that failed a check: where (dotted path), what value, why.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct BadField {
    pub path: String,
    pub value: String,
    pub reason: String,
}

impl BadField {
    /// The failure of `path` with `value`, and why.
    pub fn new(path: impl Into<String>, value: impl ToString, reason: impl Into<String>) -> Self {
        BadField {
            path: path.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// The error for a parameter set not tied to a file.
    pub fn into_parameter_error(self) -> InputError {
        InputError::parameter(self.path, self.value, self.reason)
    }
}

/// What a field must satisfy.
#[derive(Debug, Clone, Copy)]
enum Rule {
    Positive,
    NonNegative,
    /// Closed or half-open interval `[lo, hi]`; `lo_open` excludes lo, `hi_open` excludes hi.
    Range {
        lo: f64,
        hi: f64,
        lo_open: bool,
        hi_open: bool,
    },
}

const fn closed(lo: f64, hi: f64) -> Rule {
    Rule::Range {
        lo,
        hi,
        lo_open: false,
        hi_open: false,
    }
}

impl Rule {
    fn check(self, path: &str, value: f64) -> Result<(), BadField> {
        let fail = |reason: String| Err(BadField::new(path, value, reason));
        if !value.is_finite() {
            return fail("must be a finite number".into());
        }
        match self {
            Rule::Positive if value <= 0.0 => fail("must be > 0".into()),
            Rule::NonNegative if value < 0.0 => fail("must be >= 0".into()),
            Rule::Range {
                lo,
                hi,
                lo_open,
                hi_open,
            } => {
                let below = if lo_open { value <= lo } else { value < lo };
                let above = if hi_open { value >= hi } else { value > hi };
                if below || above {
                    let open = if lo_open { '(' } else { '[' };
                    let close = if hi_open { ')' } else { ']' };
                    fail(format!("must lie in {open}{lo}, {hi}{close}"))
                } else {
                    Ok(())
                }
            }
            _ => Ok(()),
        }
    }
}

/// Longest profile smoothing length accepted [m]: beyond it the spline flattens the flange
/// itself (measured profiles are smoothed over 0.5-3 mm).
pub const MAX_SMOOTHING_M: f64 = 0.01;

/// Every numeric field with its dotted path and rule, in file order.
fn numeric_fields(v: &Vehicle) -> Vec<(&'static str, f64, Rule)> {
    use Rule::*;
    let (w, g, c) = (&v.wheelset, &v.track_geometry, &v.contact);
    let mut fields = vec![
        ("wheelset.mass_kg", w.mass_kg, Positive),
        (
            "wheelset.roll_inertia_kg_m2",
            w.roll_inertia_kg_m2,
            Positive,
        ),
        (
            "wheelset.spin_inertia_kg_m2",
            w.spin_inertia_kg_m2,
            Positive,
        ),
        ("wheelset.yaw_inertia_kg_m2", w.yaw_inertia_kg_m2, Positive),
        (
            "wheelset.nominal_rolling_radius_m",
            w.nominal_rolling_radius_m,
            closed(0.2, 0.8),
        ),
        (
            "wheelset.contact_semi_distance_m",
            w.contact_semi_distance_m,
            Positive,
        ),
        (
            "wheelset.flange_back_spacing_m",
            w.flange_back_spacing_m,
            Positive,
        ),
        ("track_geometry.gauge_m", g.gauge_m, closed(0.5, 2.0)),
        (
            "track_geometry.gauge_measuring_depth_m",
            g.gauge_measuring_depth_m,
            closed(0.0, 0.05),
        ),
        (
            "track_geometry.rail_inclination_ratio",
            g.rail_inclination_ratio,
            closed(0.0, 0.1),
        ),
        (
            "track_geometry.rail_head_centre_distance_m",
            g.rail_head_centre_distance_m,
            Positive,
        ),
        (
            "contact.friction_coefficient",
            c.friction_coefficient,
            Range {
                lo: 0.0,
                hi: 1.0,
                lo_open: true,
                hi_open: false,
            },
        ),
        ("contact.shear_modulus_pa", c.shear_modulus_pa, Positive),
        (
            "contact.poisson_ratio",
            c.poisson_ratio,
            Range {
                lo: 0.0,
                hi: 0.5,
                lo_open: false,
                hi_open: true,
            },
        ),
        (
            "environment.gravity_m_per_s2",
            v.environment.gravity_m_per_s2,
            Positive,
        ),
        (
            "smoothing.wheel_length_m",
            v.smoothing.wheel_length_m,
            closed(0.0, MAX_SMOOTHING_M),
        ),
        (
            "smoothing.rail_length_m",
            v.smoothing.rail_length_m,
            closed(0.0, MAX_SMOOTHING_M),
        ),
    ];
    if let Some(t) = &v.track {
        fields.extend([
            (
                "track.rail_vertical_mass_kg",
                t.rail_vertical_mass_kg,
                Positive,
            ),
            (
                "track.rail_vertical_stiffness_n_per_m",
                t.rail_vertical_stiffness_n_per_m,
                Positive,
            ),
            (
                "track.rail_vertical_damping_n_s_per_m",
                t.rail_vertical_damping_n_s_per_m,
                NonNegative,
            ),
            ("track.lateral_mass_kg", t.lateral_mass_kg, Positive),
            (
                "track.lateral_stiffness_n_per_m",
                t.lateral_stiffness_n_per_m,
                Positive,
            ),
            (
                "track.lateral_damping_n_s_per_m",
                t.lateral_damping_n_s_per_m,
                NonNegative,
            ),
        ]);
    }
    fields
}

/// Checks every field, then the geometry as a whole; the first failure is returned.
pub(super) fn check(v: &Vehicle) -> Result<(), BadField> {
    for (path, value, rule) in numeric_fields(v) {
        rule.check(path, value)?;
    }
    layout::check(&v.body, &v.element)?;
    consistency(v)
}

/// Relations between fields that each looked fine alone.
fn consistency(v: &Vehicle) -> Result<(), BadField> {
    let g = &v.track_geometry;
    let w = &v.wheelset;
    let half_back = 0.5 * w.flange_back_spacing_m;
    let require = |ok: bool, path: &str, value: f64, reason: String| {
        if ok {
            Ok(())
        } else {
            Err(BadField::new(path, value, reason))
        }
    };
    require(
        w.flange_back_spacing_m < g.gauge_m,
        "wheelset.flange_back_spacing_m",
        w.flange_back_spacing_m,
        format!("must be less than the gauge {} m", g.gauge_m),
    )?;
    require(
        g.rail_head_centre_distance_m > g.gauge_m,
        "track_geometry.rail_head_centre_distance_m",
        g.rail_head_centre_distance_m,
        format!("must exceed the gauge {} m", g.gauge_m),
    )?;
    // A wheel tread is about 0.135 m wide: the nominal contact point lies on it.
    let (lo, hi) = (half_back, half_back + 0.15);
    require(
        w.contact_semi_distance_m > lo && w.contact_semi_distance_m < hi,
        "wheelset.contact_semi_distance_m",
        w.contact_semi_distance_m,
        format!(
            "must lie on the wheel tread, between half the flange-back spacing ({lo} m) and {hi} m"
        ),
    )?;
    law_fits_layout(v)?;
    if v.name.trim().is_empty() {
        return Err(BadField::new(
            "name",
            format!("{:?}", v.name),
            "must not be empty",
        ));
    }
    Ok(())
}

/// The contact law has its parameters, and every wheelset moves in the coordinates the law
/// acts on: lateral and yaw always; with the tables also vertical and roll (the normal
/// contact), with the conical law nothing else (it has no normal dynamics).
fn law_fits_layout(v: &Vehicle) -> Result<(), BadField> {
    use crate::contact::ContactLaw;
    use crate::vehicle::{BodyKind, Dof};
    let fail = |path: String, value: String, reason: &str| Err(BadField::new(path, value, reason));
    match (v.contact.law, &v.conical) {
        (ContactLaw::Conical, None) => {
            return fail(
                "contact.law".into(),
                "\"conical\"".into(),
                "the conical law needs a [conical] table",
            )
        }
        (ContactLaw::Tables, Some(_)) => {
            return fail(
                "conical.conicity".into(),
                "(table)".into(),
                "[conical] is used only with contact.law = \"conical\"",
            )
        }
        (ContactLaw::Conical, Some(c)) => {
            let checks = [
                (
                    "conical.conicity",
                    c.conicity,
                    c.conicity > 0.0 && c.conicity <= 0.5,
                    "(0, 0.5]",
                ),
                (
                    "conical.normal_load_n",
                    c.normal_load_n,
                    c.normal_load_n > 0.0,
                    "> 0",
                ),
                (
                    "conical.creep_force_scale_n",
                    c.creep_force_scale_n,
                    c.creep_force_scale_n > 0.0,
                    "> 0",
                ),
                (
                    "conical.creep_normalisers",
                    c.creep_normalisers[0].min(c.creep_normalisers[1]),
                    c.creep_normalisers.iter().all(|n| *n > 0.0),
                    "> 0 (both)",
                ),
                (
                    "conical.flange_clearance_m",
                    c.flange_clearance_m,
                    (0.0..=0.05).contains(&c.flange_clearance_m),
                    "[0, 0.05]",
                ),
                (
                    "conical.flange_stiffness_n_per_m",
                    c.flange_stiffness_n_per_m,
                    c.flange_stiffness_n_per_m >= 0.0,
                    ">= 0",
                ),
            ];
            for (path, value, ok, range) in checks {
                if !value.is_finite() || !ok {
                    return fail(
                        path.into(),
                        value.to_string(),
                        &format!("must be finite and {range}"),
                    );
                }
            }
        }
        (ContactLaw::Tables, None) => {}
    }
    for (i, b) in v.body.iter().enumerate() {
        if b.kind != BodyKind::Wheelset {
            continue;
        }
        let dofs = b.coordinates();
        let has = |d: Dof| dofs.contains(&d);
        let (needs, allowed): (&[Dof], &[Dof]) = match v.contact.law {
            ContactLaw::Tables => (&[Dof::Y, Dof::Z, Dof::Roll, Dof::Yaw], &Dof::WHEELSET),
            ContactLaw::Conical => (&[Dof::Y, Dof::Yaw], &[Dof::Y, Dof::Yaw]),
        };
        let law = match v.contact.law {
            ContactLaw::Tables => "the tables' contact law",
            ContactLaw::Conical => "the conical law",
        };
        if let Some(d) = needs.iter().find(|d| !has(**d)) {
            return fail(
                format!("body[{i}].dofs"),
                format!("{:?}", dofs.iter().map(|d| d.name()).collect::<Vec<_>>()),
                &format!("{law} needs a wheelset to move in {}", d.name()),
            );
        }
        if let Some(d) = dofs.iter().find(|d| !allowed.contains(d)) {
            return fail(
                format!("body[{i}].dofs"),
                d.name().to_string(),
                &format!("{law} puts no force on a wheelset's {}", d.name()),
            );
        }
    }
    Ok(())
}
