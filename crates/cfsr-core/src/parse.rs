//! Parsing of the snake-case names of enums (the core's and the scenario's): one spelling per
//! variant, one parser per enum ([`crate::named_variants!`]: `FromStr` and, with the `serde` feature,
//! serde as the name), and an error that lists the accepted names.

use core::fmt;

/// A name that matches none of an enum's variants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownVariant {
    /// What was being parsed, e.g. `"relative gravity model"`.
    pub what: &'static str,
    /// Every accepted name.
    pub accepted: &'static [&'static str],
}

impl fmt::Display for UnknownVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {}: expected one of ", self.what)?;
        for (k, name) in self.accepted.iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            write!(f, "\"{name}\"")?;
        }
        Ok(())
    }
}

#[cfg(feature = "std")]
impl std::error::Error for UnknownVariant {}

/// The variant of `variants` whose `name` is `s` (exact, case-sensitive match).
pub fn parse_variant<T: Copy>(
    s: &str,
    variants: &[T],
    name: impl Fn(T) -> &'static str,
    what: &'static str,
    accepted: &'static [&'static str],
) -> Result<T, UnknownVariant> {
    variants.iter().copied().find(|&v| name(v) == s).ok_or(UnknownVariant { what, accepted })
}

/// Implements, for an enum with the associated consts `ALL` (every variant) and `NAMES` (their
/// names, in the same order) and a method `name(self) -> &'static str`: `FromStr` by
/// [`parse_variant`] and, with the `serde` feature of cfsr-core, `Serialize`/`Deserialize` as
/// that name. `$what` names the kind of value in the error, e.g. `"operation mode"`.
#[macro_export]
macro_rules! named_variants {
    ($ty:ty, $what:literal) => {
        impl ::core::str::FromStr for $ty {
            type Err = $crate::parse::UnknownVariant;

            /// Parses one of the type's `NAMES`.
            fn from_str(s: &str) -> ::core::result::Result<Self, Self::Err> {
                $crate::parse::parse_variant(s, &<$ty>::ALL, <$ty>::name, $what, &<$ty>::NAMES)
            }
        }
        $crate::__named_serde!($ty);
    };
}

/// The serde half of [`crate::named_variants!`] (with the `serde` feature).
#[cfg(feature = "serde")]
#[doc(hidden)]
#[macro_export]
macro_rules! __named_serde {
    ($ty:ty) => {
        impl $crate::parse::serde::Serialize for $ty {
            fn serialize<S: $crate::parse::serde::Serializer>(&self, s: S) -> ::core::result::Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }
        impl<'de> $crate::parse::serde::Deserialize<'de> for $ty {
            fn deserialize<D: $crate::parse::serde::Deserializer<'de>>(d: D) -> ::core::result::Result<Self, D::Error> {
                d.deserialize_str($crate::parse::NameVisitor::<$ty>::new())
            }
        }
    };
}

/// The serde half of [`crate::named_variants!`] (nothing without the `serde` feature).
#[cfg(not(feature = "serde"))]
#[doc(hidden)]
#[macro_export]
macro_rules! __named_serde {
    ($ty:ty) => {};
}

#[cfg(feature = "serde")]
#[doc(hidden)]
pub use serde;

/// Deserializes a name by the type's `FromStr` ([`crate::named_variants!`]); the error lists the names.
#[cfg(feature = "serde")]
#[doc(hidden)]
pub struct NameVisitor<T>(core::marker::PhantomData<T>);

#[cfg(feature = "serde")]
impl<T> NameVisitor<T> {
    /// The visitor.
    pub const fn new() -> Self {
        Self(core::marker::PhantomData)
    }
}

#[cfg(feature = "serde")]
impl<T> Default for NameVisitor<T> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(feature = "serde")]
impl<T: core::str::FromStr<Err = UnknownVariant>> serde::de::Visitor<'_> for NameVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a name")
    }

    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<T, E> {
        v.parse().map_err(E::custom)
    }
}
