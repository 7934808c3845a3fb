//! The macro that turns the one description of the parameters (`table.rs`) into the
//! [`Param`](super::table::Param) enum, the table of their [`Spec`](super::value::Spec)s
//! and the [`Resolved`](super::table::Resolved) struct with one typed field each, so
//! that a new parameter is one row of that table.

/// `parameters! { /// doc  Variant field: Type [field attributes] { Spec literal }, ... }`
/// defines `Param` (the variants, in order), `Param::ALL`, `SPECS` (the rows, in the
/// same order) and `Resolved` (one field per row, with `get` and `set` by `Param`).
macro_rules! parameters {
    ($(
        $(#[doc = $doc:literal])*
        $variant:ident $field:ident : $ty:ty [$(#[$fattr:meta])*] $spec:expr
    ),* $(,)?) => {
        /// A parameter of a packing, as the user names it: every `fbpack pack` flag, sweep
        /// key, database column and export column is one of these, in this order.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Param {
            $($(#[doc = $doc])* $variant,)*
        }

        impl Param {
            /// Every parameter, in canonical order (the order of the table).
            pub const ALL: [Param; [$(stringify!($variant)),*].len()] = [$(Param::$variant),*];
        }

        /// The description of every parameter, in the order of [`Param::ALL`].
        pub const SPECS: [Spec; [$(stringify!($variant)),*].len()] = [$($spec),*];

        /// Every parameter of one packing resolved to a number (no "auto" left): what a
        /// stored job is. `gamma2` and `x1` are `None` for one species.
        #[derive(Clone, Debug, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        pub struct Resolved {
            $($(#[doc = $doc])* $(#[$fattr])* pub $field: $ty,)*
            /// The rows of a tabulated size distribution (`size_dist` number-mix,
            /// volume-mix, list or sieve): not a row of the table (a list, not a number),
            /// left out of the canonical JSON when absent, so a file's content is part of
            /// the job's identity.
            #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
            pub size_table: Option<crate::sizes::SizeTable>,
        }

        impl Resolved {
            /// The parameters that `f` gives each [`Param`].
            pub fn from_fn(f: impl Fn(Param) -> Option<Value>) -> Resolved {
                Resolved {
                    $($field: FromValue::from_value(f(Param::$variant)),)*
                    size_table: None,
                }
            }

            /// The value of a parameter (`None`: absent, as `gamma2` of one species).
            pub fn get(&self, p: Param) -> Option<Value> {
                match p {
                    $(Param::$variant => ToValue::to_value(&self.$field),)*
                }
            }

            /// Sets a parameter (a [`Value::Auto`] or a value of the other kind is
            /// converted as [`FromValue`] says; callers resolve "auto" first).
            pub fn set(&mut self, p: Param, v: Option<Value>) {
                match p {
                    $(Param::$variant => self.$field = FromValue::from_value(v),)*
                }
            }
        }
    };
}

pub(crate) use parameters;
