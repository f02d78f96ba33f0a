//! The moves a program makes: their kinds, end points and arc data, and the planes of arcs.

use nalgebra::Vector3;

/// The kind of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum MoveKind {
    /// G0.
    Rapid,
    /// G1.
    Linear,
    /// G2 (clockwise, `clockwise` true) or G3 about `center` in the plane with unit `normal`.
    Arc {
        /// G2.
        clockwise: bool,
        /// The center (absolute program coordinates).
        center: Vector3<f64>,
        /// The plane's normal: +Z (G17), +Y (G18) or +X (G19).
        normal: Vector3<f64>,
    },
}

/// One move of a program, with absolute endpoints in program coordinates and units.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Move {
    /// 1-based line number.
    pub line: usize,
    /// The kind.
    pub kind: MoveKind,
    /// The start point.
    pub start: Vector3<f64>,
    /// The end point.
    pub end: Vector3<f64>,
    /// Whether the program gave it incrementally (G91).
    pub incremental: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Plane {
    Xy,
    Zx,
    Yz,
}

impl Plane {
    /// (e1, e2, n), right-handed: the in-plane axes and the normal.
    pub(crate) fn frame(&self) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        match self {
            Plane::Xy => (Vector3::x(), Vector3::y(), Vector3::z()),
            Plane::Zx => (Vector3::z(), Vector3::x(), Vector3::y()),
            Plane::Yz => (Vector3::y(), Vector3::z(), Vector3::x()),
        }
    }
    pub(crate) fn code(&self) -> &'static str {
        match self {
            Plane::Xy => "G17",
            Plane::Zx => "G18",
            Plane::Yz => "G19",
        }
    }
}
