//! Developer tasks: `cargo xtask ci` runs the checks CI runs (fmt, clippy with warnings denied,
//! the README's test command, and the docs with warnings as errors); `cargo xtask reproduce
//! localize` regenerates the localization study under docs/localize/, `cargo xtask reproduce
//! symmetric` the symmetric-localization reproduction under docs/symmetric/, `cargo xtask
//! reproduce gdt` the worked example of the drawing's own GD&T under docs/gdt/; `cargo xtask
//! generate elements [--count N]` writes a sample of the element-fit reference sets with known
//! exact solutions to docs/elements/.

mod element_sets;
mod envelope_study;
mod gdt_example;
mod house;
mod localize_study;
mod reliability_study;
mod scan_bench;
mod step_corpus;
mod symmetric_study;

use std::process::{Command, ExitCode};

/// Runs `.ci/run`, the one list of CI checks (fmt, clippy, docs, tests with the fuzz targets,
/// packaging).
fn ci() -> bool {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    match Command::new("bash").arg(root.join(".ci/run")).status() {
        Ok(s) if s.success() => true,
        Ok(s) => {
            eprintln!("xtask: .ci/run failed ({s})");
            false
        }
        Err(e) => {
            eprintln!("xtask: could not start bash for .ci/run: {e}");
            false
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("ci") => {
            if ci() {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Some("house") => {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            match house::run(&root) {
                Ok(true) => {
                    eprintln!("xtask: no import cycle, every open public type non-exhaustive");
                    ExitCode::SUCCESS
                }
                Ok(false) => ExitCode::FAILURE,
                Err(e) => {
                    eprintln!("xtask: could not read the sources: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("reproduce") if args.get(1).map(String::as_str) == Some("localize") => {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            match localize_study::run(&root) {
                Ok(()) => {
                    eprintln!("xtask: wrote docs/localize/");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("xtask: could not write docs/localize: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("reproduce") if args.get(1).map(String::as_str) == Some("envelope") => {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            match envelope_study::run(&root) {
                Ok(()) => {
                    eprintln!("xtask: wrote docs/envelope/");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("xtask: could not write docs/envelope: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("reproduce") if args.get(1).map(String::as_str) == Some("reliability") => {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            match reliability_study::run(&root) {
                Ok(()) => {
                    eprintln!("xtask: wrote docs/reliability/");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("xtask: could not write docs/reliability: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("reproduce") if args.get(1).map(String::as_str) == Some("symmetric") => {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            match symmetric_study::run(&root) {
                Ok(()) => {
                    eprintln!("xtask: wrote docs/symmetric/");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("xtask: could not write docs/symmetric: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("reproduce") if args.get(1).map(String::as_str) == Some("gdt") => {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            match gdt_example::run(&root) {
                Ok(()) => {
                    eprintln!("xtask: wrote docs/gdt/ (points, expected values, README)");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("xtask: reproduce gdt: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("step-parse") => {
            let Some(file) = args.get(1) else {
                eprintln!(
                    "xtask: step-parse needs a STEP file, e.g. cargo xtask step-parse part.step"
                );
                return ExitCode::from(2);
            };
            match step_corpus::parse_memory(std::path::Path::new(file)) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("xtask: step-parse: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("step-memory") => match args.get(1) {
            Some(file) => match step_corpus::import_memory(std::path::Path::new(file)) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("xtask: step-memory: {e}");
                    ExitCode::FAILURE
                }
            },
            None => {
                eprintln!("xtask: step-memory needs a STEP file");
                ExitCode::from(2)
            }
        },
        Some("step-corpus") => {
            let Some(dir) = args.get(1) else {
                eprintln!("xtask: step-corpus needs the corpus folder, e.g. cargo xtask step-corpus ../shared/step-corpus");
                return ExitCode::from(2);
            };
            match step_corpus::run(std::path::Path::new(dir), args.get(2).map(String::as_str)) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("xtask: step-corpus: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("generate") if args.get(1).map(String::as_str) == Some("elements") => {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            let count = match args.get(2).map(String::as_str) {
                None => 2,
                Some("--count") => match args.get(3).and_then(|c| c.parse::<u64>().ok()) {
                    Some(c) => c,
                    None => {
                        eprintln!("xtask: --count needs a whole number, e.g. --count 10");
                        return ExitCode::from(2);
                    }
                },
                Some(other) => {
                    eprintln!("xtask: unknown option {other:?} (generate elements [--count N])");
                    return ExitCode::from(2);
                }
            };
            match element_sets::run(&root, count) {
                Ok(n) => {
                    eprintln!("xtask: wrote {n} reference sets and index.json to docs/elements/");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("xtask: could not write docs/elements: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some("generate") if args.get(1).map(String::as_str) == Some("scan") => {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            let mut out = root.join("target/scan-benchmark");
            let mut sizes = vec![100_000, 1_000_000];
            let mut rest = args[2..].iter();
            while let Some(flag) = rest.next() {
                match (flag.as_str(), rest.next()) {
                    ("--out", Some(d)) => out = d.into(),
                    ("--points", Some(list)) => {
                        match list.split(',').map(str::parse::<usize>).collect() {
                            Ok(v) => sizes = v,
                            Err(_) => {
                                eprintln!("xtask: --points needs whole numbers, e.g. --points 100000,1000000");
                                return ExitCode::from(2);
                            }
                        }
                    }
                    (other, _) => {
                        eprintln!("xtask: unknown or incomplete option {other:?} (generate scan [--points N,M] [--out DIR])");
                        return ExitCode::from(2);
                    }
                }
            }
            match scan_bench::run(&out, &sizes) {
                Ok(()) => {
                    eprintln!("xtask: wrote the scan benchmark data to {}", out.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("xtask: could not write {}: {e}", out.display());
                    ExitCode::FAILURE
                }
            }
        }
        _ => {
            eprintln!("usage: cargo xtask <task>\n\ntasks:\n  ci                  fmt check, clippy -D warnings, tests, docs with warnings as errors\n  house               import cycles between modules, public types without #[non_exhaustive]\n  reproduce localize  the study of thesis §2.8 into docs/localize/\n  reproduce symmetric the paper's Table 1 and thesis §4.3.5 into docs/symmetric/\n  reproduce reliability  the calibration of the error bounds into docs/reliability/\n  reproduce envelope  thesis §4.3-4.5 (hybrid, minimax, satisfactory) into docs/envelope/\n  reproduce gdt       the drawing's own GD&T on two NIST parts into docs/gdt/\n  generate elements [--count N]  element-fit reference sets (seeds 0..N, default 2) into docs/elements/\n  generate scan [--points N,M] [--out DIR]  the data of docs/scan-benchmark/run.py (default 100000,1000000 into target/scan-benchmark)\n  step-corpus DIR [PART]  import every STEP file of DIR with an OCCT reading in DIR/reference and compare faces, areas, distances");
            ExitCode::from(2)
        }
    }
}
