//! C enums at the boundary: a C caller may pass any integer where an enum is declared, and a
//! Rust enum holding a value outside its variants is undefined behaviour, so each enum
//! parameter arrives as its own raw type (`RawFormat` for `enum KDRTFormat`, a `u32` the header
//! declares as the enum: see `cbindgen.toml`) and becomes the Rust enum through one `TryFrom`.
//! One enum's raw type is not another's: a buffer type cannot be passed where a format is
//! expected.

use crate::Error;

/// A value C passed for an enum that is none of the enum's values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownValue {
    /// The C enum's name (`KDRTFormat`).
    pub enum_name: &'static str,
    /// The value passed.
    pub value: u32,
}

impl From<UnknownValue> for Error {
    fn from(unknown: UnknownValue) -> Error {
        Error::invalid_argument(format!("{} is not a {} value", unknown.value, unknown.enum_name))
    }
}

/// `raw_enum!(/// doc, RawFoo => KDRTFoo [VARIANT, ...])`: the raw type `RawFoo` of the C enum
/// `KDRTFoo` (defined beside it, in plain Rust, for cbindgen to read), with `From<KDRTFoo>` and
/// the one `TryFrom<RawFoo>` that checks a value C passed. The list names every variant: an
/// exhaustive match refuses a list that misses one.
///
/// `raw_enum!(/// doc, RawFoo => KDRTFoo bits [FLAG, ...])` is the raw type of a C enum of bit
/// flags, whose values are their combinations: `checked` refuses unknown bits, `contains` tests
/// one flag.
macro_rules! raw_enum {
    ($(#[$doc:meta])* $raw:ident => $enum:ident bits [$($variant:ident),* $(,)?]) => {
        $(#[$doc])*
        #[repr(transparent)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct $raw(pub u32);

        impl From<$enum> for $raw {
            fn from(value: $enum) -> Self {
                $raw(value as u32)
            }
        }

        impl $raw {
            /// Every bit of the flags.
            pub const ALL: u32 = 0 $(| $enum::$variant as u32)*;

            /// These flags; an error when a bit is none of theirs.
            pub fn checked(self) -> Result<Self, $crate::capi::raw_enum::UnknownValue> {
                match self.0 & !Self::ALL {
                    0 => Ok(self),
                    _ => Err($crate::capi::raw_enum::UnknownValue { enum_name: stringify!($enum), value: self.0 }),
                }
            }

            /// True when `flag` is set.
            pub fn contains(self, flag: $enum) -> bool {
                self.0 & flag as u32 != 0
            }
        }

        // The list above names every flag.
        const _: fn($enum) = |value| match value {
            $($enum::$variant => {})*
        };
    };
    ($(#[$doc:meta])* $raw:ident => $enum:ident [$($variant:ident),* $(,)?]) => {
        $(#[$doc])*
        #[repr(transparent)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct $raw(pub u32);

        impl From<$enum> for $raw {
            fn from(value: $enum) -> Self {
                $raw(value as u32)
            }
        }

        impl TryFrom<$raw> for $enum {
            type Error = $crate::capi::raw_enum::UnknownValue;

            fn try_from(raw: $raw) -> Result<Self, Self::Error> {
                $(const $variant: u32 = $enum::$variant as u32;)*
                match raw.0 {
                    $($variant => Ok($enum::$variant),)*
                    value => Err($crate::capi::raw_enum::UnknownValue { enum_name: stringify!($enum), value }),
                }
            }
        }

        // The list above names every variant.
        const _: fn($enum) = |value| match value {
            $($enum::$variant => {})*
        };
    };
}
pub(crate) use raw_enum;
