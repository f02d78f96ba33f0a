//! The checks of one face's values: finite numbers, positive sizes within the supported range,
//! unit directions, frames, curves; every error names the face and the field.

use super::document::{CurveDoc, V3};
use crate::error::{Error, Result};
use crate::face::frame_from_axes;
use crate::nurbs::NurbsCurve;
use lie::SE3;
use nalgebra::Vector3;

/// Checks of one face's values, naming the face and the field in every error.
pub(super) struct Check<'a> {
    pub(super) face: &'a str,
}

impl Check<'_> {
    pub(super) fn err(&self, field: &str, message: impl Into<String>) -> Error {
        Error::Face {
            face: self.face.to_string(),
            field: field.to_string(),
            message: message.into(),
        }
    }
    pub(super) fn finite(&self, field: &str, x: f64) -> Result<f64> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(field, "must be finite"))
        }
    }
    /// A size: finite, positive and within the supported range ([`crate::limits`]).
    pub(super) fn positive(&self, field: &str, x: f64) -> Result<f64> {
        crate::limits::positive("size", self.finite(field, x)?).map_err(self.lift(field))
    }
    /// A point or vector: finite coordinates within ±[`crate::limits::MAX_SIZE`].
    pub(super) fn vec3(&self, field: &str, v: &V3) -> Result<Vector3<f64>> {
        if !v.iter().all(|x| x.is_finite()) {
            return Err(self.err(field, "must contain finite numbers"));
        }
        if let Some(x) = v.iter().find(|x| x.abs() > crate::limits::MAX_SIZE) {
            return Err(self.err(
                field,
                format!(
                    "the coordinate {} is beyond the supported ±{:e} (check the model's units)",
                    crate::limits::short(*x),
                    crate::limits::MAX_SIZE
                ),
            ));
        }
        Ok(Vector3::new(v[0], v[1], v[2]))
    }
    pub(super) fn direction(&self, field: &str, v: &V3) -> Result<Vector3<f64>> {
        let d = self.vec3(field, v)?;
        let n = d.norm();
        if !(n > 1e-12) {
            return Err(self.err(field, "has zero length; it cannot be made a unit vector"));
        }
        Ok(d / n)
    }
    /// The frame with origin `o`, z along the axis field, and x along the optional `x_axis`.
    pub(super) fn frame(
        &self,
        origin: (&str, &V3),
        axis: (&str, &V3),
        x_axis: &Option<V3>,
    ) -> Result<SE3<f64>> {
        let o = self.vec3(origin.0, origin.1)?;
        let z = self.direction(&format!("surface.{}", axis.0), axis.1)?;
        let x = x_axis
            .as_ref()
            .map(|x| self.vec3("surface.x_axis", x))
            .transpose()?;
        frame_from_axes(&o, &z, x.as_ref()).map_err(|e| match e {
            Error::Invalid { what, message } => self.err(
                &if what == "x_axis" {
                    "surface.x_axis".to_string()
                } else {
                    format!("surface.{}", axis.0)
                },
                message,
            ),
            other => other,
        })
    }
    /// Lifts an [`Error::Invalid`] of a constructor to this face's field.
    pub(super) fn lift(&self, field: &str) -> impl Fn(Error) -> Error + '_ {
        let field = field.to_string();
        move |e| match e {
            Error::Invalid { message, .. } => self.err(&field, message),
            other => other,
        }
    }
    pub(super) fn curve(
        &self,
        field: &str,
        c: &CurveDoc,
        planar: fn(f64, f64) -> Vector3<f64>,
    ) -> Result<NurbsCurve> {
        let numbers = |name: &str, x: &[f64]| -> Result<()> {
            if x.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(self.err(&format!("{field}.{name}"), "must contain finite numbers"))
            }
        };
        numbers("knots", &c.knots)?;
        let pts = c
            .control_points
            .iter()
            .map(|p| {
                numbers("control_points", p)?;
                Ok(planar(p[0], p[1]))
            })
            .collect::<Result<Vec<_>>>()?;
        if let Some(w) = &c.weights {
            numbers("weights", w)?;
        }
        NurbsCurve::new(c.degree, c.knots.clone(), pts, c.weights.clone())
            .map_err(|e| self.err(&format!("{field}.curve"), e.to_string()))
    }
}
