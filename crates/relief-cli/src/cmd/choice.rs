//! clap's side of relief-core's named choices: one generic value parser built from a
//! [`Choice`]'s `ALL`, so every flag lists, parses and reports the same names (and aliases)
//! as scene files do, and no enum is mirrored here.

use std::ffi::OsStr;
use std::marker::PhantomData;

use clap::builder::{PossibleValue, TypedValueParser};
use relief_core::Choice;

/// The value parser of a flag taking one `T`: `#[arg(value_parser = choice::<T>())]`.
pub fn choice<T: Choice + Send + Sync>() -> ChoiceParser<T> {
    ChoiceParser(PhantomData)
}

#[derive(Debug, Clone, Copy)]
pub struct ChoiceParser<T>(PhantomData<T>);

/// The value parser of `--bits 8|16`.
pub fn bits() -> impl TypedValueParser<Value = relief_core::bake::BitDepth> {
    clap::builder::PossibleValuesParser::new(["8", "16"]).map(|s| {
        if s == "16" {
            relief_core::bake::BitDepth::Sixteen
        } else {
            relief_core::bake::BitDepth::Eight
        }
    })
}

/// `a, b or c`.
pub fn or_list(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [one] => (*one).to_owned(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}

impl<T: Choice + Send + Sync> TypedValueParser for ChoiceParser<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        // Through clap's own closure parser, so the error reads like every other invalid value.
        let parse = |s: &str| {
            T::parse_name(s).map_err(|_| format!("invalid value '{s}': use {}", or_list(T::NAMES)))
        };
        TypedValueParser::parse_ref(&parse, cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(T::ALL.iter().map(|v| {
            PossibleValue::new(v.name()).aliases(v.aliases().iter().copied())
        })))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_read_as_prose() {
        assert_eq!(or_list(&["on", "off"]), "on or off");
        assert_eq!(or_list(&["a", "b", "c"]), "a, b or c");
        assert_eq!(or_list(&["one"]), "one");
    }
}
