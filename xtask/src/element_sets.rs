//! `cargo xtask generate elements [--count N]`: a sample of the null-space reference sets of
//! `tolerance::elements::reference` written to `docs/elements/` — one data file per (element,
//! method, seed) in the layout of NIST's `.ds` files (the count, then `x y z` per line, every
//! digit of the f64 kept, so `cas fit --points` reads them), and `index.json` listing each
//! file with its exact solution (the element, in the serde form of `tolerance::elements::Element`),
//! the Chebyshev half-width, whether the feature is partial, the scale of the tolerances and the
//! rounding sensitivity. Seeds 0..N; odd seeds are partial features. The tests check these
//! committed files through `cas fit` (machine/tests/cli_fit.rs) and thousands more in memory
//! (tolerance/tests/reference_elements.rs).

use std::fmt::Write as _;
use std::path::Path;
use tolerance::elements::reference::reference_set;
use tolerance::elements::{ElementKind, FitMethod};

/// Writes seeds `0..count` of every (element, method) that applies into `root/docs/elements`.
pub fn run(root: &Path, count: u64) -> std::io::Result<usize> {
    let dir = root.join("docs/elements");
    std::fs::create_dir_all(&dir)?;
    for entry in std::fs::read_dir(&dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "ds") {
            std::fs::remove_file(path)?;
        }
    }
    let mut index = Vec::new();
    for kind in ElementKind::ALL {
        for method in FitMethod::ALL {
            for seed in 0..count {
                let Some(set) = reference_set(kind, method, seed) else {
                    continue;
                };
                let name = format!("{}-{}-{seed}.ds", kind.as_str(), method.as_str());
                let mut text = format!("{}\n", set.points.len());
                for p in &set.points {
                    let _ = writeln!(text, "{:?} {:?} {:?}", p.x, p.y, p.z);
                }
                std::fs::write(dir.join(&name), text)?;
                index.push(serde_json::json!({
                    "file": name,
                    "element": kind.as_str(),
                    "method": method.as_str(),
                    "seed": seed,
                    "partial": set.partial,
                    "solution": set.element,
                    "zone_half_width": set.zone,
                    "scale": set.scale,
                    "sensitivity": set.sensitivity,
                    "points": set.points.len(),
                }));
            }
        }
    }
    let n = index.len();
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "generator": "cargo xtask generate elements",
        "count_per_element_and_method": count,
        "sets": index,
    }))
    .map_err(std::io::Error::other)?;
    std::fs::write(dir.join("index.json"), json + "\n")?;
    Ok(n)
}
