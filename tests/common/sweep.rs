//! The text of a small sweep file, shared by the tests of the command line
//! (`tests/cli/main.rs`) and of the scheduler (`crates/scheduler/tests/`), which include
//! this file by path.

/// The text of a sweep file of one study, `replicas` packings of `n` particles at
/// `n_tau`, ε = 0.1 and ε_r = 0.02, on a grid of `gamma1` (a TOML array), as a string
/// constant: `gamma1_sweep!("tiny", "what for", replicas = 2, n = 100, n_tau = 1000,
/// gamma1 = "[0.0, 0.4]")`.
macro_rules! gamma1_sweep {
    ($name:literal, $description:literal, replicas = $replicas:literal, n = $n:literal,
     n_tau = $n_tau:literal, gamma1 = $gamma1:literal) => {
        concat!(
            "\nname = \"",
            $name,
            "\"\n",
            "description = \"",
            $description,
            "\"\n",
            "replicas = ",
            $replicas,
            "\n",
            "n = ",
            $n,
            "\n",
            "n_tau = ",
            $n_tau,
            "\n",
            "eps = 0.1\n",
            "eps_r = 0.02\n",
            "[grid]\n",
            "gamma1 = ",
            $gamma1,
            "\n",
        )
    };
}
