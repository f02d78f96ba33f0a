//! The inspection report in a real browser: headless Chromium (Debian's `chromium`, which
//! `.ci/run` installs) loads pages written by `cas report` and `cas demo` from disk, and the
//! tests check what it drew against a construction whose answer is known: no console messages
//! or errors, no network request by the page (Chromium's net log and the page's resource
//! timing), the number of drawn points and faces, the legend's range, and the colour of a
//! known point at the screen position the documented view convention gives. Screenshots of the
//! preset views are written under the test's target directory. Where Chromium is missing the
//! tests say so on stderr and pass (set CAS_REQUIRE_BROWSER=1 to make that a failure, as
//! `.ci/run` does).

mod common;
use common::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Chromium binary: $CHROMIUM, or chromium / chromium-browser on the PATH.
fn chromium() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        let found = Command::new("sh")
            .arg("-c")
            .arg(format!("command -v {name}"))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
        if let Some(p) = found.filter(|p| !p.is_empty()) {
            return Some(PathBuf::from(p));
        }
    }
    None
}

fn browser_or_skip(test: &str) -> Option<PathBuf> {
    let b = chromium();
    if b.is_none() {
        assert!(
            std::env::var("CAS_REQUIRE_BROWSER").is_err(),
            "{test}: CAS_REQUIRE_BROWSER is set but no Chromium was found (apt-get install chromium)"
        );
        eprintln!(
            "SKIPPED {test}: no Chromium found (install Debian's chromium, or set CHROMIUM=/path)"
        );
    }
    b
}

const WINDOW: (u32, u32) = (1100, 1000);

/// What one headless load of a page gave.
struct Load {
    selftest: Value,
    console: Vec<String>,
    page_requests: Vec<String>,
}

/// The flags of one headless run. `webgl`: WebGL on the CPU (SwiftShader); `canvas`: no GPU at
/// all (`--disable-gpu`), where WebGL is unavailable and the page must fall back to its 2-D
/// canvas by itself.
fn flags(profile: &Path, renderer: &str) -> Vec<String> {
    let gpu: &[&str] = if renderer == "canvas" {
        &["--disable-gpu"]
    } else {
        &["--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
    };
    [
        "--headless",
        "--no-sandbox",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        "--force-device-scale-factor=1",
    ]
    .iter()
    .chain(gpu)
    .map(|s| s.to_string())
    .chain([
        format!("--user-data-dir={}", profile.display()),
        format!("--window-size={},{}", WINDOW.0, WINDOW.1),
    ])
    .collect()
}

fn url(page: &Path, view: &str) -> String {
    format!(
        "file://{}#view={view}",
        page.canonicalize().unwrap().display()
    )
}

fn load(browser: &Path, page: &Path, view: &str, renderer: &str) -> Load {
    let dir = page
        .parent()
        .unwrap()
        .join(format!("profile-{view}-{renderer}"));
    let netlog = page
        .parent()
        .unwrap()
        .join(format!("net-{view}-{renderer}.json"));
    let out = Command::new(browser)
        .args(flags(&dir, renderer))
        .arg("--enable-logging=stderr")
        .arg("--v=0")
        .arg(format!("--log-net-log={}", netlog.display()))
        .arg("--virtual-time-budget=5000")
        .arg("--dump-dom")
        .arg(url(page, view))
        .output()
        .expect("start chromium");
    assert!(out.status.success(), "chromium failed: {out:?}");
    let dom = String::from_utf8_lossy(&out.stdout);
    let start = dom
        .find("<pre id=\"selftest\"")
        .expect("the page has its self-report");
    let body = &dom[start..];
    let open = body.find('>').unwrap() + 1;
    let close = body.find("</pre>").unwrap();
    let text = body[open..close]
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let selftest: Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("self-report is not JSON ({e}): {text:?}"));
    let console = String::from_utf8_lossy(&out.stderr)
        .lines()
        .filter(|l| l.contains("CONSOLE"))
        .map(String::from)
        .collect();
    let log: Value = serde_json::from_str(&std::fs::read_to_string(&netlog).unwrap())
        .expect("the net log is JSON");
    let start_job = log["constants"]["logEventTypes"]["URL_REQUEST_START_JOB"].clone();
    let page_requests = log["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["type"] == start_job)
        .filter(|e| e["params"]["initiator"] != "not an origin")
        .filter_map(|e| e["params"]["url"].as_str().map(String::from))
        .collect();
    Load {
        selftest,
        console,
        page_requests,
    }
}

/// A screenshot of `page` at `view`, as (width, height, RGB rows).
fn screenshot(
    browser: &Path,
    page: &Path,
    view: &str,
    renderer: &str,
    png: &Path,
) -> (u32, u32, Vec<u8>) {
    let dir = page
        .parent()
        .unwrap()
        .join(format!("shot-profile-{view}-{renderer}"));
    let out = Command::new(browser)
        .args(flags(&dir, renderer))
        .arg(format!("--screenshot={}", png.display()))
        .arg(url(page, view))
        .output()
        .expect("start chromium");
    assert!(out.status.success(), "chromium failed: {out:?}");
    let decoder = png::Decoder::new(std::fs::File::open(png).expect("the screenshot"));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("a PNG frame");
    let channels = info.color_type.samples();
    let rgb: Vec<u8> = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, rgb)
}

/// The colour map of `machine::report`, written out again from its documentation.
fn expected_color(d: f64, limit: f64) -> [u8; 3] {
    let t = (d / limit).clamp(-1.0, 1.0);
    let end = if t < 0.0 {
        [33.0, 102.0, 172.0]
    } else {
        [178.0, 24.0, 43.0]
    };
    let white = [247.0, 247.0, 247.0];
    let mut c = [0u8; 3];
    for k in 0..3 {
        c[k] = (white[k] + (end[k] - white[k]) * t.abs()).round() as u8;
    }
    c
}

const TOP: &str = "top <&> \"q\"";
const SIDE: &str = "side & 'w' </script>";

/// A model of two trimmed planes whose ids need escaping: the top z = 0 over [0, 100] × [0, 60]
/// (outward +z) and the side x = 0 over y ∈ [0, 60], z ∈ [−20, 0] (outward −x).
fn model_json() -> String {
    serde_json::json!({
        "name": "escape <test> & \"model\"",
        "units": "mm",
        "faces": [
            {"id": TOP, "role": "finished", "tolerance": 0.05,
             "surface": {"type": "plane", "origin": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0], "x_axis": [1.0, 0.0, 0.0]},
             "trim": {"u": [0.0, 100.0], "v": [0.0, 60.0]}},
            {"id": SIDE, "role": "finished", "tolerance": 0.05,
             "surface": {"type": "plane", "origin": [0.0, 0.0, 0.0], "normal": [-1.0, 0.0, 0.0], "x_axis": [0.0, 1.0, 0.0]},
             "trim": {"u": [0.0, 60.0], "v": [0.0, 20.0]}}
        ]
    })
    .to_string()
}

/// Points with known deviations: on the top (x, y, d), d = deviation; on the side (−d, y, z).
fn points() -> Vec<([f64; 3], &'static str, f64)> {
    let mut p = Vec::new();
    for i in 0..9 {
        for j in 0..5 {
            let d = 0.004 * ((i * 5 + j) as f64 - 20.0) / 20.0
                + if i == 4 && j == 2 { 0.02 } else { 0.0 };
            p.push(([10.0 + 10.0 * i as f64, 10.0 + 10.0 * j as f64, d], TOP, d));
        }
    }
    for i in 0..5 {
        for j in 0..3 {
            let d = -0.01 + 0.001 * (i * 3 + j) as f64;
            p.push(([-d, 10.0 + 10.0 * i as f64, -5.0 - 5.0 * j as f64], SIDE, d));
        }
    }
    p
}

fn csv_field(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

/// Writes the model, points and identity pose, runs `cas report`, returns the page.
fn write_report(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let model = dir.join("model.json");
    std::fs::write(&model, model_json()).unwrap();
    let mut csv = String::from("x,y,z,face\n");
    for (x, face, _) in points() {
        csv += &format!("{:?},{:?},{:?},{}\n", x[0], x[1], x[2], csv_field(face));
    }
    let pts = dir.join("points.csv");
    std::fs::write(&pts, csv).unwrap();
    let pose = dir.join("pose.json");
    std::fs::write(
        &pose,
        r#"{"transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "algorithm": "sfsl", "iterations": 3, "status": "converged"}"#,
    )
    .unwrap();
    let page = dir.join("report.html");
    let out = cas(&[
        "report",
        "--model",
        model.to_str().unwrap(),
        "--points",
        pts.to_str().unwrap(),
        "--transform",
        pose.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    page
}

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn escaped_text_in_the_page_source() {
    let page = write_report(&out_dir("report-escape"));
    let html = std::fs::read_to_string(&page).unwrap();
    // The raw ids and model name never appear; their escaped forms do, in the table and summary.
    for raw in [TOP, SIDE, "escape <test> & \"model\""] {
        assert!(!html.contains(raw), "raw text {raw:?} in the page");
    }
    assert!(html.contains("top &lt;&amp;&gt; &quot;q&quot;"));
    assert!(html.contains("side &amp; &#39;w&#39; &lt;/script&gt;"));
    assert!(html.contains("escape &lt;test&gt; &amp; &quot;model&quot;"));
    // The data island: exactly one closing tag per script element (the page's two).
    assert_eq!(html.matches("</script>").count(), 2);
    assert!(
        !html.contains("http://") && !html.contains("https://") || {
            // The only addresses are SVG namespace declarations, which fetch nothing.
            html.matches("http").count() == html.matches("http://www.w3.org/2000/svg").count()
        }
    );
}

#[test]
fn the_report_in_headless_chromium() {
    let Some(browser) = browser_or_skip("the_report_in_headless_chromium") else {
        return;
    };
    let dir = out_dir("report-browser");
    let page = write_report(&dir);
    let pts = points();
    let (dmin, dmax) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.2), a.1.max(p.2))
    });
    for (view_name, renderer) in ["iso", "top", "front"]
        .iter()
        .flat_map(|v| [(*v, "webgl"), (*v, "canvas")])
    {
        // Every point drawn (the points behind the part shown too): the counts of the data.
        let hash = format!("{view_name}&hidden=show");
        let l = load(&browser, &page, &hash, renderer);
        let s = &l.selftest;
        let want = if renderer == "canvas" {
            "canvas2d"
        } else {
            "webgl"
        };
        assert_eq!(s["renderer"], want, "{view_name}: {s}");
        let view = &format!("{view_name} ({renderer})");
        assert!(
            l.console.is_empty(),
            "{view}: console output {:?}",
            l.console
        );
        assert_eq!(s["errors"], serde_json::json!([]), "{view}");
        assert!(
            l.page_requests.is_empty(),
            "{view}: requests {:?}",
            l.page_requests
        );
        assert_eq!(s["resources"], 0, "{view}");
        assert_eq!(s["view"], view_name);
        // The texts from the user's files read as written: title, data and table.
        assert_eq!(s["title"], "Inspection report: escape <test> & \"model\"");
        assert_eq!(s["data_faces"], serde_json::json!([TOP, SIDE]));
        assert_eq!(s["table_faces"], serde_json::json!([TOP, SIDE]));
        assert_eq!(s["points_drawn"], pts.len(), "{view}");
        assert_eq!(s["points_total"], pts.len(), "{view}");
        assert_eq!(s["faces_drawn"], 2, "{view}");
        // 2 faces of 32 × 32 cells, two triangles each; the front view sees the top edge-on and
        // still draws its (degenerate-looking) triangles.
        assert_eq!(s["triangles_drawn"], 2 * 32 * 32 * 2, "{view}");
        assert_eq!(s["legend_min"].as_f64().unwrap(), dmin, "{view}");
        assert_eq!(s["legend_max"].as_f64().unwrap(), dmax, "{view}");
        let png = dir.join(format!("view-{view_name}-{renderer}.png"));
        let (w, h, rgb) = screenshot(&browser, &page, &hash, renderer, &png);
        eprintln!("screenshot of the {view} view: {}", png.display());
        if view_name != "top" {
            continue;
        }
        // The point of largest deviation is nearest the viewer from the top, so drawn last.
        let (p, _, d) = pts.iter().max_by(|a, b| a.2.total_cmp(&b.2)).unwrap();
        // The documented fit: c the centre of the box of the face corners and the points, the
        // scale 0.9 min(W / 2a_r, H / 2a_u) with a_r, a_u their largest distances from c along
        // the view's right and up (here x and y: half the box).
        let mut lo = [0.0f64, 0.0, -20.0];
        let mut hi = [100.0f64, 60.0, 0.0];
        for (x, _, _) in &pts {
            for k in 0..3 {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        let c: Vec<f64> = (0..3).map(|k| (lo[k] + hi[k]) / 2.0).collect();
        let canvas = &s["canvas"];
        let (cw, ch) = (
            canvas["width"].as_f64().unwrap(),
            canvas["height"].as_f64().unwrap(),
        );
        let scale = 0.9 * (cw / (hi[0] - lo[0])).min(ch / (hi[1] - lo[1]));
        let sx = canvas["left"].as_f64().unwrap() + cw / 2.0 + scale * (p[0] - c[0]);
        let sy = canvas["top"].as_f64().unwrap() + ch / 2.0 - scale * (p[1] - c[1]);
        let (px, py) = (sx.floor() as u32, sy.floor() as u32);
        assert!(
            px < w && py < h,
            "the point at ({sx}, {sy}) is on the screenshot {w}×{h}"
        );
        let at = |x: u32, y: u32| {
            let i = 3 * (y * w + x) as usize;
            [rgb[i], rgb[i + 1], rgb[i + 2]]
        };
        let want = expected_color(*d, dmin.abs().max(dmax.abs()));
        let got = at(px, py);
        assert!(
            (0..3).all(|k| got[k].abs_diff(want[k]) <= 2),
            "{view}: pixel ({px}, {py}): {got:?}, the colour of deviation {d} is {want:?}"
        );
        // Hovering that point shows its face, deviation and index.
        let k = pts.iter().position(|q| q.2 == *d).unwrap();
        let hovered = load(&browser, &page, &format!("top&hover={k}"), renderer);
        let decimals = (3 - d.abs().log10().floor() as i32).max(0) as usize;
        assert_eq!(
            hovered.selftest["tooltip"],
            format!("face {TOP}\ndeviation {d:.decimals$} mm\npoint #{k}"),
            "{view}"
        );
        // And a pixel of the bare top face well away from every point is grey, not a point's.
        let fx = canvas["left"].as_f64().unwrap() + cw / 2.0 + scale * (95.0 - c[0]);
        let fy = canvas["top"].as_f64().unwrap() + ch / 2.0 - scale * (55.0 - c[1]);
        let g = at(fx as u32, fy as u32);
        assert!(
            g[0].abs_diff(g[1]) <= 10 && g[0] > 60 && g[0] < 240,
            "{view}: the face pixel is grey: {g:?}"
        );
    }
}

#[test]
fn the_demo_report_in_headless_chromium() {
    let Some(browser) = browser_or_skip("the_demo_report_in_headless_chromium") else {
        return;
    };
    let dir = out_dir("report-demo");
    let out = cas(&["demo", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let page = dir.join("report.html");
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    let l = load(&browser, &page, "iso", "webgl");
    assert!(l.console.is_empty(), "console output {:?}", l.console);
    assert!(l.page_requests.is_empty(), "requests {:?}", l.page_requests);
    // The blade's points on its far side are behind it from the isometric view: drawn and
    // hidden make every point, and all are drawn with #hidden=show.
    let count = |v: &Value, k: &str| v[k].as_u64().unwrap();
    let points = report["points"].as_u64().unwrap();
    assert_eq!(
        count(&l.selftest, "points_drawn") + count(&l.selftest, "points_hidden"),
        points
    );
    assert!(count(&l.selftest, "points_drawn") > points / 3);
    let all = load(&browser, &page, "iso&hidden=show", "webgl");
    assert_eq!(count(&all.selftest, "points_drawn"), points);
    let model: Value =
        serde_json::from_str(&String::from_utf8(cas(&["model", "turbine-blade"]).stdout).unwrap())
            .unwrap();
    assert_eq!(
        l.selftest["faces_drawn"].as_u64().unwrap() as usize,
        model["faces"].as_array().unwrap().len()
    );
    let png = dir.join("demo-report.png");
    screenshot(&browser, &page, "iso", "webgl", &png);
    eprintln!("screenshot of the demo's report: {}", png.display());
    // `UPDATE_SCREENSHOT=1` refreshes the README's picture from this run.
    if std::env::var("UPDATE_SCREENSHOT").is_ok() {
        let target = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/report/demo-report.png");
        std::fs::create_dir_all(target.parent().unwrap()).unwrap();
        std::fs::copy(&png, target).unwrap();
    }
}

/// 10⁵ points on the bracket: the page's size and the time headless Chromium takes to load and
/// draw it (whole process, and the page's own drawing time). A measurement, printed, never
/// asserted: `cargo test --release -p machine --test report_browser -- --ignored --nocapture`.
#[test]
#[ignore = "a measurement (10^5 points, about 10 s): run with --ignored --nocapture"]
fn large_report_size_and_render_time() {
    let Some(browser) = browser_or_skip("large_report_size_and_render_time") else {
        return;
    };
    let dir = out_dir("report-large");
    let model = surfaces::Model::catalog("bracket").unwrap();
    let truth = lie::SE3::identity();
    let m = localize::simulate::sample(
        &model,
        &truth,
        100_000,
        &mut lie::random::Rng::new(7),
        0.0,
        0.005,
    );
    let pts = dir.join("points.csv");
    std::fs::write(&pts, points_csv(&m)).unwrap();
    let pose = dir.join("pose.json");
    std::fs::write(
        &pose,
        r#"{"transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#,
    )
    .unwrap();
    let page = dir.join("report.html");
    let t = std::time::Instant::now();
    let out = cas(&[
        "report",
        "--model",
        "bracket",
        "--points",
        pts.to_str().unwrap(),
        "--transform",
        pose.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ]);
    let cas_s = t.elapsed().as_secs_f64();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::metadata(&page).unwrap().len();
    for renderer in ["webgl", "canvas"] {
        let t = std::time::Instant::now();
        let l = load(&browser, &page, "iso", renderer);
        let load_s = t.elapsed().as_secs_f64();
        assert!(l.console.is_empty(), "{:?}", l.console);
        eprintln!(
            "10^5 points: cas report {cas_s:.2} s, page {:.2} MB, chromium load + draw (whole process) {load_s:.2} s, the page's drawing ({}) {:.0} ms, {} of {} points drawn",
            bytes as f64 / 1e6,
            l.selftest["renderer"],
            l.selftest["render_ms"].as_f64().unwrap(),
            l.selftest["points_drawn"],
            l.selftest["points_total"]
        );
    }
}

/// Issue 29, item 6: a plate of two planes 10 apart (top z = 0, bottom z = −10 facing down, over
/// [0, 100] × [0, 60]) and a side y = 0 (facing −y, toward the isometric viewer): seen from the top, the bottom's points lie
/// 10 under the top face and are hidden (unless `#hidden=show`); every face's trim box is
/// outlined (4 sides of 32 pieces each); and the faces are shaded by the documented light fixed
/// to the camera, l ∝ −0.35 r + 0.5 u + 0.8 o, grey round(205 (0.3 + 0.7 |n·l|)), so that the
/// isometric view's top and side differ.
#[test]
fn hidden_points_edges_and_shading_in_headless_chromium() {
    let Some(browser) = browser_or_skip("hidden_points_edges_and_shading_in_headless_chromium")
    else {
        return;
    };
    let dir = out_dir("report-browser-hidden");
    let plane = |id: &str, n: [f64; 3], o: [f64; 3], x: [f64; 3], u: [f64; 2], v: [f64; 2]| serde_json::json!({"id": id, "surface": {"type": "plane", "origin": o, "normal": n, "x_axis": x}, "trim": {"u": u, "v": v}});
    let model = serde_json::json!({"name": "plates", "units": "mm", "faces": [
        plane("top", [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 60.0]),
        plane("bottom", [0.0, 0.0, -1.0], [0.0, 0.0, -10.0], [1.0, 0.0, 0.0], [0.0, 100.0], [-60.0, 0.0]),
        plane("side", [0.0, -1.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 100.0], [-10.0, 0.0]),
    ]});
    let mpath = dir.join("model.json");
    std::fs::write(&mpath, model.to_string()).unwrap();
    let mut csv = String::from("x,y,z,face\n");
    for i in 0..5 {
        for j in 0..4 {
            let (x, y) = (20.0 + 15.0 * i as f64, 12.0 + 12.0 * j as f64);
            csv += &format!("{x},{y},0.001,top\n");
        }
    }
    for i in 0..4 {
        for j in 0..3 {
            let (x, y) = (25.0 + 15.0 * i as f64, 15.0 + 12.0 * j as f64);
            csv += &format!("{x},{y},-10.001,bottom\n");
        }
    }
    let pts = dir.join("points.csv");
    std::fs::write(&pts, csv).unwrap();
    let pose = dir.join("pose.json");
    std::fs::write(
        &pose,
        r#"{"transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#,
    )
    .unwrap();
    let page = dir.join("report.html");
    let out = cas(&[
        "report",
        "--model",
        mpath.to_str().unwrap(),
        "--points",
        pts.to_str().unwrap(),
        "--transform",
        pose.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    for renderer in ["webgl", "canvas"] {
        let s = load(&browser, &page, "top", renderer).selftest;
        assert_eq!(s["errors"], serde_json::json!([]), "{renderer}");
        assert_eq!(s["hide_occluded"], true);
        assert_eq!(
            (s["points_drawn"].as_u64(), s["points_hidden"].as_u64()),
            (Some(20), Some(12)),
            "{renderer}: {s}"
        );
        assert_eq!(s["edges_drawn"], 3 * 4 * 32, "{renderer}");
        let all = load(&browser, &page, "top&hidden=show", renderer).selftest;
        assert_eq!(
            (all["points_drawn"].as_u64(), all["points_hidden"].as_u64()),
            (Some(32), Some(0)),
            "{renderer}"
        );
    }
    // The isometric view: the top's and the side's greys by the documented light. The box of
    // the drawn geometry is [0, 100] × [0, 60] × [−10.001, 0.001]; a pixel of each face away
    // from the points and edges.
    let s2 = 2f64.sqrt();
    let s6 = 6f64.sqrt();
    let r = [1.0 / s2, 1.0 / s2, 0.0];
    let u = [-1.0 / s6, 1.0 / s6, 2.0 / s6];
    let o = [
        r[1] * u[2] - r[2] * u[1],
        r[2] * u[0] - r[0] * u[2],
        r[0] * u[1] - r[1] * u[0],
    ];
    let mut l: Vec<f64> = (0..3)
        .map(|k| -0.35 * r[k] + 0.5 * u[k] + 0.8 * o[k])
        .collect();
    let ln = l.iter().map(|x| x * x).sum::<f64>().sqrt();
    l.iter_mut().for_each(|x| *x /= ln);
    let grey = |n: [f64; 3]| {
        (205.0 * (0.3 + 0.7 * (n[0] * l[0] + n[1] * l[1] + n[2] * l[2]).abs())).round()
    };
    let (g_top, g_side) = (grey([0.0, 0.0, 1.0]), grey([0.0, -1.0, 0.0]));
    assert!((g_top - g_side).abs() > 30.0, "{g_top} {g_side}");
    let (lo, hi) = ([0.0, 0.0, -10.001], [100.0, 60.0, 0.001]);
    let c: Vec<f64> = (0..3).map(|k| 0.5 * (lo[k] + hi[k])).collect();
    let corners: Vec<[f64; 3]> = (0..8)
        .map(|m| {
            [
                if m & 1 == 0 { lo[0] } else { hi[0] },
                if m & 2 == 0 { lo[1] } else { hi[1] },
                if m & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect();
    let along = |a: [f64; 3]| {
        corners
            .iter()
            .map(|p| ((p[0] - c[0]) * a[0] + (p[1] - c[1]) * a[1] + (p[2] - c[2]) * a[2]).abs())
            .fold(0.0, f64::max)
    };
    for renderer in ["webgl", "canvas"] {
        let s = load(&browser, &page, "iso", renderer).selftest;
        let canvas = &s["canvas"];
        let (cw, ch) = (
            canvas["width"].as_f64().unwrap(),
            canvas["height"].as_f64().unwrap(),
        );
        let scale = 0.9 * (cw / (2.0 * along(r))).min(ch / (2.0 * along(u)));
        let png = dir.join(format!("iso-{renderer}.png"));
        let (w, _, rgb) = screenshot(&browser, &page, "iso", renderer, &png);
        let at = |p: [f64; 3]| {
            let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            let x = canvas["left"].as_f64().unwrap()
                + cw / 2.0
                + scale * (d[0] * r[0] + d[1] * r[1] + d[2] * r[2]);
            let y = canvas["top"].as_f64().unwrap() + ch / 2.0
                - scale * (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]);
            let i = 3 * (y as u32 * w + x as u32) as usize;
            [rgb[i], rgb[i + 1], rgb[i + 2]]
        };
        // A pixel of the top at (90, 5, 0) and of the side at (50, 0, −5), away from the points
        // and the edges: each the grey of its normal (blue 8 higher).
        for (p, g, face) in [
            ([90.0, 5.0, 0.0], g_top, "top"),
            ([50.0, 0.0, -5.0], g_side, "side"),
        ] {
            let px = at(p);
            assert!(
                (px[0] as f64 - g).abs() <= 3.0 && (px[2] as f64 - g - 8.0).abs() <= 3.0,
                "{renderer}: the {face}'s pixel {px:?}, the light gives {g}"
            );
        }
        assert!(s["scale"].as_f64().unwrap() > 0.0);
    }
}
