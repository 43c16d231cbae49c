// Each test file uses part of this module.
#![allow(dead_code)]

//! The pinned `mujoco` wheel in the project's `.venv` (created by `cargo xtask venv`): its library and
//! headers.

use std::path::PathBuf;

pub fn dir() -> PathBuf {
    let lib = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../.venv/lib");
    let found = std::fs::read_dir(&lib).ok().and_then(|d| {
        d.flatten().map(|e| e.path().join("site-packages/mujoco")).find(|p| p.join("include/mujoco/mujoco.h").is_file())
    });
    found.unwrap_or_else(|| panic!("no mujoco wheel under {}: run `cargo xtask venv`", lib.display()))
}

pub fn library() -> PathBuf {
    let d = dir();
    std::fs::read_dir(&d)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("libmujoco.so")))
        .unwrap_or_else(|| panic!("no libmujoco.so* in {}", d.display()))
}
