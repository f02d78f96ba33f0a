//! The bad inputs of the design review (issue "A house a reader can find their way in"): each
//! through `cas`, each exits 2 with a one-line message that names the option, the file and
//! line, or the field, and says what to do; none panics or hangs. (How long each took is
//! printed, never asserted: `cargo test -p machine --test cli_bad_input -- --nocapture`.)

mod common;

use common::{cas, temp};
use std::time::Instant;

/// Runs `cas` and requires exit 2 and one line on stderr holding every `needle`.
fn refused(args: &[&str], needles: &[&str]) {
    let t = Instant::now();
    let out = cas(args);
    let elapsed = t.elapsed();
    let err = String::from_utf8_lossy(&out.stderr);
    eprintln!("{:>8.1} ms  {args:?}", elapsed.as_secs_f64() * 1e3);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: one line: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{args:?}: {n:?} missing from: {err}");
    }
    // No number is printed with its hundreds of digits, no Rust structure leaks.
    assert!(
        !err.contains("00000000000000000000") && !err.contains("Some("),
        "{args:?}: {err}"
    );
}

fn identity_pose() -> String {
    temp(
        "pose.json",
        r#"{"transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#,
    )
    .to_string_lossy()
    .into_owned()
}

#[test]
fn toolpath_options_out_of_range_name_the_option() {
    let pose = identity_pose();
    let cl = temp("part.csv", "x,y,z\n1,2,3\n");
    let nc = temp("part.nc", "G21 G90\nG1 X1 Y2 Z3 F100\n");
    let out = temp("out.nc", "");
    for input in [&cl, &nc] {
        let i = input.to_str().unwrap();
        let o = out.to_str().unwrap();
        refused(
            &[
                "toolpath",
                "--transform",
                &pose,
                "--in",
                i,
                "--out",
                o,
                "--decimals",
                "65536",
            ],
            &["--decimals 65536", "at most 12 decimals"],
        );
        refused(
            &[
                "toolpath",
                "--transform",
                &pose,
                "--in",
                i,
                "--out",
                o,
                "--chord-tol",
                "0",
            ],
            &["--chord-tol 0", "positive"],
        );
    }
}

#[test]
fn an_arc_that_needs_too_many_chords_is_refused_with_the_tolerance_that_works() {
    let pose = temp(
        "pose.json",
        // A quarter turn about x: the XY arc's plane does not map to itself, so it is
        // linearized.
        r#"{"transform": [[1,0,0,0],[0,0,-1,0],[0,1,0,0],[0,0,0,1]]}"#,
    );
    let nc = temp(
        "arc.nc",
        "G21 G90 G17\nG0 X10 Y0 Z0\nG2 X-10 Y0 I-10 J0 F100\n",
    );
    let out = temp("out.nc", "");
    refused(
        &[
            "toolpath",
            "--transform",
            pose.to_str().unwrap(),
            "--in",
            nc.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--chord-tol",
            "1e-12",
        ],
        &[
            "arc.nc",
            "line 3",
            "more than 1000000 chords",
            "--chord-tol",
        ],
    );
}

#[test]
fn conflicting_g_code_words_in_one_block_name_the_line() {
    let pose = identity_pose();
    let out = temp("out.nc", "");
    for block in [
        "G1 X1 X2 Y0 Z0 F100",
        "G0 G1 X1 Y0 Z0",
        "G17 G2 G3 X0 Y0 I1 J0",
        "G20 G21",
        "G90 G91",
        "G17 G18",
    ] {
        let nc = temp("part.nc", &format!("G21 G90\n{block}\n"));
        refused(
            &[
                "toolpath",
                "--transform",
                &pose,
                "--in",
                nc.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            &["part.nc", "line 2", "in one block", "keep one of them"],
        );
    }
}

#[test]
fn a_zero_tool_axis_in_cl_data_is_refused() {
    let pose = identity_pose();
    let cl = temp("part.csv", "x,y,z,i,j,k\n1,2,3,0,0,1\n4,5,6,0,0,0\n");
    let out = temp("out.csv", "");
    refused(
        &[
            "toolpath",
            "--transform",
            &pose,
            "--in",
            cl.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &["part.csv", "line 3", "tool axis", "zero"],
    );
}

#[test]
fn model_sizes_beyond_the_supported_range_are_refused_where_they_are_read() {
    let points = temp("p.csv", "x,y,z,face\n1,2,3,s\n4,5,6,s\n7,8,9,s\n");
    let p = points.to_str().unwrap();
    let huge = temp(
        "huge.json",
        r#"{"faces": [{"id": "s", "surface": {"type": "sphere", "center": [0,0,0], "radius": 1e200}}]}"#,
    );
    refused(
        &["localize", "--model", huge.to_str().unwrap(), "--points", p],
        &[
            "huge.json",
            "face 's'",
            "surface.radius",
            "outside the supported sizes",
        ],
    );
    let far = temp(
        "far.json",
        r#"{"faces": [{"id": "s", "surface": {"type": "plane", "origin": [1e300,0,0], "normal": [0,0,1]}}]}"#,
    );
    refused(
        &["localize", "--model", far.to_str().unwrap(), "--points", p],
        &["far.json", "surface.origin", "beyond the supported"],
    );
    // A B-spline surface with a denormal knot span: refused at load, so probe-plan does not
    // print a header and no points.
    let denormal = temp(
        "denormal.json",
        r#"{"faces": [{"id": "s", "surface": {"type": "nurbs", "degree_u": 1, "degree_v": 1,
            "knots_u": [0, 0, 5e-324, 1, 1], "knots_v": [0, 0, 1, 1],
            "control_points": [[[0,0,0],[0,1,0]], [[0.5,0,0],[0.5,1,0]], [[1,0,0],[1,1,0]]]}}]}"#,
    );
    refused(
        &[
            "probe-plan",
            "--model",
            denormal.to_str().unwrap(),
            "--face",
            "s",
            "--grid",
            "2x2",
        ],
        &["denormal.json", "face 's'", "knots 1 and 2 differ by"],
    );
    // STEP coordinates of 1e308.
    let step = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../surfaces/tests/step/block-bore.step"),
    )
    .unwrap();
    // The point of the first vertex, moved out to 1e308.
    let v = step.find("VERTEX_POINT('',#").unwrap() + "VERTEX_POINT('',#".len();
    let n: String = step[v..]
        .chars()
        .take_while(|c| c.is_ascii_digit())
        .collect();
    let def = step
        .find(&format!("\n#{n} = CARTESIAN_POINT("))
        .or_else(|| step.find(&format!("\n#{n}=CARTESIAN_POINT(")))
        .unwrap();
    let i = def + step[def..].find(",(").unwrap() + 2;
    let j = i + step[i..].find(',').unwrap();
    let bad = format!("{}1.E308{}", &step[..i], &step[j..]);
    let f = temp("far.step", &bad);
    refused(
        &["model", "info", f.to_str().unwrap()],
        &["far.step", "CARTESIAN_POINT", "beyond the supported"],
    );
}

#[test]
fn a_gdt_specification_without_controls_or_with_inverted_sizes_is_refused() {
    let spec_of = |text: &str| temp("spec.json", text).to_string_lossy().into_owned();
    let points = temp(
        "p.csv",
        "x,y,z,face\n10,10,0,base-bottom\n20,30,0,base-bottom\n50,40,0,base-bottom\n80,20,0,base-bottom\n",
    );
    let p = points.to_str().unwrap();
    for text in ["{}", "[]", r#"{"datums": {}, "controls": []}"#] {
        let s = spec_of(text);
        let out = cas(&["gdt", "--model", "bracket", "--points", p, "--spec", &s]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
    let s = spec_of(
        r#"{"datums": {"A": {"faces": ["base-bottom"]}},
            "controls": [{"id": "pos", "characteristic": "position", "faces": ["bore"],
                          "tolerance": 0.1, "modifier": "mmc", "datums": ["A"],
                          "size": {"nominal": -8, "plus": 0.1, "minus": 0}}]}"#,
    );
    let pts = temp(
        "p2.csv",
        "x,y,z,face\n10,10,0,base-bottom\n20,30,0,base-bottom\n50,40,0,base-bottom\n80,20,0,base-bottom\n70,30,5,bore\n65,35,5,bore\n60,30,5,bore\n65,25,5,bore\n",
    );
    refused(
        &[
            "gdt",
            "--model",
            "bracket",
            "--points",
            pts.to_str().unwrap(),
            "--spec",
            &s,
        ],
        &["control pos", "are not limits of a diameter"],
    );
}

#[test]
fn options_out_of_range_are_blamed_on_the_option_not_a_file() {
    let points = temp(
        "p.csv",
        "x,y,z,face\n1,2,3,base-top\n4,5,6,base-top\n7,8,9,base-top\n",
    );
    let p = points.to_str().unwrap();
    refused(
        &[
            "localize", "--model", "bracket", "--points", p, "--trim", "0",
        ],
        &["--trim 0", "(0, 1]"],
    );
    refused(
        &[
            "localize",
            "--model",
            "bracket",
            "--points",
            p,
            "--tolerance=-1",
        ],
        &["--tolerance -1"],
    );
    refused(
        &[
            "localize",
            "--model",
            "bracket",
            "--points",
            p,
            "--max-distance",
            "-2",
        ],
        &["--max-distance -2"],
    );
    refused(
        &[
            "probe-plan",
            "--model",
            "bracket",
            "--face",
            "base-top",
            "--grid",
            "2x2",
            "--clearance",
            "1e308",
        ],
        &["--clearance 1.00000e308", "at most"],
    );
    refused(
        &[
            "demo",
            "--noise",
            "1e308",
            "--out",
            temp("d", "").to_str().unwrap(),
        ],
        &["--noise 1.00000e308", "between 0 and 1"],
    );
    refused(
        &[
            "probe-plan",
            "--model",
            "bracket",
            "--face",
            "nope",
            "--grid",
            "2x2",
        ],
        &["no face 'nope'", "base-top", "bore"],
    );
}

#[test]
fn a_point_weight_beyond_the_range_names_the_file_and_line() {
    let points = temp(
        "w.csv",
        "x,y,z,face,weight\n1,2,3,base-top,1\n4,5,6,base-top,1e308\n7,8,9,base-top,1\n",
    );
    refused(
        &[
            "localize",
            "--model",
            "bracket",
            "--points",
            points.to_str().unwrap(),
        ],
        &["w.csv:3", "weight", "at most"],
    );
}

/// Issue 24: weights spanning more than 1e12 used to give a wrong pose marked degenerate on
/// noise-free data; they are refused with the two lines named.
#[test]
fn weights_beyond_the_conditioning_limit_are_refused_with_both_lines() {
    let points = temp(
        "wr.csv",
        "x,y,z,face,weight\n1,2,3,base-top,1e3\n4,5,6,base-top,1e-13\n7,8,9,base-top,1\n",
    );
    refused(
        &[
            "localize",
            "--model",
            "bracket",
            "--points",
            points.to_str().unwrap(),
        ],
        &["wr.csv:3", "line 2", "lighter", "rescale"],
    );
}

#[test]
fn a_model_json_with_a_byte_order_mark_is_read_and_write_failures_exit_2() {
    let json = String::from_utf8(cas(&["model", "bracket"]).stdout).unwrap();
    let bom = temp("bom.json", &format!("\u{feff}{json}"));
    let out = cas(&[
        "probe-plan",
        "--model",
        bom.to_str().unwrap(),
        "--face",
        "base-top",
        "--grid",
        "2x2",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let step = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../surfaces/tests/step/block-bore.step");
    refused(
        &[
            "model",
            "import",
            step.to_str().unwrap(),
            "--out",
            "/nonexistent-dir/x.json",
        ],
        &["/nonexistent-dir/x.json", "cannot write"],
    );
}

#[test]
fn a_step_surface_that_is_not_a_surface_is_called_corrupt_not_unsupported() {
    let step = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../surfaces/tests/step/block-bore.step"),
    )
    .unwrap();
    // The first ADVANCED_FACE refers to itself as its surface.
    let i = step.find("ADVANCED_FACE(").unwrap();
    let line_start = step[..i].rfind('\n').map_or(0, |k| k + 1);
    let n: String = step[line_start + 1..]
        .chars()
        .take_while(|c| c.is_ascii_digit())
        .collect();
    let end = i + step[i..].find(';').unwrap();
    let face = &step[i..end];
    // ADVANCED_FACE('name',(bounds),#surface,.T.)
    let k = face.rfind(",#").unwrap();
    let comma = k + 2 + face[k + 2..].find(',').unwrap();
    let rewritten = format!("{}#{n}{}", &face[..k + 1], &face[comma..]);
    let bad = step.replacen(face, &rewritten, 1);
    let f = temp("self.step", &bad);
    refused(
        &["model", "info", f.to_str().unwrap()],
        &[
            "self.step",
            "must be a surface entity, not a ADVANCED_FACE",
            "corrupt",
        ],
    );
}

/// Labels are never dropped in silence: a labelled CSV read with `--format xyz` is refused (its
/// points would be homed to whatever face is nearest), and `cas fit` of rows of several faces
/// without `--face` names them.
#[test]
fn labels_are_not_dropped() {
    let labelled = temp("l.csv", "x,y,z,face\n1,2,3,plane1\n4,5,6,plane1\n");
    let out = cas(&[
        "deviations",
        "--model",
        "workpiece-a",
        "--points",
        labelled.to_str().unwrap(),
        "--format",
        "xyz",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("leave out --format xyz") && err.contains("l.csv:1"),
        "{err}"
    );
    let mixed = temp(
        "m.csv",
        "x,y,z,face\n0,0,0,a\n1,0,0,a\n0,1,0,a\n0,0,5,b\n1,0,5,b\n",
    );
    let out = cas(&[
        "fit",
        "--element",
        "plane",
        "--points",
        mixed.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("names 2 faces (a, b)") && err.contains("--face"),
        "{err}"
    );
    let out = cas(&[
        "fit",
        "--element",
        "plane",
        "--points",
        mixed.to_str().unwrap(),
        "--face",
        "a",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Argument mistakes name what is wrong: the missing arguments, and clap's "did you mean".
#[test]
fn argument_errors_name_the_arguments() {
    let out = cas(&["localize", "--model", "block-bore"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--points"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    let out = cas(&["localize", "--modle", "block-bore"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("'--modle'") && err.contains("'--model'"),
        "{err}"
    );
}

/// A reader that stops reading (`cas … | head`) ends the run quietly: status 0, nothing on
/// stderr (it was "cannot write: Broken pipe", status 1).
#[test]
fn a_closed_pipe_ends_the_run_quietly() {
    let mut rows = String::new();
    for i in 0..5000 {
        rows += &format!(
            "{} {} 15\n",
            1.0 + (i % 70) as f64,
            1.0 + (i / 70) as f64 * 0.5
        );
    }
    let pts = temp("many.xyz", &rows);
    let model = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../surfaces/tests/step/block-bore.step");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cas"))
        .args([
            "deviations",
            "--model",
            model.to_str().unwrap(),
            "--points",
            pts.to_str().unwrap(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Inputs of the wrong kind are named for what they are: a mesh given as the model, a CSV
/// separated by semicolons or tabs, `cas gdt` on a STEP model without a specification.
#[test]
fn wrong_kinds_of_input_say_what_to_give() {
    let stl = temp("part.stl", "solid part\nendsolid part\n");
    let pts = temp("pts.csv", "x,y,z,face\n1,2,3,f1\n");
    let out = cas(&[
        "localize",
        "--model",
        stl.to_str().unwrap(),
        "--points",
        pts.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("mesh") && err.contains("STEP"), "{err}");
    let step = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../surfaces/tests/step/block-bore.step");
    let step = step.to_str().unwrap();
    for (text, name) in [
        ("x;y;z\n1;2;3\n", "semicolons"),
        ("x\ty\tz\n1\t2\t3\n", "tabs"),
    ] {
        let p = temp("sep.csv", text);
        let out = cas(&["localize", "--model", step, "--points", p.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("commas") && err.contains(name), "{err}");
    }
    let out = cas(&["gdt", "--model", step, "--points", pts.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--spec") && !err.contains("invalid JSON"),
        "{err}"
    );
}

#[test]
fn a_points_file_too_large_for_the_memory_is_refused_before_it_is_read() {
    // Issue 29, item 3: a 5 GB CSV was read whole until the kernel killed the process. A sparse
    // file of 1 TB whose first 64 KiB are ordinary x,y,z,face lines: about 1.6·10¹⁰ points,
    // far beyond any machine's memory; refused from its size and head alone.
    let dir = temp("huge.csv", "");
    let head: String = std::iter::once("x,y,z,face\n".to_string())
        .chain((0..2000).map(|i| format!("{}.125,{}.5,{}.25,base-top\n", i, i + 1, i + 2)))
        .collect();
    {
        use std::io::Write as _;
        let mut f = std::fs::File::create(&dir).unwrap();
        f.write_all(head.as_bytes()).unwrap();
        f.set_len(1 << 40).unwrap();
    }
    let p = dir.to_str().unwrap();
    for cmd in [
        vec!["localize", "--model", "bracket", "--points", p],
        vec!["deviations", "--model", "bracket", "--points", p],
        vec!["fit", "--element", "plane", "--points", p],
    ] {
        let out = cas(&cmd);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{cmd:?}: {err}");
        assert!(
            err.contains("huge.csv") && err.contains("of memory") && err.contains("available"),
            "{err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
    let _ = std::fs::remove_file(&dir);
    // A file that is no text of lines at all (one "line" of 5 GB).
    let blob = temp("blob.xyz", "");
    std::fs::File::create(&blob)
        .unwrap()
        .set_len(5 << 30)
        .unwrap();
    let out = cas(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        blob.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("line breaks"), "{err}");
    let _ = std::fs::remove_file(&blob);
    // A small file against a small limit (CAS_MEMORY_LIMIT, bytes): the same refusal, naming
    // the thinning that would fit.
    let small = temp("small.csv", &head);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cas"))
        .args([
            "localize",
            "--model",
            "bracket",
            "--points",
            small.to_str().unwrap(),
        ])
        .env("CAS_MEMORY_LIMIT", "100000")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("every") && err.contains("th point"), "{err}");
}
