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
