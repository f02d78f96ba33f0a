//! The symmetry subgroups of thesis Fig. 4.1 in their canonical frames.
//!
//! | feature | canonical frame | G0 | dim 𝒢0 | dim SE(3)/G0 |
//! |---|---|---|---|---|
//! | sphere | center at the origin | SO(3), rotations about the center | 3 | 3 |
//! | plane | the xy-plane | SE(2): translations in the plane, rotation about the normal | 3 | 3 |
//! | cylinder | axis = z-axis | SO(2) × T(1): rotation about and translation along the axis | 2 | 4 |
//! | intersecting planes | common line = z-axis | T(1): translation along the line | 1 | 5 |
//! | cone / surface of revolution | axis = z-axis | SO(2): rotation about the axis | 1 | 5 |
//! | tabulated surface (extrusion) | sweep direction z | T(1): translation along the sweep | 1 | 5 |
//! | sculptured surface | — | {I} | 0 | 6 |
//! | helicoid with pitch h | axis = z-axis | screw motion (h e_z, e_z) | 1 | 5 |
//!
//! A feature placed by g0 (local → model frame) has the subalgebra Ad_{g0}(𝒢0)
//! ([`crate::Subalgebra::conjugate`]).

use crate::error::Result;
use crate::scalar::Real;
use crate::subalgebra::Subalgebra;
use nalgebra::Vector3;

/// The rows of thesis Fig. 4.1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SymmetryKind {
    /// Sphere: SO(3) about its center.
    Sphere,
    /// Plane: SE(2).
    Plane,
    /// Cylinder: SO(2) × T(1).
    Cylinder,
    /// Two intersecting planes: T(1) along their common line.
    IntersectingPlanes,
    /// Cone or any surface of revolution: SO(2) about the axis.
    Revolution,
    /// Tabulated surface (extrusion of a planar curve): T(1) along the sweep.
    Extrusion,
    /// Sculptured surface without symmetry: {I}.
    Sculptured,
    /// Helicoid with the given pitch (advance per radian): a one-parameter screw subgroup.
    Helicoid {
        /// Pitch h.
        pitch: f64,
    },
}

impl SymmetryKind {
    /// Every row of Fig. 4.1 (the helicoid with pitch 1).
    pub const ALL: [SymmetryKind; 8] = [
        SymmetryKind::Sphere,
        SymmetryKind::Plane,
        SymmetryKind::Cylinder,
        SymmetryKind::IntersectingPlanes,
        SymmetryKind::Revolution,
        SymmetryKind::Extrusion,
        SymmetryKind::Sculptured,
        SymmetryKind::Helicoid { pitch: 1.0 },
    ];

    /// The name of the symmetry group as printed in Fig. 4.1.
    pub fn group_name(&self) -> &'static str {
        match self {
            SymmetryKind::Sphere => "SO(3)",
            SymmetryKind::Plane => "SE(2)",
            SymmetryKind::Cylinder => "SO(2) x T(1)",
            SymmetryKind::IntersectingPlanes | SymmetryKind::Extrusion => "T(1)",
            SymmetryKind::Revolution => "SO(2)",
            SymmetryKind::Sculptured => "I",
            SymmetryKind::Helicoid { .. } => "G0^1 (screw)",
        }
    }

    /// The dimension of the configuration space SE(3)/G0, the last column of Fig. 4.1.
    pub fn configuration_space_dim(&self) -> usize {
        match self {
            SymmetryKind::Sphere | SymmetryKind::Plane => 3,
            SymmetryKind::Cylinder => 4,
            SymmetryKind::Sculptured => 6,
            _ => 5,
        }
    }

    /// The symmetry subalgebra 𝒢0 in the canonical frame of the table above.
    pub fn canonical_subalgebra<T: Real>(&self, length_scale: T) -> Result<Subalgebra<T>> {
        let o = Vector3::zeros();
        let z = Vector3::z();
        match self {
            SymmetryKind::Sphere => Subalgebra::sphere(&o, length_scale),
            SymmetryKind::Plane => Subalgebra::plane(&o, &z, length_scale),
            SymmetryKind::Cylinder => Subalgebra::cylinder(&o, &z, length_scale),
            SymmetryKind::IntersectingPlanes | SymmetryKind::Extrusion => {
                Subalgebra::extrusion(&z, length_scale)
            }
            SymmetryKind::Revolution => Subalgebra::revolution(&o, &z, length_scale),
            SymmetryKind::Sculptured => Subalgebra::trivial(length_scale),
            SymmetryKind::Helicoid { pitch } => {
                Subalgebra::helicoid(&o, &z, nalgebra::convert(*pitch), length_scale)
            }
        }
    }
}
