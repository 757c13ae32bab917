//! Records the git commit the library is built from (`flagella::GIT_COMMIT`, shown by
//! `flagella --version` and written into every output manifest); "unknown" outside a git
//! checkout (a source tarball) or without git.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let output = Command::new("git").args(args).output().ok()?;
    if !output.status.success() {
        return None;
    }
    let text = String::from_utf8(output.stdout).ok()?;
    let text = text.trim();
    (!text.is_empty()).then(|| text.to_string())
}

fn main() {
    let commit = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=FLAGELLA_GIT_COMMIT={commit}");
    // Rebuild when HEAD moves: the HEAD file (branch switches), its reflog, the branch refs
    // (commits) and the packed refs; only paths that exist (a missing one would rerun every
    // build).
    let mut watched = vec![
        git(&["rev-parse", "--git-path", "HEAD"]),
        // The reflog of HEAD grows with every commit, checkout and reset.
        git(&["rev-parse", "--git-path", "logs/HEAD"]),
        git(&["rev-parse", "--git-path", "refs/heads"]),
    ];
    if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watched.push(git(&["rev-parse", "--git-path", &branch]));
    }
    watched.push(git(&["rev-parse", "--git-path", "packed-refs"]));
    for path in watched.into_iter().flatten() {
        if std::path::Path::new(&path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
