//! The one registry of stable API names for enums: `as_str`, `parse`,
//! `ALL`, `NAMES` and `Display`, generated from a single table per enum so
//! that a name is written once.

/// Declares an enum whose variants have stable API names.
///
/// ```
/// morphspace_core::named_enum! {
///     /// A colour.
///     #[derive(Debug, Clone, Copy, PartialEq, Eq)]
///     pub enum Colour {
///         /// The sky.
///         Blue = "blue",
///         Red = "red",
///     }
/// }
/// assert_eq!(Colour::parse("blue"), Some(Colour::Blue));
/// assert_eq!(Colour::Red.as_str(), "red");
/// assert_eq!(Colour::NAMES, &["blue", "red"]);
/// assert_eq!(Colour::Blue.to_string(), "blue");
/// ```
#[macro_export]
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $($(#[$vmeta:meta])* $variant:ident = $text:literal,)*
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $($(#[$vmeta])* $variant,)*
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: &'static [$name] = &[$($name::$variant,)*];

            /// Every API name, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$($text,)*];

            /// The stable API name.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)*
                }
            }

            /// The variant of an API name.
            pub fn parse(s: &str) -> Option<$name> {
                match s {
                    $($text => Some($name::$variant),)*
                    _ => None,
                }
            }
        }

        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}
