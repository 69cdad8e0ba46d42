//! The WGSL text of the declarations the CPU and the GPU share, produced from their Rust
//! definitions so that a layout or a value cannot drift between the two: [`wgsl_struct!`]
//! declares a `#[repr(C)]` + `bytemuck::Pod` struct and its WGSL `struct` (field names, WGSL
//! types from the Rust types, byte offsets for the layout test), [`WgslConst`] a WGSL
//! `const` line from a Rust constant's value. Only text comes from here; the GPU backend
//! (`gpu::prelude`) lists what the shaders get.
//!
//! WGSL types from Rust types ([`WgslType`]): `f32`, `u32`, `i32` by name, `[T; N]` as
//! `array<T, N>`, a struct declared by [`wgsl_struct!`] by its WGSL name. Every type is made
//! of 4-byte scalars, so WGSL's storage layout has no implicit padding and matches
//! `#[repr(C)]` field for field; padding the uniform rules need is written out as fields on
//! both sides (a test in `gpu::prelude` checks sizes and offsets with naga's layouter).

/// A Rust type with a WGSL spelling.
pub trait WgslType {
    /// The WGSL type (`f32`, `array<f32, 3>`, `Params`).
    fn wgsl_type() -> String;
}

impl WgslType for f32 {
    fn wgsl_type() -> String {
        "f32".to_string()
    }
}

impl WgslType for u32 {
    fn wgsl_type() -> String {
        "u32".to_string()
    }
}

impl WgslType for i32 {
    fn wgsl_type() -> String {
        "i32".to_string()
    }
}

impl<T: WgslType, const N: usize> WgslType for [T; N] {
    fn wgsl_type() -> String {
        format!("array<{}, {N}>", T::wgsl_type())
    }
}

/// One field of a shared struct: its name, WGSL type and byte offset in the Rust struct.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WgslField {
    pub name: &'static str,
    pub ty: String,
    pub offset: usize,
}

/// A struct shared by the CPU and the GPU (declared by [`wgsl_struct!`]).
pub trait WgslStruct: WgslType + Sized {
    /// The struct's WGSL name.
    const NAME: &'static str;

    /// The fields in declaration order.
    fn wgsl_fields() -> Vec<WgslField>;

    /// Size of the Rust struct in bytes.
    fn size() -> usize {
        std::mem::size_of::<Self>()
    }

    /// The WGSL declaration (`struct Name { field: type, ... }`).
    fn wgsl_struct() -> String {
        let mut out = format!("struct {} {{\n", Self::NAME);
        for field in Self::wgsl_fields() {
            out.push_str(&format!("    {}: {},\n", field.name, field.ty));
        }
        out.push_str("}\n");
        out
    }
}

/// One WGSL `const` declaration from a Rust value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WgslConst {
    pub name: &'static str,
    /// `u32` or `f32`.
    pub ty: &'static str,
    /// The WGSL literal.
    pub value: String,
}

impl WgslConst {
    /// `const NAME: u32 = {value}u;` (a count or an index; panics beyond u32).
    pub fn u32(name: &'static str, value: usize) -> WgslConst {
        let value = u32::try_from(value)
            .unwrap_or_else(|_| panic!("WGSL constant {name} = {value} exceeds u32"));
        WgslConst {
            name,
            ty: "u32",
            value: format!("{value}u"),
        }
    }

    /// `const NAME: f32 = ...;` holding exactly `value` (see [`f32_literal`]).
    pub fn f32(name: &'static str, value: f32) -> WgslConst {
        WgslConst {
            name,
            ty: "f32",
            value: f32_literal(value),
        }
    }

    /// The declaration line.
    pub fn line(&self) -> String {
        format!("const {}: {} = {};", self.name, self.ty, self.value)
    }
}

/// A WGSL literal of exactly `value`: the shortest decimal of the f64 equal to it, which a
/// WGSL compiler reads as an abstract float (f64) and converts to f32 without rounding (a
/// shortest f32 decimal would be rounded twice, decimal to f64 to f32). Panics on a
/// non-finite value (WGSL has no literal for it).
pub fn f32_literal(value: f32) -> String {
    assert!(value.is_finite(), "no WGSL literal for {value}");
    let text = format!("{:?}", value as f64);
    if text.contains(['.', 'e']) {
        text
    } else {
        format!("{text}.0")
    }
}

/// Declares a `#[repr(C)]` struct of 4-byte scalars and arrays of them (or of other shared
/// structs) that is `bytemuck::Pod`, together with its WGSL declaration ([`WgslStruct`]).
///
/// `pub struct GpuCase => CaseParams { pub a: u32, ... }` declares `GpuCase` (deriving
/// `Clone`, `Copy`, `Pod`, `Zeroable`; further derives go on the attributes) whose WGSL name
/// is `CaseParams`. `pub struct Params<R: Real> => Params<f32> { pub a: R, ... }` declares
/// a struct generic over its float (its attributes carry the derives), `Pod` for the given
/// instance after compile-time checks that every field is `Pod` and that the instance has no
/// padding, and whose WGSL declaration is that instance's.
///
/// A field written `pub x: [f32; N_STATE] as State` takes the WGSL type `State` (an alias the
/// prelude declares for the same type) instead of its spelled-out type: naga takes a named
/// alias and its spelled-out type for two different types, so a field that the shaders pass
/// where they expect the alias has to be declared with it (the layout test still compares
/// the sizes and offsets).
macro_rules! wgsl_struct {
    (@type $ty:ty) => {
        <$ty as $crate::wgsl::WgslType>::wgsl_type()
    };
    (@type $ty:ty as $wty:ident) => {
        stringify!($wty).to_string()
    };
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident => $wgsl:ident {
            $( $(#[$fmeta:meta])* $fvis:vis $field:ident : $ty:ty $(as $wty:ident)? ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[repr(C)]
        #[derive(Clone, Copy, ::bytemuck::Pod, ::bytemuck::Zeroable)]
        $vis struct $name {
            $( $(#[$fmeta])* $fvis $field: $ty, )*
        }

        impl $crate::wgsl::WgslType for $name {
            fn wgsl_type() -> String {
                stringify!($wgsl).to_string()
            }
        }

        impl $crate::wgsl::WgslStruct for $name {
            const NAME: &'static str = stringify!($wgsl);

            fn wgsl_fields() -> Vec<$crate::wgsl::WgslField> {
                vec![$( $crate::wgsl::WgslField {
                    name: stringify!($field),
                    ty: $crate::wgsl::wgsl_struct!(@type $ty $(as $wty)?),
                    offset: ::std::mem::offset_of!($name, $field),
                } ),*]
            }
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident<$r:ident: $bound:path> => $wgsl:ident<$inst:ty> {
            $( $(#[$fmeta:meta])* $fvis:vis $field:ident : $ty:ty $(as $wty:ident)? ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[repr(C)]
        $vis struct $name<$r: $bound> {
            $( $(#[$fmeta])* $fvis $field: $ty, )*
        }

        const _: () = {
            // Every field is Pod when the float is (arrays of Pod are Pod) ...
            fn fields_are_pod<$r: $bound + ::bytemuck::Pod>() {
                fn pod<T: ::bytemuck::Pod>() {}
                $( pod::<$ty>(); )*
            }
            let _: fn() = fields_are_pod::<$inst>;
            // ... and the instance has no padding: its size is the sum of its fields'.
            const fn field_bytes<$r: $bound>() -> usize {
                0 $( + ::std::mem::size_of::<$ty>() )*
            }
            assert!(::std::mem::size_of::<$name<$inst>>() == field_bytes::<$inst>());
        };

        // SAFETY: `#[repr(C)]`, every field `Pod` and no padding (both checked above).
        unsafe impl ::bytemuck::Zeroable for $name<$inst> {}
        // SAFETY: as above.
        unsafe impl ::bytemuck::Pod for $name<$inst> {}

        impl $crate::wgsl::WgslType for $name<$inst> {
            fn wgsl_type() -> String {
                stringify!($wgsl).to_string()
            }
        }

        impl $crate::wgsl::WgslStruct for $name<$inst> {
            const NAME: &'static str = stringify!($wgsl);

            fn wgsl_fields() -> Vec<$crate::wgsl::WgslField> {
                fn fields<$r: $bound + $crate::wgsl::WgslType>() -> Vec<$crate::wgsl::WgslField> {
                    vec![$( $crate::wgsl::WgslField {
                        name: stringify!($field),
                        ty: $crate::wgsl::wgsl_struct!(@type $ty $(as $wty)?),
                        offset: ::std::mem::offset_of!($name<$r>, $field),
                    } ),*]
                }
                fields::<$inst>()
            }
        }
    };
}
pub(crate) use wgsl_struct;

#[cfg(test)]
mod tests {
    use super::*;

    wgsl_struct! {
        #[derive(Debug, PartialEq)]
        struct Inner => InnerW {
            a: f32,
            b: [u32; 3],
            c: [f32; 2] as Pair,
        }
    }

    wgsl_struct! {
        #[derive(Debug, Clone, Copy)]
        struct Outer<R: crate::Real> => OuterW<f32> {
            x: R,
            pair: [R; 2],
        }
    }

    #[test]
    fn structs_spell_their_fields_in_wgsl() {
        assert_eq!(
            Inner::wgsl_struct(),
            "struct InnerW {\n    a: f32,\n    b: array<u32, 3>,\n    c: Pair,\n}\n"
        );
        assert_eq!(
            <Outer<f32>>::wgsl_struct(),
            "struct OuterW {\n    x: f32,\n    pair: array<f32, 2>,\n}\n"
        );
        let offsets: Vec<usize> = Inner::wgsl_fields().iter().map(|f| f.offset).collect();
        assert_eq!(offsets, [0, 4, 16]);
        assert_eq!(Inner::size(), 24);
        let outer = Outer::<f32> {
            x: 1.0,
            pair: [2.0, 3.0],
        };
        assert_eq!(bytemuck::cast::<_, [f32; 3]>(outer), [1.0, 2.0, 3.0]);
    }

    #[test]
    fn constants_hold_the_exact_value() {
        assert_eq!(WgslConst::u32("N", 21).line(), "const N: u32 = 21u;");
        assert_eq!(WgslConst::f32("TWO", 2.0).line(), "const TWO: f32 = 2.0;");
        for v in [0.8f32, 1e-3, 1e-8, f32::MAX, f32::MIN_POSITIVE, -0.1, 1e5] {
            let text = f32_literal(v);
            assert_eq!(text.parse::<f64>().unwrap() as f32, v, "{text}");
            assert_eq!(text.parse::<f64>().unwrap(), v as f64, "{text}");
        }
    }
}
