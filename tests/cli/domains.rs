//! Every row of the kernel's domain table, at both edges, through `fbpack pack` flags and
//! through sweep files: a value on the edge (inside) is not refused for its domain, a value
//! just beyond it is refused before any work with a message naming the parameter, and
//! every `pack` flag's `--help` states the table's domain. docs/PARAMETERS.md prints the
//! same table (checked here too).

use std::path::Path;

use fbpack_kernel::param::value::Default;
use fbpack_kernel::param::{Param, Spec, Value, SPECS};

use crate::support::*;

/// `fbpack ARGS` in `dir`: its exit code (-1 for a signal) and stderr.
fn code_and_stderr(args: &[&str], dir: &Path) -> (i32, String) {
    let out = run(args, dir);
    (out.status.code().unwrap_or(-1), text(&out.stderr))
}

/// The flags of `pack` and the parameter each sets.
const FLAGS: [(&str, Param); 13] = [
    ("--n", Param::N),
    ("--gamma", Param::Gamma1),
    ("--gamma2", Param::Gamma2),
    ("--x1", Param::X1),
    ("--eps", Param::Eps),
    ("--eps-r", Param::EpsR),
    ("--n-tau", Param::NTau),
    ("--eta0", Param::Eta0),
    ("--seed", Param::Seed),
    ("--max-iter", Param::MaxIter),
    ("--growth-g0", Param::GrowthG0),
    ("--growth-iter", Param::GrowthIter),
    ("--growth-tol", Param::GrowthTol),
];

fn fmt(d: &Spec, x: f64) -> String {
    // 2⁶³ − 1 and 2⁶³ are the same f64: write the seed's edges exactly
    if d.name == "seed" && x >= 9.2e18 {
        return if x > d.hi {
            "9223372036854775808".into()
        } else {
            "9223372036854775807".into()
        };
    }
    if d.integer {
        format!("{}", x as u64)
    } else {
        format!("{x:?}")
    }
}

/// The two edges of a row and the values just beyond them (`None` where beyond is not
/// expressible, such as an integer below 0).
fn edges(d: &Spec) -> [(f64, Option<f64>); 2] {
    let eps_lo = if d.integer {
        1.0
    } else {
        1e-6 * d.lo.abs().max(1e-3)
    };
    let eps_hi = if d.integer {
        1.0
    } else {
        1e-6 * d.hi.abs().max(1e-3)
    };
    let inside_lo = if d.lo_open { d.lo + eps_lo } else { d.lo };
    let inside_hi = if d.hi_open { d.hi - eps_hi } else { d.hi };
    let beyond_lo = if d.lo_open { d.lo } else { d.lo - eps_lo };
    let beyond_hi = if d.hi_open {
        d.hi
    } else if d.name == "seed" {
        f64::INFINITY // written as 2⁶³ by `fmt`
    } else {
        d.hi + eps_hi
    };
    [
        (
            inside_lo,
            (beyond_lo >= 0.0 || !d.integer).then_some(beyond_lo),
        ),
        (inside_hi, Some(beyond_hi)),
    ]
}

/// Whether a message is a domain refusal of `name`.
fn refuses(msg: &str, name: &str) -> bool {
    msg.contains("is out of range") && msg.contains(name)
}

fn pack_with(flag: &str, value: &str, dir: &Path) -> (i32, String) {
    // small and stopped after one iteration: only validation is tested
    let mut args = vec!["pack", "--n", "100", "--n-tau", "100", "--max-iter", "1"];
    let mut own = vec![flag.to_string(), value.to_string()];
    if flag == "--x1" {
        own.extend(["--gamma2".into(), "0.4".into()]);
    }
    if flag == "--max-iter" {
        args.truncate(5);
    }
    if flag == "--n" || flag == "--n-tau" {
        args = vec!["pack", "--max-iter", "1"];
    }
    let own: Vec<&str> = own.iter().map(String::as_str).collect();
    args.extend(own);
    code_and_stderr(&args, dir)
}

#[test]
fn every_pack_flag_is_refused_beyond_its_domain_and_not_at_its_edge() {
    let dir = tempdir();
    for (flag, knob) in FLAGS {
        let d = knob.spec();
        let name = if knob == Param::Gamma1 || knob == Param::Gamma2 {
            "gamma"
        } else {
            knob.name()
        };
        for (inside, beyond) in edges(d) {
            // 5e7 particles would be allocated on a machine with the memory for them
            if !(knob == Param::N && inside == d.hi) {
                let (_, err) = pack_with(flag, &fmt(d, inside), dir.path());
                assert!(
                    !refuses(&err, name) && !err.contains("panicked"),
                    "{flag} {inside} (on the edge) was refused: {err}"
                );
            }
            if let Some(b) = beyond {
                let (code, err) = pack_with(flag, &fmt(d, b), dir.path());
                assert_eq!(code, 1, "{flag} {b}: {err}");
                assert!(refuses(&err, name), "{flag} {b}: {err}");
            }
        }
    }
}

/// `replicas` is a study's key, not a parameter: its domain as the sweep format states it.
fn replicas_row() -> Spec {
    Spec {
        name: "replicas",
        flag: None,
        integer: true,
        default: Default::Is(Value::Int(1)),
        lo: 1.0,
        lo_open: false,
        hi: 100_000.0,
        hi_open: false,
        text: "an integer in [1, 100000]",
        why: "",
        names: &[],
        help: "",
    }
}

#[test]
fn every_sweep_key_is_refused_beyond_its_domain_and_not_at_its_edge() {
    let dir = tempdir();
    let db = dir.path().join("db.sqlite");
    let replicas = replicas_row();
    let keys: Vec<(&str, &Spec)> = FLAGS
        .iter()
        .map(|(_, k)| (k.name(), k.spec()))
        .chain([("replicas", &replicas)])
        .collect();
    for (key, d) in keys {
        for (inside, beyond) in edges(d) {
            for (x, should_refuse) in [(Some(inside), false), (beyond, true)] {
                let Some(x) = x else { continue };
                // an integer beyond i64 cannot be written in TOML at all
                if d.name == "seed" && x > d.hi {
                    continue;
                }
                let mut text = String::from("name = \"edge\"\n");
                if key != "n" {
                    text.push_str("n = 100\n");
                }
                if key != "n_tau" {
                    text.push_str("n_tau = 100\n");
                }
                if key == "x1" {
                    text.push_str("gamma2 = 0.4\n");
                }
                text.push_str(&format!("{key} = {}\n", fmt(d, x)));
                let path = dir.path().join("edge.toml");
                std::fs::write(&path, &text).unwrap();
                let (code, err) = code_and_stderr(
                    &["run", word(&path), "--dry-run", "--db", word(&db)],
                    dir.path(),
                );
                let domain_refusal =
                    err.contains("is out of range") && err.contains(&format!("`{key}`"));
                if should_refuse {
                    assert_eq!(code, 1, "{text}: {err}");
                    assert!(domain_refusal, "{text}: {err}");
                } else {
                    assert!(
                        !domain_refusal && !err.contains("panicked"),
                        "{text}: {err}"
                    );
                }
            }
        }
    }
    assert!(!db.exists(), "a dry run wrote a database");
}

#[test]
fn every_pack_flag_help_states_its_domain_and_the_docs_print_the_table() {
    let help = stdout(&["pack", "--help"], Path::new("."));
    let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
    for (flag, knob) in FLAGS {
        let d = knob.spec();
        // the first words of the domain, e.g. "in [0, 100]" or "an integer in [1, 1000000]"
        let core = d
            .text
            .split(" (")
            .next()
            .unwrap()
            .split(", dense")
            .next()
            .unwrap();
        let at = help
            .find(&format!("{flag} <"))
            .unwrap_or_else(|| panic!("{flag} not in --help"));
        let next = FLAGS
            .iter()
            .filter_map(|(f, _)| help[at + 2..].find(&format!(" {f} <")).map(|i| at + 2 + i))
            .chain(help[at + 2..].find(" --out <").map(|i| at + 2 + i))
            .min()
            .unwrap_or(help.len());
        assert!(
            help[at..next].contains(core),
            "--help of {flag} lacks its domain {core:?}: {}",
            &help[at..next]
        );
    }
    let doc = std::fs::read_to_string(repo().join("docs/PARAMETERS.md")).unwrap();
    // the table of every parameter is `fbpack params --format markdown`, verbatim
    let table = stdout(&["params", "--format", "markdown"], Path::new("."));
    assert!(
        doc.contains(&table),
        "docs/PARAMETERS.md lacks the table of `fbpack params --format markdown`:\n{table}"
    );
    for d in SPECS.iter().chain([&replicas_row()]) {
        let row = format!("| `{}` | {} |", d.name, d.text);
        assert!(doc.contains(&row), "docs/PARAMETERS.md lacks the row {row}");
    }
}
