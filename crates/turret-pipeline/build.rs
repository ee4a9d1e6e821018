//! Fingerprints the workspace's source so that a manifest written by other
//! code never looks current: `reproduce` skips a stage only when its params
//! hash *and* this fingerprint match. Every crate under `crates/` counts (the
//! stages live in another crate than this one, and the math in three more).

use std::path::{Path, PathBuf};

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs" || x == "toml") {
            out.push(p);
        }
    }
}

fn main() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    println!("cargo:rerun-if-changed={}", crates.display());
    let mut roots: Vec<PathBuf> = std::fs::read_dir(&crates)
        .map(|d| {
            d.flatten()
                .map(|e| e.path())
                .filter(|p| p.is_dir())
                .collect()
        })
        .unwrap_or_default();
    roots.sort();
    let mut files = Vec::new();
    for root in &roots {
        collect(&root.join("src"), &mut files);
        files.push(root.join("Cargo.toml"));
    }
    files.sort();
    // FNV-1a: stable across platforms and Rust versions, no build dependency.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for f in &files {
        let rel = f
            .strip_prefix(&crates)
            .unwrap_or(f)
            .to_string_lossy()
            .replace('\\', "/");
        for b in rel.bytes().chain(std::fs::read(f).unwrap_or_default()) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    println!("cargo:rustc-env=TURRET_SOURCE_HASH={h:016x}");
}
