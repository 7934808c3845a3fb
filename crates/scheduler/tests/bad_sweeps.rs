//! Non-finite or absurd values in a sweep file are refused with a message that names the
//! file and the key (issue 5: "refused by validation with a message ... in the CLI and
//! sweep files"). TOML itself can spell `nan`, `inf` and `-inf`.

use fbpack_scheduler::study::sweep::Study;

fn refused(text: &str) -> String {
    let full = format!("name = \"bad\"\n{text}");
    match Study::parse(&full, "bad.toml") {
        Err(e) => e.to_string(),
        Ok(study) => match study.expand() {
            Err(e) => e.to_string(),
            Ok(jobs) => panic!("{text:?} was accepted: {} jobs", jobs.len()),
        },
    }
}

#[test]
fn sweep_files_refuse_non_finite_and_absurd_values_with_file_and_key() {
    let cases: &[(&str, &str)] = &[
        ("eps = nan\n", "`eps`"),
        ("eps = inf\n", "`eps`"),
        ("eps_r = -inf\n", "`eps_r`"),
        ("n_tau = nan\n", "`n_tau`"),
        ("eta0 = nan\n", "`eta0`"),
        ("eta0 = -0.2\n", "`eta0`"),
        ("gamma1 = nan\n", "`gamma1`"),
        ("gamma1 = -1.0\n", "`gamma1`"),
        ("gamma1 = 0.4\ngamma2 = inf\n", "`gamma2`"),
        ("growth_g0 = nan\n", "`growth_g0`"),
        ("n = 0\n", "`n`"),
        ("n = 1\n", "n"),
        ("n = -5\n", "`n`"),
        ("[grid]\neps = [0.1, nan]\n", "grid.eps"),
        ("[grid]\ngamma1 = [0.0, -inf]\n", "grid.gamma1"),
        // a box smaller than a particle (eq. 17): refused at expansion, naming the file
        ("n = 50\ngamma1 = 40.0\neta0 = 0.5\n", "smallest valid n"),
    ];
    for (text, want) in cases {
        let msg = refused(text);
        assert!(
            msg.contains("bad.toml"),
            "{text:?}: message {msg:?} does not name the file"
        );
        assert!(
            msg.contains(want),
            "{text:?}: message {msg:?} lacks {want:?}"
        );
    }
}
