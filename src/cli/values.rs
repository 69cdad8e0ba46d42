//! The command line's names for the physics' choices: clap's `ValueEnum` for the enums the
//! core defines without knowing of clap (precision, normal-contact model, creep patch, patch
//! region), each value with its help line.

use crate::contact::{ContactLaw, ContactModel, CreepPatch, PatchRegion, WheelContacts};
use crate::simulate::Precision;
use clap::builder::PossibleValue;
use clap::ValueEnum;

macro_rules! value_enum {
    ($t:ident { $($variant:ident => $name:literal, $help:literal;)+ }) => {
        impl ValueEnum for $t {
            fn value_variants<'a>() -> &'a [Self] {
                &[$($t::$variant),+]
            }
            fn to_possible_value(&self) -> Option<PossibleValue> {
                Some(match self {
                    $($t::$variant => PossibleValue::new($name).help($help),)+
                })
            }
        }
    };
}

value_enum!(Precision {
    F64 => "f64", "f64: the physics reference";
    F32 => "f32", "f32: the CPU twin of the GPU kernel";
});

value_enum!(ContactModel {
    Elastic => "elastic",
        "Kik–Piotrowski virtual penetration: every loaded patch under the static wheel load; \
         the default for dynamics";
    Rigid => "rigid",
        "Rigid single-point contact (minimum gap) with a Hertz ellipse; EN 15302's convention";
});

value_enum!(ContactLaw {
    Tables => "tables", "The profiles' contact tables with Hertz and FASTSIM; the default";
    Conical => "conical",
        "Conical wheels, heuristic creep law, dead-band flange (the Cooperrider benchmark)";
});

value_enum!(CreepPatch {
    Shaped => "shaped",
        "The patch's own strips: half-lengths and bounds along the band; the default";
    Ellipse => "ellipse",
        "The equivalent ellipse only (rigid tables always use Hertz's)";
});

value_enum!(WheelContacts {
    Patches => "patches",
        "Each patch (or contact point) its own contact where a wheel has several; the default";
    One => "one", "One contact per wheel at its patches' load-weighted geometry";
});

value_enum!(PatchRegion {
    HertzConsistent => "hertz-consistent",
        "ε_x, ε_y from Hertz at the patch's effective curvature ratio: a Hertzian gap gives the \
         Hertz ellipse (the default)";
    KikPiotrowski => "kik-piotrowski",
        "Kik and Piotrowski's published ε = 0.55 in both directions";
});

#[cfg(test)]
mod tests {
    use super::*;

    /// Every value parses back from its name, and the names are the ones the files use.
    #[test]
    fn names_round_trip() {
        fn round_trip<T: ValueEnum + PartialEq + std::fmt::Debug>() -> Vec<String> {
            T::value_variants()
                .iter()
                .map(|v| {
                    let name = v.to_possible_value().unwrap().get_name().to_string();
                    assert_eq!(&T::from_str(&name, false).unwrap(), v);
                    name
                })
                .collect()
        }
        assert_eq!(round_trip::<Precision>(), ["f64", "f32"]);
        assert_eq!(round_trip::<ContactModel>(), ["elastic", "rigid"]);
        assert_eq!(round_trip::<CreepPatch>(), ["shaped", "ellipse"]);
        assert_eq!(round_trip::<WheelContacts>(), ["patches", "one"]);
        assert_eq!(
            round_trip::<PatchRegion>(),
            ["hertz-consistent", "kik-piotrowski"]
        );
    }
}
