//! The kinds of element: their names, degrees of freedom and the points they need.

/// The kinds of element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum ElementKind {
    /// A line in the xy-plane (z of the data ignored).
    Line2,
    /// A line in space.
    Line3,
    /// A plane.
    Plane,
    /// A circle in the xy-plane (z ignored).
    Circle2,
    /// A circle in space: the least-squares plane of the data, then a circle in it (the NIST
    /// ATS convention).
    Circle3,
    /// A sphere.
    Sphere,
    /// A cylinder.
    Cylinder,
    /// A cone.
    Cone,
    /// A torus.
    Torus,
}

impl ElementKind {
    /// Every kind.
    pub const ALL: [ElementKind; 9] = [
        Self::Line2,
        Self::Line3,
        Self::Plane,
        Self::Circle2,
        Self::Circle3,
        Self::Sphere,
        Self::Cylinder,
        Self::Cone,
        Self::Torus,
    ];

    /// The command-line name (`cas fit --element`): line (3-D), line2d, plane, circle (3-D),
    /// circle2d, sphere, cylinder, cone, torus.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Line2 => "line2d",
            Self::Line3 => "line",
            Self::Plane => "plane",
            Self::Circle2 => "circle2d",
            Self::Circle3 => "circle",
            Self::Sphere => "sphere",
            Self::Cylinder => "cylinder",
            Self::Cone => "cone",
            Self::Torus => "torus",
        }
    }

    /// The number of free parameters.
    pub const fn dof(&self) -> usize {
        match self {
            Self::Line2 => 2,
            Self::Line3 => 4,
            Self::Plane => 3,
            Self::Circle2 => 3,
            Self::Circle3 => 6,
            Self::Sphere => 4,
            Self::Cylinder => 5,
            Self::Cone => 6,
            Self::Torus => 7,
        }
    }

    /// The fewest points that determine the element (its degrees of freedom, at least 2).
    pub const fn min_points(&self) -> usize {
        match self {
            Self::Line2 | Self::Line3 => 2,
            Self::Plane | Self::Circle2 | Self::Circle3 => 3,
            Self::Sphere => 4,
            Self::Cylinder => 5,
            Self::Cone => 6,
            Self::Torus => 7,
        }
    }
}

impl core::fmt::Display for ElementKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl core::str::FromStr for ElementKind {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| {
                crate::Error::Element(crate::error::ElementError::UnknownName {
                    what: "element",
                    name: s.to_string(),
                    expected: Self::ALL.map(|k| k.as_str()).join(", "),
                })
            })
    }
}
