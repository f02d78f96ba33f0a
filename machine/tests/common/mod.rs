//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use localize::Measurement;
use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `cas` binary.
pub fn cas(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cas"))
        .args(args)
        .output()
        .expect("run cas")
}

/// Runs `cas`, requires exit status 0, and parses its stdout as one JSON document.
pub fn cas_json(args: &[&str]) -> serde_json::Value {
    let out = cas(args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("cas writes UTF-8");
    assert_eq!(
        text.trim_end().lines().count(),
        1,
        "{args:?}: one JSON line"
    );
    serde_json::from_str(&text).expect("cas writes JSON")
}

/// The faces of the bracket that its tests probe.
pub const BRACKET_FACES: [&str; 6] = [
    "base-bottom",
    "base-top",
    "upright-back",
    "upright-front",
    "left-base",
    "bore",
];

/// Writes `content` to a file called `name` in a directory of its own (tests run in parallel
/// threads of one process, so no two calls share a directory).
pub fn temp(name: &str, content: &str) -> PathBuf {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("cas-test-{}-{k}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name.replace(' ', "-"));
    std::fs::write(&p, content).unwrap();
    p
}

/// Measurements as a points CSV (x,y,z,face), every digit kept.
pub fn points_csv(m: &[Measurement]) -> String {
    let mut s = String::from("x,y,z,face\n");
    for p in m {
        s.push_str(&format!(
            "{:.17},{:.17},{:.17},{}\n",
            p.point.x, p.point.y, p.point.z, p.face
        ));
    }
    s
}
