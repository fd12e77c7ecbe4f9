//! Enums written by name: the plan's JSON, the command line and the page read a value such as
//! `controller.kind` by its name, and print it by the same name. `by_name_serde` gives such an
//! enum (`ALL` and `name`) `FromStr`, `Deserialize` and `Serialize`, worded as serde's derived
//! enum words them, and [`Names`], by which the schema lists its names.

use serde::de::{self, Visitor};
use std::fmt;

/// An enum written by name, as the schema reads it: every name, and a value's.
pub trait Names: Copy {
    /// Every value's name, in the order the page offers them (the enum's `ALL`).
    const NAMES: &'static [&'static str];

    /// The value's name, as the plan JSON writes it.
    fn name(self) -> &'static str;
}

/// The one of `values` whose `name` is `s`, or serde's message listing the names (for the
/// command line's and the page's names, worded as the plan reader words them).
pub fn by_name<T: Copy>(values: &[T], name: fn(T) -> &'static str, s: &str) -> Result<T, String> {
    match values.iter().find(|v| name(**v) == s) {
        Some(v) => Ok(*v),
        None => {
            let quoted: Vec<String> = values.iter().map(|v| format!("`{}`", name(*v))).collect();
            let expected = match quoted.as_slice() {
                [one] => one.clone(),
                [a, b] => format!("{a} or {b}"),
                _ => format!("one of {}", quoted.join(", ")),
            };
            Err(format!("unknown variant `{s}`, expected {expected}"))
        }
    }
}

/// `FromStr` (by [`by_name`]), `Deserialize`, `Serialize` and [`Names`] for enums of names
/// (`ALL`, `name`): read from a JSON string, written as their name. The same JSON and the same messages ("unknown
/// variant `x`, expected one of …", raised where the string is, so the path names it) as serde's
/// derived enum, in a smaller module (serde's derived enums of `BoardKind`, `ControllerKind`,
/// `SimCommand`, `ServoPreset`, `servo::Preset` and `footsteps::Side`, `BoardKind` read through
/// a `String`, cost 1 871 bytes of the page's gzipped module; docs/engineering.md, Module size). A value of another type is "invalid
/// type: …, expected a string".
macro_rules! by_name_serde {
    ($($t:ty),+) => {$(
        impl std::str::FromStr for $t {
            type Err = String;

            fn from_str(s: &str) -> Result<Self, String> {
                $crate::names::by_name(&<$t>::ALL, <$t>::name, s)
            }
        }

        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                d.deserialize_str($crate::names::Parse(std::marker::PhantomData))
            }
        }

        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl $crate::names::Names for $t {
            const NAMES: &'static [&'static str] = &{
                let mut names = [""; <$t>::ALL.len()];
                let mut i = 0;
                while i < names.len() {
                    names[i] = <$t>::ALL[i].name();
                    i += 1;
                }
                names
            };

            fn name(self) -> &'static str {
                <$t>::name(self)
            }
        }
    )+};
}
pub(crate) use by_name_serde;

/// The visitor of the plan's values written as a string ([`by_name_serde`]'s enums,
/// [`ExportFormat`]): the string read by `T`'s `FromStr`, whose message is the error.
pub(crate) struct Parse<T>(pub std::marker::PhantomData<T>);

impl<T: std::str::FromStr<Err = String>> Visitor<'_> for Parse<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a string")
    }

    fn visit_str<E: de::Error>(self, s: &str) -> Result<T, E> {
        s.parse().map_err(E::custom)
    }
}
