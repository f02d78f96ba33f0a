//! Reading the model JSON format: the document with every field checked, each surface read in
//! a second step by its `type`, the faces built and validated.

use super::boundary;
use super::check::Check;
use super::document::*;
use super::position::{part, strip_position, structural, Source};
use crate::analytic::{Cone, Cylinder, EvenAsphere, Helicoid, Paraboloid, Plane, Sphere, Torus};
use crate::any::AnySurface;
use crate::error::{Error, Result};
use crate::face::{Face, Model};
use crate::nurbs::NurbsSurface;
use crate::surface::Interval;
use crate::swept::{Extrusion, Revolution};
use lie::SE3;
use nalgebra::Vector3;
use serde_json::value::RawValue;

/// A surface document as a surface of this crate in its local frame, and its placement.
trait Build {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)>;
}

fn surface(c: &Check<'_>, doc: &SurfaceDoc) -> Result<(AnySurface, SE3<f64>)> {
    match doc {
        SurfaceDoc::Plane(d) => d.build(c),
        SurfaceDoc::Sphere(d) => d.build(c),
        SurfaceDoc::Cylinder(d) => d.build(c),
        SurfaceDoc::Cone(d) => d.build(c),
        SurfaceDoc::Torus(d) => d.build(c),
        SurfaceDoc::Paraboloid(d) => d.build(c),
        SurfaceDoc::Asphere(d) => d.build(c),
        SurfaceDoc::Helicoid(d) => d.build(c),
        SurfaceDoc::Extrusion(d) => d.build(c),
        SurfaceDoc::Revolution(d) => d.build(c),
        SurfaceDoc::Nurbs(d) => d.build(c),
        SurfaceDoc::Custom(CustomDoc { name, .. }) => Err(c.err(
            "surface.type",
            format!("the custom surface '{name}' cannot be read back from JSON"),
        )),
    }
}

impl Build for PlaneDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let PlaneDoc {
            origin,
            normal,
            x_axis,
            ..
        } = self;
        Ok((
            AnySurface::Plane(Plane),
            c.frame(("surface.origin", origin), ("normal", normal), x_axis)?,
        ))
    }
}

impl Build for SphereDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let SphereDoc {
            center,
            radius,
            axis,
            x_axis,
            ..
        } = self;
        let r = c.positive("surface.radius", *radius)?;
        let g = match axis {
            Some(a) => c.frame(("surface.center", center), ("axis", a), x_axis)?,
            None => SE3::from_translation(c.vec3("surface.center", center)?),
        };
        Ok((
            AnySurface::Sphere(Sphere::new(r).map_err(c.lift("surface.radius"))?),
            g,
        ))
    }
}

impl Build for CylinderDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let CylinderDoc {
            origin,
            axis,
            radius,
            x_axis,
            ..
        } = self;
        Ok((
            AnySurface::Cylinder(
                Cylinder::new(c.positive("surface.radius", *radius)?)
                    .map_err(c.lift("surface.radius"))?,
            ),
            c.frame(("surface.origin", origin), ("axis", axis), x_axis)?,
        ))
    }
}

impl Build for ConeDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let ConeDoc {
            apex,
            axis,
            half_angle_deg,
            x_axis,
            ..
        } = self;
        let a = c.finite("surface.half_angle_deg", *half_angle_deg)?;
        Ok((
            AnySurface::Cone(Cone::new(a.to_radians()).map_err(c.lift("surface.half_angle_deg"))?),
            c.frame(("surface.apex", apex), ("axis", axis), x_axis)?,
        ))
    }
}

impl Build for TorusDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let TorusDoc {
            center,
            axis,
            major_radius,
            minor_radius,
            x_axis,
            ..
        } = self;
        let t = Torus::new(
            c.positive("surface.major_radius", *major_radius)?,
            c.positive("surface.minor_radius", *minor_radius)?,
        )
        .map_err(c.lift("surface.minor_radius"))?;
        Ok((
            AnySurface::Torus(t),
            c.frame(("surface.center", center), ("axis", axis), x_axis)?,
        ))
    }
}

impl Build for ParaboloidDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let ParaboloidDoc {
            vertex,
            axis,
            p,
            x_axis,
            ..
        } = self;
        Ok((
            AnySurface::Paraboloid(
                Paraboloid::new(c.positive("surface.p", *p)?).map_err(c.lift("surface.p"))?,
            ),
            c.frame(("surface.vertex", vertex), ("axis", axis), x_axis)?,
        ))
    }
}

impl Build for AsphereDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let AsphereDoc {
            vertex,
            axis,
            radius,
            conic,
            coefficients,
            semi_aperture,
            x_axis,
            ..
        } = self;
        let coeffs = coefficients.clone().unwrap_or_default();
        if !coeffs.iter().all(|x| x.is_finite()) {
            return Err(c.err("surface.coefficients", "must contain finite numbers"));
        }
        let a = EvenAsphere::new(
            c.finite("surface.radius", *radius)?,
            c.finite("surface.conic", conic.unwrap_or(0.0))?,
            coeffs,
            c.positive("surface.semi_aperture", *semi_aperture)?,
        )
        .map_err(c.lift("surface.semi_aperture"))?;
        Ok((
            AnySurface::Asphere(a),
            c.frame(("surface.vertex", vertex), ("axis", axis), x_axis)?,
        ))
    }
}

impl Build for HelicoidDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let HelicoidDoc {
            origin,
            axis,
            pitch,
            x_axis,
            ..
        } = self;
        Ok((
            AnySurface::Helicoid(
                Helicoid::new(c.finite("surface.pitch", *pitch)?)
                    .map_err(c.lift("surface.pitch"))?,
            ),
            c.frame(("surface.origin", origin), ("axis", axis), x_axis)?,
        ))
    }
}

impl Build for ExtrusionDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let ExtrusionDoc {
            origin,
            direction,
            x_axis,
            curve,
            ..
        } = self;
        let k = c.curve("surface.curve", curve, |x, y| Vector3::new(x, y, 0.0))?;
        Ok((
            AnySurface::Extrusion(Extrusion::new(k).map_err(c.lift("surface.curve"))?),
            c.frame(("surface.origin", origin), ("direction", direction), x_axis)?,
        ))
    }
}

impl Build for RevolutionDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let RevolutionDoc {
            origin,
            axis,
            x_axis,
            profile,
            ..
        } = self;
        let k = c.curve("surface.profile", profile, |r, z| Vector3::new(r, 0.0, z))?;
        Ok((
            AnySurface::Revolution(Revolution::new(k).map_err(c.lift("surface.profile"))?),
            c.frame(("surface.origin", origin), ("axis", axis), x_axis)?,
        ))
    }
}

impl Build for NurbsDoc {
    fn build(&self, c: &Check<'_>) -> Result<(AnySurface, SE3<f64>)> {
        let NurbsDoc {
            degree_u,
            degree_v,
            knots_u,
            knots_v,
            control_points,
            weights,
            ..
        } = self;
        for (name, k) in [("surface.knots_u", knots_u), ("surface.knots_v", knots_v)] {
            if !k.iter().all(|x| x.is_finite()) {
                return Err(c.err(name, "must contain finite numbers"));
            }
        }
        let grid = control_points
            .iter()
            .map(|row| {
                row.iter()
                    .map(|p| c.vec3("surface.control_points", p))
                    .collect::<Result<Vec<_>>>()
            })
            .collect::<Result<Vec<_>>>()?;
        if let Some(w) = weights {
            if !w.iter().flatten().all(|x| x.is_finite()) {
                return Err(c.err("surface.weights", "must contain finite numbers"));
            }
        }
        let s = NurbsSurface::new(
            *degree_u,
            *degree_v,
            knots_u.clone(),
            knots_v.clone(),
            grid,
            weights.clone(),
        )
        .map_err(|e| match e {
            Error::Invalid { what, message } => c.err(&format!("surface.{what}"), message),
            other => other,
        })?;
        Ok((AnySurface::Nurbs(s), SE3::identity()))
    }
}

/// The surface object of face `i`, read by its `type`.
fn read_surface(
    src: &Source<'_>,
    i: usize,
    raw: &serde_json::value::RawValue,
) -> Result<SurfaceDoc> {
    let t = raw.get();
    let kind: TypeOnly = part(src, i, t)?;
    let at = |field: &str, message: String| {
        structural(
            format!("faces[{i}].surface{field}"),
            message,
            src.text,
            src.absolute(t, 1, 1),
        )
    };
    match kind.kind.as_deref() {
        Some(PlaneDoc::TYPE) => part::<PlaneDoc>(src, i, t).map(SurfaceDoc::Plane),
        Some(SphereDoc::TYPE) => part::<SphereDoc>(src, i, t).map(SurfaceDoc::Sphere),
        Some(CylinderDoc::TYPE) => part::<CylinderDoc>(src, i, t).map(SurfaceDoc::Cylinder),
        Some(ConeDoc::TYPE) => part::<ConeDoc>(src, i, t).map(SurfaceDoc::Cone),
        Some(TorusDoc::TYPE) => part::<TorusDoc>(src, i, t).map(SurfaceDoc::Torus),
        Some(ParaboloidDoc::TYPE) => part::<ParaboloidDoc>(src, i, t).map(SurfaceDoc::Paraboloid),
        Some(AsphereDoc::TYPE) => part::<AsphereDoc>(src, i, t).map(SurfaceDoc::Asphere),
        Some(HelicoidDoc::TYPE) => part::<HelicoidDoc>(src, i, t).map(SurfaceDoc::Helicoid),
        Some(ExtrusionDoc::TYPE) => part::<ExtrusionDoc>(src, i, t).map(SurfaceDoc::Extrusion),
        Some(RevolutionDoc::TYPE) => part::<RevolutionDoc>(src, i, t).map(SurfaceDoc::Revolution),
        Some(NurbsDoc::TYPE) => part::<NurbsDoc>(src, i, t).map(SurfaceDoc::Nurbs),
        Some(other) => Err(at(
            ".type",
            format!(
                "unknown surface type '{other}'; expected one of {}",
                TYPES.join(", ")
            ),
        )),
        None => Err(at(
            "",
            format!("missing field `type`; expected one of {}", TYPES.join(", ")),
        )),
    }
}

fn face(src: &Source<'_>, i: usize, doc: &FaceDoc<&RawValue>) -> Result<Face> {
    if doc.id.is_empty() {
        return Err(Error::Face {
            face: String::new(),
            field: "id".into(),
            message: "must be a non-empty string".into(),
        });
    }
    let c = Check { face: &doc.id };
    let (s, placement) = surface(&c, &read_surface(src, i, doc.surface)?)?;
    let mut face = Face::new(doc.id.clone(), s, placement);
    if let Some(r) = doc.reversed {
        face = face.reversed(r);
    }
    if let Some(r) = doc.role {
        face = face.with_role(r);
    }
    if let Some(t) = doc.tolerance {
        face = face
            .with_tolerance(c.finite("tolerance", t)?)
            .map_err(c.lift("tolerance"))?;
    }
    if let Some(a) = doc.allowance {
        face = face
            .with_allowance(c.finite("allowance", a)?)
            .map_err(c.lift("allowance"))?;
    }
    if let Some(t) = &doc.trim {
        let range = |k: &str, x: &[f64; 2]| -> Result<Interval> {
            if !(x[0].is_finite() && x[1].is_finite() && x[0] < x[1]) {
                return Err(c.err(&format!("trim.{k}"), "must be [min, max] with min < max"));
            }
            Ok(Interval::new(x[0], x[1]))
        };
        face = face
            .trimmed(range("u", &t.u)?, range("v", &t.v)?)
            .map_err(c.lift("trim"))?;
    }
    if let Some(b) = &doc.boundary {
        let domain = crate::surface::Surface::domain(face.surface());
        face = face
            .bounded(boundary::read(&c, b, &domain)?)
            .map_err(c.lift("boundary"))?;
    }
    Ok(face)
}

/// A syntax error of the JSON text.
fn invalid_json(e: &serde_json::Error) -> Error {
    Error::Model(format!(
        "invalid JSON at line {}, column {}: {}",
        e.line(),
        e.column(),
        strip_position(&e.to_string())
    ))
}

pub(super) fn parse(text: &str, positions: bool) -> Result<Model> {
    // The document is read once, without a value tree of it (memory in proportion to the
    // text): the face ids that messages name are looked up only when there is an error.
    if !text.trim_start().starts_with('{') {
        if let Err(e) = serde_json::from_str::<serde::de::IgnoredAny>(text) {
            return Err(invalid_json(&e));
        }
        return Err(Error::Model(
            "the model must be a JSON object with 'faces'".into(),
        ));
    }
    let src = Source { text, positions };
    let mut de = serde_json::Deserializer::from_str(text);
    let doc: ModelDoc<&RawValue> = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if matches!(
            inner.classify(),
            serde_json::error::Category::Syntax | serde_json::error::Category::Eof
        ) {
            return invalid_json(&inner);
        }
        let position = positions.then(|| (inner.line(), inner.column()));
        structural(path, inner.to_string(), text, position)
    })?;
    // Trailing characters after the object are a syntax error too.
    de.end().map_err(|e| invalid_json(&e))?;
    let faces = doc
        .faces
        .iter()
        .enumerate()
        .map(|(i, f)| face(&src, i, f))
        .collect::<Result<Vec<_>>>()?;
    Model::new(
        doc.name.unwrap_or_else(|| "model".into()),
        doc.units.unwrap_or_else(|| "mm".into()),
        faces,
    )
}
