//! Reading a command's `--help` and the README's synopsis of it.
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The workspace's root folder.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every `--flag` in `text` but `--help` and `--version`.
pub fn long_flags(text: &str) -> BTreeSet<String> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
        .filter(|w| w.starts_with("--") && w.len() > 2 && !matches!(*w, "--help" | "--version"))
        .map(str::to_string)
        .collect()
}

/// The README's first ```` ```text ```` block that starts with `prefix` (a command's synopsis),
/// `None` if there is none.
pub fn readme_block(prefix: &str) -> Option<String> {
    let readme = std::fs::read_to_string(repo_root().join("README.md")).ok()?;
    let block = readme
        .split("```text\n")
        .find(|b| b.starts_with(prefix))
        .and_then(|b| b.split("```").next())?;
    Some(block.to_string())
}
