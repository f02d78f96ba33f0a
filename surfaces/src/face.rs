//! [`Face`]: a surface placed in the model frame, with its outward orientation, trim, role,
//! machining allowance and profile tolerance; [`Model`]: a named set of faces.

use crate::any::AnySurface;
use crate::error::{Error, Result};
use crate::surface::{Derivatives, Domain, Interval, Surface};
use lie::{Subalgebra, SE3};
use nalgebra::Vector3;

/// The frame with origin `origin`, z-axis along `axis` and x-axis along the component of
/// `x_axis` normal to it (a deterministic default when `None`): the placement of an
/// axis-carrying surface.
pub fn frame_from_axes(
    origin: &Vector3<f64>,
    axis: &Vector3<f64>,
    x_axis: Option<&Vector3<f64>>,
) -> Result<SE3<f64>> {
    let bad = |what: &'static str, message: &str| Error::Invalid {
        what,
        message: message.into(),
    };
    if !origin.iter().chain(axis.iter()).all(|x| x.is_finite()) {
        return Err(bad("frame", "origin and axis must be finite"));
    }
    let n = axis.norm();
    if !(n > 1e-12) {
        return Err(bad(
            "axis",
            "has zero length; it cannot be made a unit vector",
        ));
    }
    let z = axis / n;
    let x = match x_axis {
        Some(x) => {
            let x = x - z * z.dot(x);
            if !(x.norm() > 1e-9) {
                return Err(bad("x_axis", "must not be parallel to the axis"));
            }
            x.normalize()
        }
        None => lie::subalgebra::tangents(&z).0,
    };
    let r = nalgebra::Matrix3::from_columns(&[x, z.cross(&x), z]);
    Ok(SE3::from_parts(lie::SO3::from_matrix_unchecked(r), *origin))
}

/// Whether a face is already machined to size or still carries stock (thesis Chapter 4).
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Machined: measured points must lie on it (within its tolerance).
    #[default]
    Finished,
    /// Not yet machined: measured points must lie outside it by at least its allowance
    /// (thesis eq. 4.13).
    Unfinished,
}

impl Role {
    /// The name used in the model format.
    pub fn as_str(&self) -> &'static str {
        match self {
            Role::Finished => "finished",
            Role::Unfinished => "unfinished",
        }
    }
}

/// A face: a surface in its local frame, placed by `placement` (local → model frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    id: String,
    surface: AnySurface,
    placement: SE3<f64>,
    reversed: bool,
    trim: Option<(Interval, Interval)>,
    boundary: Option<std::sync::Arc<crate::boundary::FaceBoundary>>,
    role: Role,
    allowance: Option<f64>,
    tolerance: Option<f64>,
}

impl Face {
    /// A finished, non-reversed, untrimmed face.
    pub fn new(id: impl Into<String>, surface: AnySurface, placement: SE3<f64>) -> Self {
        Self {
            id: id.into(),
            surface,
            placement,
            reversed: false,
            trim: None,
            boundary: None,
            role: Role::Finished,
            allowance: None,
            tolerance: None,
        }
    }

    /// Flips the outward normal (the material is on the side of the natural normal).
    pub fn reversed(mut self, reversed: bool) -> Self {
        self.reversed = reversed;
        self
    }

    /// Bounds the face by edge loops (a trimmed face of a B-rep): the parameters are also
    /// restricted to the loops' box in (u, v) (a periodic direction keeps its full period when
    /// the loops span it), and the foot point of `homing` is then the nearest point of the
    /// region inside the loops.
    pub fn bounded(mut self, boundary: crate::boundary::FaceBoundary) -> Result<Self> {
        let (bu, bv) = boundary.uv_box();
        if !(bu.iter().chain(&bv).all(|x| x.is_finite()) && bu[0] <= bu[1] && bv[0] <= bv[1]) {
            return Err(Error::Face {
                face: self.id.clone(),
                field: "boundary".into(),
                message: "the loops have no finite extent in the surface's parameters".into(),
            });
        }
        let d = self.surface.domain();
        let pick = |b: [f64; 2], i: Interval, period: Option<f64>| match period {
            // Unwrapped loops may leave [0, 2π): keep the whole period there.
            Some(_) => i,
            None => Interval::new(b[0], b[1].max(b[0] + 1e-12 * (1.0 + b[0].abs()))),
        };
        let u = pick(bu, d.u, boundary.period_u);
        let v = pick(bv, d.v, boundary.period_v);
        self = self.trimmed(u, v)?;
        self.boundary = Some(std::sync::Arc::new(boundary));
        Ok(self)
    }

    /// The edge loops that bound the face, if any.
    pub fn boundary(&self) -> Option<&crate::boundary::FaceBoundary> {
        self.boundary.as_deref()
    }

    /// Restricts the parameters to a box (intersected with the surface's own domain).
    pub fn trimmed(mut self, u: Interval, v: Interval) -> Result<Self> {
        let d = self.surface.domain();
        let (Some(u2), Some(v2)) = (d.u.intersect(&u), d.v.intersect(&v)) else {
            return Err(Error::Face {
                face: self.id.clone(),
                field: "trim".into(),
                message: "the trim box does not meet the surface's domain".into(),
            });
        };
        if !(u2.length() > 0.0 && v2.length() > 0.0)
            || [u.min, u.max, v.min, v.max].iter().any(|x| x.is_nan())
        {
            return Err(Error::Face {
                face: self.id.clone(),
                field: "trim".into(),
                message: "the trim box must have min < max in u and v".into(),
            });
        }
        self.trim = Some((u2, v2));
        Ok(self)
    }

    /// The same face without its trim box: the whole surface (over the surface's own domain).
    pub fn untrimmed(&self) -> Self {
        Self {
            trim: None,
            ..self.clone()
        }
    }

    /// Sets the role.
    pub fn with_role(mut self, role: Role) -> Self {
        self.role = role;
        self
    }

    /// Sets the machining allowance δ (unfinished faces).
    pub fn with_allowance(mut self, allowance: f64) -> Result<Self> {
        if !(allowance.is_finite() && allowance >= 0.0) {
            return Err(Error::Face {
                face: self.id.clone(),
                field: "allowance".into(),
                message: format!("must be a non-negative number, got {allowance}"),
            });
        }
        self.allowance = Some(allowance);
        Ok(self)
    }

    /// Sets the profile tolerance t (finished faces).
    pub fn with_tolerance(mut self, tolerance: f64) -> Result<Self> {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(Error::Face {
                face: self.id.clone(),
                field: "tolerance".into(),
                message: format!("must be a positive number, got {tolerance}"),
            });
        }
        self.tolerance = Some(tolerance);
        Ok(self)
    }

    /// The face id.
    pub fn id(&self) -> &str {
        &self.id
    }
    /// The surface in its local frame.
    pub fn surface(&self) -> &AnySurface {
        &self.surface
    }
    /// The placement local → model frame.
    pub fn placement(&self) -> &SE3<f64> {
        &self.placement
    }
    /// True when the outward normal is the negated natural normal.
    pub fn is_reversed(&self) -> bool {
        self.reversed
    }
    /// The trim box, if any.
    pub fn trim(&self) -> Option<(Interval, Interval)> {
        self.trim
    }
    /// The role.
    pub fn role(&self) -> Role {
        self.role
    }
    /// The machining allowance, if set.
    pub fn allowance(&self) -> Option<f64> {
        self.allowance
    }
    /// The profile tolerance, if set.
    pub fn tolerance(&self) -> Option<f64> {
        self.tolerance
    }

    /// +1, or −1 when reversed.
    pub fn orientation(&self) -> f64 {
        if self.reversed {
            -1.0
        } else {
            1.0
        }
    }

    /// The parameter domain with the trim applied; a trimmed periodic direction is no longer
    /// periodic unless the trim keeps the full period.
    pub fn domain(&self) -> Domain {
        let d = self.surface.domain();
        match self.trim {
            None => d,
            Some((u, v)) => Domain {
                periodic_u: d.periodic_u && u == d.u,
                periodic_v: d.periodic_v && v == d.v,
                u,
                v,
            },
        }
    }

    /// The point ψ(u, v) in the model frame.
    pub fn point(&self, u: f64, v: f64) -> Vector3<f64> {
        self.placement.act_point(&self.surface.point(u, v))
    }

    /// The derivatives in the model frame.
    pub fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let d = self.surface.derivatives(u, v);
        let g = &self.placement;
        Derivatives {
            point: g.act_point(&d.point),
            du: g.act_vector(&d.du),
            dv: g.act_vector(&d.dv),
            duu: g.act_vector(&d.duu),
            duv: g.act_vector(&d.duv),
            dvv: g.act_vector(&d.dvv),
        }
    }

    /// The outward unit normal (out of the material) in the model frame.
    pub fn outward_normal(&self, u: f64, v: f64) -> Option<Vector3<f64>> {
        self.surface
            .normal(u, v)
            .map(|n| self.placement.act_vector(&n) * self.orientation())
    }

    /// The symmetry subalgebra of the (untrimmed) surface in the model frame:
    /// Ad_placement of the local one (thesis §4.2).
    pub fn symmetry(&self, length_scale: f64) -> Result<Subalgebra<f64>> {
        Ok(self
            .surface
            .symmetry(length_scale)?
            .conjugate(&self.placement))
    }

    /// A characteristic size: the trimmed patch's diagonal when trimmed and bounded, else the
    /// surface's own size.
    pub fn size(&self) -> f64 {
        if let Some((u, v)) = self.trim {
            if u.is_bounded() && v.is_bounded() {
                let corners = [
                    (u.min, v.min),
                    (u.max, v.min),
                    (u.min, v.max),
                    (u.max, v.max),
                    (0.5 * (u.min + u.max), 0.5 * (v.min + v.max)),
                ];
                let pts: Vec<_> = corners
                    .iter()
                    .map(|(a, b)| self.surface.point(*a, *b))
                    .collect();
                let mut m: f64 = 0.0;
                for a in &pts {
                    for b in &pts {
                        m = m.max((a - b).norm());
                    }
                }
                return m;
            }
        }
        self.surface.size()
    }
}

/// A named set of faces with unique ids.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    units: String,
    faces: Vec<Face>,
}

impl Model {
    /// A model; errors when it has no faces or two faces share an id.
    pub fn new(
        name: impl Into<String>,
        units: impl Into<String>,
        faces: Vec<Face>,
    ) -> Result<Self> {
        if faces.is_empty() {
            return Err(Error::Model("a model needs at least one face".into()));
        }
        for (i, f) in faces.iter().enumerate() {
            if f.id.is_empty() {
                return Err(Error::Face {
                    face: format!("#{i}"),
                    field: "id".into(),
                    message: "must be a non-empty string".into(),
                });
            }
            if faces[..i].iter().any(|g| g.id == f.id) {
                return Err(Error::Face {
                    face: f.id.clone(),
                    field: "id".into(),
                    message: "duplicate face id; ids must be unique".into(),
                });
            }
        }
        Ok(Self {
            name: name.into(),
            units: units.into(),
            faces,
        })
    }
    /// The model with the trims removed from every face whose surface has a symmetry (dim 𝒢0 > 0
    /// in Fig. 4.1): a trim box breaks the symmetry (a plane patch is not invariant under the
    /// translations of its plane), while symmetric localization needs the faces' symmetric
    /// extensions. Sculptured faces keep their trims.
    pub fn with_symmetric_faces_untrimmed(&self, length_scale: f64) -> Self {
        let faces = self
            .faces
            .iter()
            .map(|f| match f.symmetry(length_scale) {
                Ok(g) if g.dim() > 0 => f.untrimmed(),
                _ => f.clone(),
            })
            .collect();
        Self {
            name: self.name.clone(),
            units: self.units.clone(),
            faces,
        }
    }

    /// The model name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The length unit (informational; "mm" in every sample).
    pub fn units(&self) -> &str {
        &self.units
    }
    /// The faces.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }
    /// The face with this id.
    pub fn face(&self, id: &str) -> Result<&Face> {
        self.faces
            .iter()
            .find(|f| f.id == id)
            .ok_or_else(|| Error::UnknownFace(id.to_string()))
    }
    /// The index of the face with this id.
    pub fn face_index(&self, id: &str) -> Option<usize> {
        self.faces.iter().position(|f| f.id == id)
    }
    /// A characteristic size of the model: the largest face size.
    pub fn size(&self) -> f64 {
        self.faces
            .iter()
            .map(Face::size)
            .filter(|s| s.is_finite())
            .fold(0.0, f64::max)
    }
}
