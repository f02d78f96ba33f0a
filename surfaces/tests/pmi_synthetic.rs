//! The PMI reader on a file whose PMI is known by construction: OCCT's 20 × 10 × 30 box
//! (`tests/step/one-box.step`) with AP242 PMI instances written here (datums from features
//! and from a target point, a datum system with an MMB reference, simple and complex
//! tolerances with a zone form and a modifier, a line element and an interior axis given as
//! construction curves, a location dimension with ± limits, a tolerance of no
//! characteristic, one whose aspect names nothing); then the same block mutated at random:
//! the reader never panics, and what it reads is finite and names faces of the model.

use surfaces::step::{import, parse, ImportOptions};

const PMI: &str = "
#1001 = DATUM_FEATURE('A feature','',#4,.T.);
#1002 = DATUM('',$,#4,.F.,'A');
#1003 = SHAPE_ASPECT_RELATIONSHIP('',$,#1001,#1002);
#1004 = GEOMETRIC_ITEM_SPECIFIC_USAGE('','',#1001,#10,#17);
#1005 = DATUM_FEATURE('B feature','',#4,.T.);
#1006 = DATUM('',$,#4,.F.,'B');
#1007 = SHAPE_ASPECT_RELATIONSHIP('',$,#1005,#1006);
#1008 = GEOMETRIC_ITEM_SPECIFIC_USAGE('','',#1005,#10,#137);
#1010 = DATUM_REFERENCE_COMPARTMENT('',$,#4,.F.,#1002,$);
#1011 = DATUM_REFERENCE_COMPARTMENT('',$,#4,.F.,#1006,(SIMPLE_DATUM_REFERENCE_MODIFIER(.MAXIMUM_MATERIAL_REQUIREMENT.)));
#1012 = DATUM_SYSTEM('DS',$,#4,.F.,(#1010,#1011));
#1020 = SHAPE_ASPECT('top','',#4,.T.);
#1021 = GEOMETRIC_ITEM_SPECIFIC_USAGE('','',#1020,#10,#237);
#1022 = LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(0.05),#346);
#1023 = FLATNESS_TOLERANCE('Flat','',#1022,#1020);
#1024 = ( GEOMETRIC_TOLERANCE('Perp','',#1025,#1020) GEOMETRIC_TOLERANCE_WITH_DATUM_REFERENCE((#1012)) GEOMETRIC_TOLERANCE_WITH_MODIFIERS((.MAXIMUM_MATERIAL_REQUIREMENT.)) PERPENDICULARITY_TOLERANCE() );
#1025 = LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(0.1),#346);
#1026 = TOLERANCE_ZONE_FORM('cylindrical or circular');
#1027 = TOLERANCE_ZONE('',$,#4,.F.,(#1024),#1026);
#1030 = DIMENSIONAL_LOCATION('linear distance',$,#1001,#1005);
#1031 = DIMENSIONAL_CHARACTERISTIC_REPRESENTATION(#1030,#1032);
#1032 = SHAPE_DIMENSION_REPRESENTATION('',(#1033),#345);
#1033 = ( LENGTH_MEASURE_WITH_UNIT() MEASURE_REPRESENTATION_ITEM() MEASURE_WITH_UNIT(LENGTH_MEASURE(10.),#346) REPRESENTATION_ITEM('nominal value') );
#1034 = PLUS_MINUS_TOLERANCE(#1035,#1030);
#1035 = TOLERANCE_VALUE(#1036,#1037);
#1036 = LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(-0.1),#346);
#1037 = LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(0.2),#346);
#1040 = GEOMETRIC_TOLERANCE('Kindless','',#1022,#1020);
#1041 = SHAPE_ASPECT('empty','',#4,.T.);
#1042 = SURFACE_PROFILE_TOLERANCE('Prof','',#1022,#1041);
#1050 = PLACED_DATUM_TARGET_FEATURE('T1','point',#4,.T.,'1');
#1051 = DATUM('',$,#4,.F.,'C');
#1052 = SHAPE_ASPECT_RELATIONSHIP('',$,#1050,#1051);
#1053 = SHAPE_ASPECT('target point','',#4,.T.);
#1054 = FEATURE_FOR_DATUM_TARGET_RELATIONSHIP('',$,#1053,#1050);
#1055 = GEOMETRIC_ITEM_SPECIFIC_USAGE('','',#1053,#10,#1056);
#1056 = CARTESIAN_POINT('t',(-20.,55.,20.));
#1060 = SHAPE_ASPECT('line element','',#4,.T.);
#1061 = GEOMETRIC_ITEM_SPECIFIC_USAGE('','',#1060,#10,#1062);
#1062 = TRIMMED_CURVE('',#1063,(#1066),(#1067),.T.,.CARTESIAN.);
#1063 = LINE('',#1064,#1065);
#1064 = CARTESIAN_POINT('',(-15.,52.,5.));
#1065 = VECTOR('',#1068,1.);
#1066 = CARTESIAN_POINT('',(-15.,52.,5.));
#1067 = CARTESIAN_POINT('',(-5.,52.,5.));
#1068 = DIRECTION('',(1.,0.,0.));
#1069 = STRAIGHTNESS_TOLERANCE('Straight','',#1025,#1060);
#1070 = SHAPE_ASPECT('axis','',#4,.T.);
#1071 = GEOMETRIC_ITEM_SPECIFIC_USAGE('','',#1070,#10,#1072);
#1072 = TRIMMED_CURVE('',#1073,(PARAMETER_VALUE(0.)),(PARAMETER_VALUE(30.)),.T.,.PARAMETER.);
#1073 = LINE('',#1074,#1075);
#1074 = CARTESIAN_POINT('',(-10.,55.,5.));
#1075 = VECTOR('',#1076,1.);
#1076 = DIRECTION('',(0.,0.,1.));
#1077 = ( GEOMETRIC_TOLERANCE('AxisPos','',#1025,#1070) GEOMETRIC_TOLERANCE_WITH_DATUM_REFERENCE((#1012)) POSITION_TOLERANCE() );
";

fn with_pmi(block: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/step/one-box.step");
    let text = std::fs::read_to_string(path).unwrap();
    let k = text.rfind("ENDSEC;").unwrap();
    format!("{}{block}\n{}", &text[..k], &text[k..])
}

#[test]
fn the_pmi_written_is_the_pmi_read() {
    let text = with_pmi(PMI);
    let imp = import(&parse(&text).unwrap(), "box", &ImportOptions::default()).unwrap();
    let p = &imp.pmi;
    let datums: Vec<(&str, Vec<&str>, usize)> = p
        .datums
        .iter()
        .map(|d| {
            (
                d.label.as_str(),
                d.faces.iter().map(String::as_str).collect(),
                d.targets,
            )
        })
        .collect();
    // C: the target point (-20, 55, 20) lies on the face x = -20.
    assert_eq!(
        datums,
        [
            ("A", vec!["f17"], 0),
            ("B", vec!["f137"], 0),
            ("C", vec!["f284"], 1)
        ]
    );
    let t = |id: &str| p.tolerances.iter().find(|t| t.id == id).unwrap();
    let flat = t("Flat");
    assert_eq!(
        (flat.characteristic, flat.value, flat.zone.as_str()),
        ("flatness", 0.05, "width")
    );
    assert_eq!(flat.faces, ["f237"]);
    let perp = t("Perp");
    assert_eq!(perp.characteristic, "perpendicularity");
    assert_eq!((perp.value, perp.zone.as_str()), (0.1, "diameter"));
    assert_eq!(perp.modifiers, ["mmc"]);
    assert_eq!(perp.datums, ["A", "B(M)"]);
    // The line element on the face z = 5 names it; the axis inside the box names none.
    assert_eq!(t("Straight").faces, ["f331"]);
    assert!(t("AxisPos").faces.is_empty());
    let d = &p.dimensions[0];
    assert_eq!(
        (d.kind.as_str(), d.nominal, d.plus, d.minus, d.unit),
        ("linear_distance", Some(10.0), Some(0.2), Some(0.1), "mm")
    );
    assert_eq!(d.faces, ["f137", "f17"]);
    let mut unmapped: Vec<u64> = p.unmapped.iter().map(|u| u.instance).collect();
    unmapped.sort_unstable();
    // 1040: no characteristic; 1042: its aspect names nothing; 1077: an axis on no face.
    assert_eq!(unmapped, [1040, 1042, 1077], "{:?}", p.unmapped);
    assert!(p
        .unmapped
        .iter()
        .any(|u| u.instance == 1040 && u.reason.contains("no characteristic")));
    assert!(p
        .unmapped
        .iter()
        .any(|u| u.instance == 1077 && u.reason.contains("construction geometry (TRIMMED_CURVE)")));
}

#[test]
fn invalid_pmi_is_named_by_its_instance() {
    let read = |block: &str| {
        let text = with_pmi(block);
        import(&parse(&text).unwrap(), "box", &ImportOptions::default())
            .unwrap()
            .pmi
    };
    assert!(read(PMI).invalid.is_empty());
    // A usage naming a face the file does not have.
    let p = read(&PMI.replace(
        "#1021 = GEOMETRIC_ITEM_SPECIFIC_USAGE('','',#1020,#10,#237);",
        "#1021 = GEOMETRIC_ITEM_SPECIFIC_USAGE('','',#1020,#10,#9237);",
    ));
    assert_eq!(p.invalid.len(), 1, "{:?}", p.invalid);
    assert_eq!(p.invalid[0].instance, 1021);
    assert!(p.invalid[0]
        .reason
        .contains("#9237, which the file does not define"));
    // Datum feature A related to itself through a second aspect: a cycle.
    let p = read(&format!(
        "{PMI}\n#1090 = SHAPE_ASPECT_RELATIONSHIP('',$,#1020,#1001);\n#1091 = SHAPE_ASPECT_RELATIONSHIP('',$,#1001,#1020);"
    ));
    assert_eq!(p.invalid.len(), 1, "{:?}", p.invalid);
    assert!(
        p.invalid[0].reason.contains("contain themselves"),
        "{:?}",
        p.invalid
    );
    // A modifier AP242 does not have.
    let p = read(&PMI.replace(
        ".MAXIMUM_MATERIAL_REQUIREMENT.)) PERPENDICULARITY",
        ".MAXIMAL_MATERIAL.)) PERPENDICULARITY",
    ));
    assert_eq!(p.invalid.len(), 1, "{:?}", p.invalid);
    assert_eq!(p.invalid[0].instance, 1024);
    assert!(p.invalid[0].reason.contains(".MAXIMAL_MATERIAL."));
}

/// A small generator (SplitMix64).
struct Mix(u64);
impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// The block with one random change: a reference renumbered (to another PMI instance, a B-rep
/// instance or nothing), a number changed, a parameter or line dropped, an entity renamed.
fn mutate(block: &str, rng: &mut Mix) -> String {
    let mut lines: Vec<String> = block.lines().map(str::to_string).collect();
    let k = rng.below(lines.len());
    let names = [
        "DATUM",
        "DATUM_SYSTEM",
        "SHAPE_ASPECT",
        "POSITION_TOLERANCE",
        "TRIMMED_CURVE",
        "GEOMETRIC_TOLERANCE",
        "DIMENSIONAL_SIZE",
        "TOLERANCE_VALUE",
        "CARTESIAN_POINT",
    ];
    let line = lines[k].clone();
    lines[k] = match rng.below(6) {
        0 => {
            // A reference to something else.
            let refs: Vec<usize> = line.match_indices('#').map(|(i, _)| i).skip(1).collect();
            match refs.get(rng.below(refs.len())) {
                Some(&i) => {
                    let end = line[i + 1..]
                        .find(|c: char| !c.is_ascii_digit())
                        .map_or(line.len(), |e| i + 1 + e);
                    let to = [
                        1001,
                        1012,
                        1020,
                        1024,
                        1062,
                        17,
                        10,
                        4,
                        346,
                        99999,
                        1000 + rng.below(80),
                    ][rng.below(11)];
                    format!("{}#{to}{}", &line[..i], &line[end..])
                }
                None => line,
            }
        }
        1 => line.replacen("0.", &format!("{}.", rng.below(1000) as i64 - 500), 1),
        2 => String::new(),
        3 => match line.find(',') {
            Some(i) => format!(
                "{}{}",
                &line[..i],
                &line[line[i + 1..].find(',').map_or(line.len(), |e| i + 1 + e)..]
            ),
            None => line,
        },
        4 => {
            let from = names[rng.below(names.len())];
            line.replacen(from, names[rng.below(names.len())], 1)
        }
        _ => line.replacen("(#", "((#", 1),
    };
    lines.join("\n")
}

#[test]
fn mutated_pmi_never_panics_and_reads_finite_values_on_model_faces() {
    let iterations: usize = std::env::var("FUZZ_ITERATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let mut rng = Mix(2026);
    let mut read = 0;
    for _ in 0..iterations {
        let mut block = PMI.to_string();
        for _ in 0..1 + rng.below(3) {
            block = mutate(&block, &mut rng);
        }
        let text = with_pmi(&block);
        let Ok(x) = parse(&text) else { continue };
        let Ok(imp) = import(&x, "box", &ImportOptions::default()) else {
            continue;
        };
        read += 1;
        let ids: Vec<&str> = imp.model.faces().iter().map(|f| f.id()).collect();
        let p = &imp.pmi;
        for t in &p.tolerances {
            assert!(t.value.is_finite() && t.value >= 0.0, "{block}");
            assert!(t.faces.iter().all(|f| ids.contains(&f.as_str())), "{block}");
        }
        for d in &p.dimensions {
            for v in [d.nominal, d.plus, d.minus].into_iter().flatten() {
                assert!(v.is_finite(), "{block}");
            }
            assert!(d.faces.iter().all(|f| ids.contains(&f.as_str())), "{block}");
        }
        for d in &p.datums {
            assert!(d.faces.iter().all(|f| ids.contains(&f.as_str())), "{block}");
        }
    }
    assert!(
        read > iterations / 2,
        "only {read} of {iterations} mutated files read"
    );
}
