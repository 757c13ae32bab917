//! The repository stands alone: no tracked text file (code, docs, configs, scripts) refers to
//! a file outside it, such as a sibling `shared` checkout or the machine the code was
//! written on. (The searched-for strings are assembled at run time so that this file does not
//! match itself.)

use std::path::{Path, PathBuf};

/// Directories that hold build products or version-control data, not sources.
fn skipped(name: &str) -> bool {
    name.starts_with("target")
        || (name.starts_with('.') && name != ".ci")
        || name == "out"
        || name == "__pycache__"
}

fn text_files(dir: &Path, found: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let entry = entry.unwrap();
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if entry.file_type().unwrap().is_dir() {
            if !skipped(&name) {
                text_files(&path, found);
            }
        } else if [
            "rs", "md", "toml", "py", "pyi", "sh", "sbatch", "txt", "cfg", "yml", "yaml", "json",
        ]
        .iter()
        .any(|e| path.extension().is_some_and(|x| x == *e))
            || name == "run"
        {
            found.push(path);
        }
    }
}

#[test]
fn no_file_refers_to_paths_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = Vec::new();
    text_files(&root, &mut files);
    assert!(
        files.len() > 50,
        "only {} files found under {}",
        files.len(),
        root.display()
    );
    let forbidden = [
        ["..", "/shared"].concat(),
        ["/", "work/"].concat(),
        ["/", "work/shared"].concat(),
    ];
    let mut offenders = Vec::new();
    for file in &files {
        let Ok(text) = std::fs::read_to_string(file) else {
            continue;
        };
        for (n, line) in text.lines().enumerate() {
            if forbidden.iter().any(|f| line.contains(f.as_str())) {
                offenders.push(format!("{}:{}: {}", file.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "references outside the repository:\n{}",
        offenders.join("\n")
    );
}
