//! One definition per vocabulary: [`vocabulary!`](crate::vocabulary!) declares an enum
//! together with its names (the spelling used by TOML files, CSV columns, MCAP logs, the
//! CLIs and Python), `ALL`, `name()`, `FromStr` and `Display`, so no other place spells
//! them.
use core::fmt;

/// A name that is not one of a vocabulary's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// What the vocabulary names (e.g. `"voltage model"`).
    pub kind: &'static str,
    /// Its names.
    pub names: &'static [&'static str],
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {}: expected one of ", self.kind)?;
        for (k, n) in self.names.iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            write!(f, "'{n}'")?;
        }
        Ok(())
    }
}

impl core::error::Error for UnknownName {}

/// The name of `names` nearest `given` by edit distance (insertions, deletions, substitutions),
/// if it is at most 2 edits and nearer than any other (ties: none): the "did you mean" of a
/// misspelt key. Names longer than 48 bytes are not compared.
pub fn did_you_mean(given: &str, names: &[&'static str]) -> Option<&'static str> {
    let mut best: Option<(usize, &'static str)> = None;
    let mut tie = false;
    for &n in names {
        let Some(d) = edit_distance(given.as_bytes(), n.as_bytes()) else {
            continue;
        };
        match best {
            Some((b, _)) if d == b => tie = true,
            Some((b, _)) if d > b => {}
            _ => {
                best = Some((d, n));
                tie = false;
            }
        }
    }
    best.filter(|&(d, _)| d <= 2 && !tie).map(|(_, n)| n)
}

/// Levenshtein distance of two byte strings of at most 48 bytes (no allocator: one row).
fn edit_distance(a: &[u8], b: &[u8]) -> Option<usize> {
    const MAX: usize = 48;
    if a.len() > MAX || b.len() > MAX {
        return None;
    }
    let mut row = [0usize; MAX + 1];
    for (j, r) in row.iter_mut().enumerate().take(b.len() + 1) {
        *r = j;
    }
    for (i, &ca) in a.iter().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let up = row[j + 1];
            row[j + 1] = (up + 1).min(row[j] + 1).min(diag + usize::from(ca != cb));
            diag = up;
        }
    }
    Some(row[b.len()])
}

/// Declare an enum with one name per variant:
///
/// ```
/// lmc_core::vocabulary! {
///     /// Doc of the enum.
///     #[derive(Clone, Copy, Debug, PartialEq, Eq)]
///     pub enum Colour("colour") {
///         /// Doc of the variant.
///         Red = "red",
///         Green = "green",
///     }
/// }
/// assert_eq!(Colour::Red.name(), "red");
/// assert_eq!("green".parse::<Colour>(), Ok(Colour::Green));
/// assert_eq!(Colour::NAMES, &["red", "green"]);
/// assert!("blue".parse::<Colour>().unwrap_err().to_string().contains("'red', 'green'"));
/// ```
#[macro_export]
macro_rules! vocabulary {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident ($kind:literal) {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// Every value, in declaration order.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];
            /// Every name, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$($text),+];

            /// The name (as spelled in files, logs, the CLIs and Python).
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }
        }

        impl ::core::str::FromStr for $name {
            type Err = $crate::vocabulary::UnknownName;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                $(if s == $text {
                    return Ok($name::$variant);
                })+
                Err($crate::vocabulary::UnknownName {
                    kind: $kind,
                    names: Self::NAMES,
                })
            }
        }

        impl ::core::fmt::Display for $name {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}
