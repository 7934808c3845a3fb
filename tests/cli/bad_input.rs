//! Non-finite or absurd input to `fbpack pack` is refused before any work, with a message
//! that names the value, and a non-zero exit code (issue 5: "refused by validation with a
//! message, in the kernel API and in the CLI").

use crate::support::*;

#[test]
fn cli_refuses_non_finite_and_absurd_parameters_with_a_message() {
    let cases: &[(&[&str], &str)] = &[
        (&["--n", "0"], "species[0].count"),
        (&["--n", "1"], "n = 1"),
        (&["--eps", "nan"], "eps = NaN"),
        (&["--eps", "inf"], "eps = inf"),
        (&["--eps=-0.5"], "eps = -0.5"),
        (&["--eps-r=-1"], "eps_r = -1"),
        (&["--n-tau=-inf"], "n_tau = -inf"),
        (&["--eta0", "NaN"], "eta0 = NaN"),
        (&["--eta0", "1.5"], "eta0 = 1.5"),
        (&["--gamma=-1"], "gamma = -1"),
        (&["--gamma", "inf"], "gamma = inf"),
        (&["--gamma", "2", "--gamma2", "nan"], "gamma = NaN"),
        // a box smaller than a particle (eta0 given: without it the CLI lowers eta0 until
        // eq. 17 holds): the message gives the smallest valid N
        (
            &["--n", "50", "--gamma", "40", "--eta0", "0.5"],
            "smallest valid n",
        ),
        (&["--growth-g0", "nan"], "growth_g0 = NaN"),
    ];
    let dir = tempdir();
    for (args, want) in cases {
        let stderr = refused(&[&["pack"], *args].concat(), dir.path());
        assert!(
            stderr.contains(want),
            "{args:?}: stderr {stderr:?} lacks {want:?}"
        );
    }
}

/// A reader that went away (`fbpack ... | head`) ends the program quietly with 141, the
/// status of a tool killed by SIGPIPE, instead of a panic message.
#[test]
fn a_closed_output_pipe_ends_quietly_with_141() {
    let dir = tempdir();
    let sweep = repo().join("sweeps/quick.toml");
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader); // every write to the pipe now fails with EPIPE
    let out = fbpack()
        .args(["run", word(&sweep), "--dry-run", "--db"])
        .arg(dir.path().join("x.sqlite"))
        .stdout(writer)
        .output()
        .unwrap();
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(141), "stderr: {err}");
    assert!(!err.contains("panicked"), "stderr: {err}");
}

/// A sweep file that is not there is named once, with the reason once (issue 29: "No such
/// file or directory" was printed twice).
#[test]
fn a_missing_sweep_file_is_named_with_its_reason_once() {
    let dir = tempdir();
    let e = refused(&["run", "nope.toml", "--db", "x.sqlite"], dir.path());
    assert!(e.contains("nope.toml: cannot read the sweep file"), "{e}");
    assert_eq!(e.matches("No such file or directory").count(), 1, "{e}");
}
