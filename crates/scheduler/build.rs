//! Records the git commit this crate is built from as `FBPACK_COMMIT` (the short hash,
//! or `unknown` outside a git checkout), which the store writes beside every result.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

fn main() {
    let commit = git(&["rev-parse", "--short=7", "HEAD"]).unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=FBPACK_COMMIT={commit}");
    // rebuild when HEAD moves: HEAD itself (a checkout), the branch it points to (a
    // commit) and packed-refs (a gc)
    // (only paths that exist: cargo reruns a build script whose watched file is missing
    // on every build)
    let mut watch: Vec<String> = ["HEAD", "packed-refs"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watch.push(r);
    }
    for path in watch {
        if let Some(p) = git(&["rev-parse", "--git-path", &path]) {
            if std::path::Path::new(&p).exists() {
                println!("cargo:rerun-if-changed={p}");
            }
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
