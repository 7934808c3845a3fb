//! The `fbpack pack` flags, made from the kernel's parameter table: one `--flag` per
//! settable parameter, its `--help` the table's, parsed into the kernel's [`Settings`]
//! with `#[command(flatten)]` of [`ParamFlags`]. A flag that is not given stays out of
//! the settings, so that [`Settings::resolve`] applies the same defaults as a sweep file.

use clap::builder::ValueParser;
use clap::{Arg, ArgMatches, Args, Command, FromArgMatches};

use fbpack_kernel::param::{Param, Settings, Value};

/// The parameters of a packing as `fbpack pack` flags (clap cannot be taught the kernel's
/// own type: the kernel knows no command line).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParamFlags(pub Settings);

/// Parses one flag's text as its parameter's kind (the domain is checked by
/// [`Settings::resolve`], with the message a sweep file gets).
fn parse(p: Param, text: &str) -> Result<Value, String> {
    if p.takes_auto() && text == "auto" {
        return Ok(Value::Auto);
    }
    if p.is_integer() {
        text.parse::<u64>().map(Value::Int).map_err(|_| {
            format!(
                "{} must be {}{}",
                p.name(),
                p.spec().text,
                if p.takes_auto() { " or \"auto\"" } else { "" }
            )
        })
    } else {
        text.parse::<f64>()
            .map(Value::Float)
            .map_err(|_| format!("{} must be a number, {}", p.name(), p.spec().text))
    }
}

impl FromArgMatches for ParamFlags {
    fn from_arg_matches(m: &ArgMatches) -> Result<ParamFlags, clap::Error> {
        let mut s = ParamFlags::default();
        s.update_from_arg_matches(m)?;
        Ok(s)
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        for p in Param::SETTABLE {
            if let Some(v) = m.get_one::<Value>(p.name()) {
                self.0.set(p, *v);
            }
        }
        Ok(())
    }
}

impl Args for ParamFlags {
    fn augment_args(cmd: Command) -> Command {
        Param::SETTABLE.into_iter().fold(cmd, |cmd, p| {
            let spec = p.spec();
            let flag = spec.flag.expect("a settable parameter has a flag");
            cmd.arg(
                Arg::new(spec.name)
                    .long(flag)
                    .value_name(flag.to_uppercase().replace('-', "_"))
                    .help(format!("{} [default: {}]", spec.help, spec.default_text()))
                    .allow_hyphen_values(true)
                    .value_parser(ValueParser::new(move |t: &str| parse(p, t))),
            )
        })
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        ParamFlags::augment_args(cmd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(clap::Parser, Debug)]
    struct Cli {
        #[command(flatten)]
        params: ParamFlags,
    }

    fn parse_args(args: &[&str]) -> Result<Settings, clap::Error> {
        use clap::Parser;
        Cli::try_parse_from(std::iter::once("pack").chain(args.iter().copied())).map(|c| c.params.0)
    }

    #[test]
    fn flags_set_only_what_is_given() {
        let s = parse_args(&["--gamma", "0.4", "--n-tau", "1e3", "--n", "auto"]).unwrap();
        assert_eq!(s.given(Param::Gamma1), Some(Value::Float(0.4)));
        assert_eq!(s.given(Param::NTau), Some(Value::Float(1000.0)));
        assert_eq!(s.given(Param::N), Some(Value::Auto));
        assert_eq!(s.given(Param::Eps), None);
        assert_eq!(
            parse_args(&["--seed", "9223372036854775808"])
                .unwrap()
                .given(Param::Seed),
            Some(Value::Int(1 << 63))
        );
    }

    #[test]
    fn a_bad_flag_names_the_parameter() {
        let e = parse_args(&["--n", "2.5"]).unwrap_err().to_string();
        assert!(
            e.contains("--n") && e.contains("n must be an integer in [2"),
            "{e}"
        );
        let e = parse_args(&["--eps", "x"]).unwrap_err().to_string();
        assert!(e.contains("eps must be a number"), "{e}");
        assert!(parse_args(&["--seed", "auto"]).is_err());
    }
}
