//! Choices named by a string in a scenario file (`simulate.integrator = "vern9"`,
//! `model.damping.kind = "joint"`, …): one deserializer for all of them, so that a value of
//! the wrong type is named with the choices (`invalid type: integer `3`, expected one of
//! "rk4", "dopri5", …`) instead of serde's message for enums, which speaks of unit variants.

use std::fmt;

use serde::de::{self, Visitor};
use serde::{Deserialize, Deserializer};

/// A choice that files name by a string.
pub trait Named: Copy + 'static {
    /// Every choice, in the order messages list them.
    const ALL: &'static [Self];
    /// The name in files and on the command line.
    fn name(self) -> &'static str;
}

/// Reads a [`Named`] choice: a string that is one of the names.
pub fn deserialize<'de, D: Deserializer<'de>, T: Named>(d: D) -> Result<T, D::Error> {
    d.deserialize_any(NameVisitor(std::marker::PhantomData))
}

/// [`deserialize`] for an optional field (with `#[serde(default)]`: absent is `None`, and so
/// is a JSON `null`).
pub fn deserialize_option<'de, D: Deserializer<'de>, T: Named>(d: D) -> Result<Option<T>, D::Error> {
    struct ByName<T>(T);
    impl<'de, T: Named> Deserialize<'de> for ByName<T> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            deserialize(d).map(ByName)
        }
    }
    Option::<ByName<T>>::deserialize(d).map(|choice| choice.map(|ByName(c)| c))
}

struct NameVisitor<T>(std::marker::PhantomData<T>);

impl<T: Named> Visitor<'_> for NameVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("one of ")?;
        for (i, choice) in T::ALL.iter().enumerate() {
            let separator = if i == 0 { "" } else { ", " };
            write!(f, "{separator}\"{}\"", choice.name())?;
        }
        f.write_str(" (in quotes)")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<T, E> {
        match T::ALL.iter().find(|choice| choice.name() == v) {
            Some(&choice) => Ok(choice),
            None => Err(E::custom(format_args!("unknown variant `{v}`, expected {}", Choices::<T>::new()))),
        }
    }
}

/// The names of `T` as serde's `unknown_variant` lists them (`` `a` ``, `` `a` or `b` ``,
/// `` one of `a`, `b`, `c` ``), without the static list that function needs.
struct Choices<T>(std::marker::PhantomData<T>);

impl<T> Choices<T> {
    fn new() -> Self {
        Self(std::marker::PhantomData)
    }
}

impl<T: Named> fmt::Display for Choices<T> {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match T::ALL {
            [] => f.write_str("no value"),
            [one] => write!(f, "`{}`", one.name()),
            [a, b] => write!(f, "`{}` or `{}`", a.name(), b.name()),
            all => {
                f.write_str("one of ")?;
                for (i, choice) in all.iter().enumerate() {
                    let separator = if i == 0 { "" } else { ", " };
                    write!(f, "{separator}`{}`", choice.name())?;
                }
                Ok(())
            }
        }
    }
}

/// `Deserialize` by [`deserialize`] for each listed type.
macro_rules! deserialize_by_name {
    ($($t:ty),*) => {$(
        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $crate::names::deserialize(d)
            }
        }
    )*};
}
pub(crate) use deserialize_by_name;

/// [`Named`] from each listed type's own `ALL` and `name`, and `Deserialize` by name.
macro_rules! named_by_its_own_list {
    ($($t:ident),*) => {$(
        impl $crate::names::Named for $t {
            const ALL: &'static [Self] = &$t::ALL;
            fn name(self) -> &'static str {
                $t::name(self)
            }
        }
        $crate::names::deserialize_by_name!($t);
    )*};
}
pub(crate) use named_by_its_own_list;

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Colour {
        Red,
        DarkBlue,
    }

    impl Named for Colour {
        const ALL: &'static [Self] = &[Colour::Red, Colour::DarkBlue];
        fn name(self) -> &'static str {
            match self {
                Colour::Red => "red",
                Colour::DarkBlue => "dark_blue",
            }
        }
    }
    deserialize_by_name!(Colour);

    #[derive(Debug, Deserialize)]
    struct File {
        colour: Colour,
    }

    #[derive(Debug, Deserialize, PartialEq)]
    struct Optional {
        #[serde(default, deserialize_with = "deserialize_option")]
        colour: Option<Colour>,
    }

    #[test]
    fn an_optional_choice_may_be_absent_or_null() {
        let read = |json: &str| serde_json::from_str::<Optional>(json).map_err(|e| e.to_string());
        assert_eq!(read(r#"{"colour": "red"}"#), Ok(Optional { colour: Some(Colour::Red) }));
        assert_eq!(read("{}"), Ok(Optional { colour: None }));
        assert_eq!(read(r#"{"colour": null}"#), Ok(Optional { colour: None }));
        assert!(read(r#"{"colour": 2}"#).is_err_and(|e| e.contains("expected one of \"red\", \"dark_blue\"")));
        let toml = |text: &str| toml::from_str::<Optional>(text).map_err(|e| e.message().to_string());
        assert_eq!(toml("colour = \"dark_blue\""), Ok(Optional { colour: Some(Colour::DarkBlue) }));
        assert_eq!(toml(""), Ok(Optional { colour: None }));
    }

    fn read(text: &str) -> Result<Colour, String> {
        toml::from_str::<File>(text).map(|f| f.colour).map_err(|e| e.message().to_string())
    }

    #[test]
    fn names_are_read_and_anything_else_is_named_with_the_choices() {
        assert_eq!(read("colour = \"red\""), Ok(Colour::Red));
        assert_eq!(read("colour = \"dark_blue\""), Ok(Colour::DarkBlue));
        let choices = "expected one of \"red\", \"dark_blue\" (in quotes)";
        assert_eq!(read("colour = 3"), Err(format!("invalid type: integer `3`, {choices}")));
        assert_eq!(read("colour = true"), Err(format!("invalid type: boolean `true`, {choices}")));
        assert_eq!(read("colour = [1]"), Err(format!("invalid type: sequence, {choices}")));
        assert_eq!(read("colour = { a = 1 }"), Err(format!("invalid type: map, {choices}")));
        assert_eq!(read("colour = \"blue\""), Err("unknown variant `blue`, expected `red` or `dark_blue`".to_string()));
    }
}
