//! Named choices: every setting a user picks from a list (a parallax method, a debug view, a
//! backend) is one enum implementing [`Choice`], so the command line, scene files, figures and
//! the viewer all read the same list ([`Choice::ALL`]) and the same spellings ([`Choice::name`],
//! plus accepted [`Choice::aliases`]).
//!
//! [`choice!`](crate::choice!) writes the impls from one table of variants and names; its
//! `match` is exhaustive, so a variant added without a name does not compile.

use std::fmt;

/// A name that is none of the accepted ones.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} {found:?}: expected one of {expected}")]
pub struct ParseNameError {
    /// What was being chosen, as [`Choice::WHAT`] spells it.
    pub what: &'static str,
    /// The name as given, trimmed.
    pub found: String,
    /// Every accepted name, comma-separated, for the message.
    pub expected: String,
}

/// One user-facing choice. Implemented by [`choice!`](crate::choice!).
pub trait Choice: Copy + Eq + fmt::Debug + 'static {
    /// What is being chosen, for messages: "parallax method".
    const WHAT: &'static str;
    /// Every value, in the order lists and menus show them.
    const ALL: &'static [Self];
    /// The canonical spelling of every value, in the order of [`Choice::ALL`].
    const NAMES: &'static [&'static str];

    /// The one spelling used on the command line, in scene files, docs and messages.
    fn name(self) -> &'static str;

    /// Older or alternative spellings that parse to this value too.
    fn aliases(self) -> &'static [&'static str];

    /// The value whose name or alias is `s`, ignoring ASCII case.
    fn parse_name(s: &str) -> Result<Self, ParseNameError> {
        let s = s.trim();
        Self::ALL
            .iter()
            .copied()
            .find(|v| {
                v.name().eq_ignore_ascii_case(s)
                    || v.aliases().iter().any(|a| a.eq_ignore_ascii_case(s))
            })
            .ok_or_else(|| ParseNameError {
                what: Self::WHAT,
                found: s.to_owned(),
                expected: Self::NAMES.join(", "),
            })
    }
}

/// Serde's side of a [`Choice`]: a string (name or alias), or a boolean where `true`/`false`
/// are aliases (so `shadows = true` and `shadows = "on"` mean the same).
pub fn deserialize<'de, T: Choice, D: serde::Deserializer<'de>>(d: D) -> Result<T, D::Error> {
    struct V<T>(std::marker::PhantomData<T>);
    impl<T: Choice> serde::de::Visitor<'_> for V<T> {
        type Value = T;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            let article = if T::WHAT.starts_with(['a', 'e', 'i', 'o', 'u']) {
                "an"
            } else {
                "a"
            };
            write!(f, "{article} {}: one of {}", T::WHAT, T::NAMES.join(", "))
        }
        fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<T, E> {
            T::parse_name(s).map_err(|_| E::unknown_variant(s, T::NAMES))
        }
        fn visit_bool<E: serde::de::Error>(self, b: bool) -> Result<T, E> {
            T::parse_name(if b { "true" } else { "false" })
                .map_err(|_| E::invalid_type(serde::de::Unexpected::Bool(b), &self))
        }
    }
    d.deserialize_any(V(std::marker::PhantomData))
}

/// Implements [`Choice`], `ALL`, `name()`, `Display`, `FromStr` and serde for an enum from one
/// table: `choice!(Type, "what", { Variant => "name" | "alias", ... });`.
#[macro_export]
macro_rules! choice {
    ($ty:ident, $what:literal, { $($variant:ident => $name:literal $(| $alias:literal)*),+ $(,)? }) => {
        impl $ty {
            /// Every value, in the order lists and menus show them.
            pub const ALL: [Self; [$($name),+].len()] = [$(Self::$variant),+];

            /// The one spelling used on the command line, in scene files and messages.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $name,)+
                }
            }
        }

        impl $crate::choice::Choice for $ty {
            const WHAT: &'static str = $what;
            const ALL: &'static [Self] = &$ty::ALL;
            const NAMES: &'static [&'static str] = &[$($name),+];

            fn name(self) -> &'static str {
                $ty::name(self)
            }

            fn aliases(self) -> &'static [&'static str] {
                match self {
                    $(Self::$variant => &[$($alias),*],)+
                }
            }
        }

        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::std::str::FromStr for $ty {
            type Err = $crate::choice::ParseNameError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                <Self as $crate::choice::Choice>::parse_name(s)
            }
        }

        impl ::serde::Serialize for $ty {
            fn serialize<S: ::serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $ty {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $crate::choice::deserialize(d)
            }
        }
    };
}

/// On or off: the one vocabulary of switches a user sets by name (`--self-shadows on`,
/// `shadows = "on"` or `shadows = true` in a scene file).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Toggle {
    /// Off: the feature is not used.
    #[default]
    Off,
    /// On: the feature is used.
    On,
}

crate::choice!(Toggle, "switch", {
    On => "on" | "true",
    Off => "off" | "false",
});

impl From<bool> for Toggle {
    fn from(on: bool) -> Self {
        if on { Self::On } else { Self::Off }
    }
}

impl From<Toggle> for bool {
    fn from(t: Toggle) -> Self {
        t == Toggle::On
    }
}

/// The graphics API the renderer opens (`--backend`, `WGPU_BACKEND`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Backend {
    /// Vulkan (Mesa's lavapipe on machines without a GPU).
    Vulkan,
    /// OpenGL ES through EGL (Mesa's llvmpipe on machines without a GPU).
    Gl,
}

crate::choice!(Backend, "backend", {
    Vulkan => "vulkan" | "vk",
    Gl => "gl" | "opengl" | "gles",
});

/// How hard a software rasteriser's JIT (Mesa's llvmpipe and lavapipe) optimises the shaders
/// it compiles at their first draw (`--compile`). Real GPUs' drivers ignore it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShaderCompile {
    /// Skip LLVM's optimisation passes: about half the compile, frames about 1.3× slower.
    /// Right when each pipeline draws once (one image), where the compile is most of the run.
    Quick,
    /// LLVM's full optimisation: the fastest frames, for anything that draws many.
    Full,
}

crate::choice!(ShaderCompile, "shader compile", {
    Quick => "quick" | "fast",
    Full => "full" | "optimised" | "optimized",
});

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_aliases_and_errors() {
        assert_eq!("ON".parse::<Toggle>(), Ok(Toggle::On));
        assert_eq!("true".parse::<Toggle>(), Ok(Toggle::On));
        assert_eq!("opengl".parse::<Backend>(), Ok(Backend::Gl));
        let e = "yes".parse::<Toggle>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown switch \"yes\": expected one of on, off"
        );
        for t in Toggle::ALL {
            assert_eq!(t.to_string().parse::<Toggle>(), Ok(t));
        }
    }
}
