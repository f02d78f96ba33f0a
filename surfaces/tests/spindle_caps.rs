//! Caps of a spindle torus (R = 1, r = 2: its outer part, the apple, and its inner part, the
//! lemon, meet in cusps on the axis at z = ±√3) bounded by one circle at z = 1.5 with no seam
//! edge: the loop goes once round u, so the face holds a cusp or its complement the rest of
//! its part. Their areas against the closed form 2π r |[R v + r sin v]| between the circle's
//! v and the cusp's (or the part's other end).

#![cfg(feature = "step")]

use core::f64::consts::{PI, TAU};
use surfaces::step::{import, parse, ImportOptions};

const R: f64 = 1.0;
const SMALL: f64 = 2.0;
const Z: f64 = 1.5;

/// One face on the torus bounded by the circle at height z = 1.5 on the lemon or the apple,
/// the face's sense `.T.` or `.F.`.
fn cap(lemon: bool, sense: bool) -> String {
    let c = (SMALL * SMALL - Z * Z).sqrt();
    let rho = if lemon { c - R } else { R + c };
    let s = if sense { ".T." } else { ".F." };
    format!(
        "ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('cap','',(''),(''),'','','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));
ENDSEC;
DATA;
#1 = CARTESIAN_POINT('',(0.,0.,0.));
#2 = DIRECTION('',(0.,0.,1.));
#3 = DIRECTION('',(1.,0.,0.));
#4 = AXIS2_PLACEMENT_3D('',#1,#2,#3);
#5 = TOROIDAL_SURFACE('',#4,{R:?},{SMALL:?});
#6 = CARTESIAN_POINT('',(0.,0.,{Z:?}));
#7 = AXIS2_PLACEMENT_3D('',#6,#2,#3);
#8 = CIRCLE('',#7,{rho:?});
#9 = CARTESIAN_POINT('',({rho:?},0.,{Z:?}));
#10 = VERTEX_POINT('',#9);
#11 = EDGE_CURVE('',#10,#10,#8,.T.);
#12 = ORIENTED_EDGE('',*,*,#11,.T.);
#13 = EDGE_LOOP('',(#12));
#14 = FACE_OUTER_BOUND('',#13,.T.);
#15 = ADVANCED_FACE('',(#14),#5,{s});
#16 = OPEN_SHELL('',(#15));
#17 = SHELL_BASED_SURFACE_MODEL('',(#16));
#18 = ( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) );
#19 = ( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNIT_ASSIGNED_CONTEXT((#18)) REPRESENTATION_CONTEXT('',''));
#20 = MANIFOLD_SURFACE_SHAPE_REPRESENTATION('',(#4,#17),#19);
ENDSEC;
END-ISO-10303-21;
"
    )
}

/// 2π r |G(b) − G(a)| with G(v) = R v + r sin v (the area element r (R + r cos v)).
fn band(a: f64, b: f64) -> f64 {
    let g = |v: f64| R * v + SMALL * v.sin();
    TAU * SMALL * (g(b) - g(a)).abs()
}

fn area(lemon: bool, sense: bool) -> f64 {
    let text = cap(lemon, sense);
    let imp = import(&parse(&text).unwrap(), "cap", &ImportOptions::default()).unwrap();
    assert_eq!(imp.surface_types, ["TOROIDAL_SURFACE"]);
    imp.areas[0]
}

#[test]
fn caps_of_a_spindle_torus_hold_a_cusp_or_the_rest_of_their_part() {
    let v_c = (-R / SMALL).acos();
    let (apple_v, lemon_v) = ((Z / SMALL).asin(), PI - (Z / SMALL).asin());
    // Seen from the outward normal the face lies left of its counterclockwise circle: towards
    // the axis, the cap that holds the upper cusp.
    let cases = [
        (false, true, band(apple_v, v_c)),
        (false, false, band(-v_c, apple_v)),
        (true, true, band(v_c, lemon_v)),
        (true, false, band(lemon_v, TAU - v_c)),
    ];
    for (lemon, sense, exact) in cases {
        let a = area(lemon, sense);
        assert!(
            (a - exact).abs() <= 1e-9 * exact,
            "lemon {lemon}, sense {sense}: area {a}, closed form {exact}"
        );
    }
}
