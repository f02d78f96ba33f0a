//! Sample part programs for the catalog workpieces (model frame, millimetres).

/// The sample program for a catalog workpiece, if there is one.
pub fn sample_program(name: &str) -> Option<&'static str> {
    match name {
        "bracket" => Some(BRACKET),
        "turbine-blade" => Some(TURBINE_BLADE),
        _ => None,
    }
}

/// The bracket: a finishing pass over the base top, a contour around the base and the bore
/// circle (G2 with I/J in the XY plane), with comments and line numbers.
pub const BRACKET: &str = "%
(bracket: finishing passes, model frame, mm)
N10 G21 G90 G17
N20 T1 M6 (10 mm end mill)
N30 S8000 M3
N40 G0 X-10 Y5 Z50
N50 G0 Z14
N60 G1 Z12 F400
N70 G1 X95 Y5 F1200
N80 G1 Y20
N90 G1 X-10
N100 G1 Y35 ; next stripe
N110 G1 X95
N120 G0 Z50
(bore: a full circle and a half circle by radius)
N130 G0 X38 Y30 Z20
N140 G1 Z6 F300
N150 G2 X38 Y30 I-8 J0 F600
N160 G3 X22 Y30 R8
N170 G0 Z50
(incremental step-over)
N180 G91 G1 X5 Y0 Z0
N190 G90 G0 X0 Y0 Z80
N200 M5
N210 M30
%
";

/// The turbine blade: passes along the blade at three heights and a helical-free arc in the
/// XZ plane (G18) around the leading edge, which a tilted clamping linearizes.
pub const TURBINE_BLADE: &str = "%
(turbine blade: passes along the span, model frame, mm)
G21 G90 G17
T2 M6 (6 mm ball end mill)
S12000 M3
G0 X-10 Y0 Z120
G1 Z40 F500
G1 X90 Y0 Z40 F1500
G1 X90 Y10 Z60
G1 X-10 Y10 Z60
G1 X-10 Y20 Z80
G1 X90 Y20 Z80
G18 (leading-edge arc in the ZX plane)
G2 X100 Y20 Z70 I0 K-10
G17
G0 Z150
M5
M30
%
";
