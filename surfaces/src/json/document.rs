//! The documents of the model JSON format: one struct per object, read (`Deserialize`, every
//! level denying unknown fields) and written (`Serialize`) through the same definitions, so that
//! the reader and the writer cannot drift apart.

use crate::face::Role;
use serde::{Deserialize, Serialize};

/// The model document. Every level denies unknown fields: a misspelled field is an error that
/// names its path and the fields allowed there, never a silently dropped value.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ModelDoc<S> {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) units: Option<String>,
    pub(super) faces: Vec<FaceDoc<S>>,
    /// The GD&T specification (datums and controls) that `cas gdt` reads from the model file;
    /// not part of the geometry.
    #[serde(default, skip_serializing)]
    #[allow(dead_code)]
    pub(super) gdt: Option<serde::de::IgnoredAny>,
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FaceDoc<S> {
    pub(super) id: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) role: Option<Role>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) tolerance: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) allowance: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) reversed: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) trim: Option<TrimDoc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) boundary: Option<BoundaryDoc>,
    /// Read in a second step, by its `type` (so that errors inside it name their field): a
    /// `RawValue` when read, a [`SurfaceDoc`] when written.
    pub(super) surface: S,
}

/// The `type` of a surface object.
#[derive(Deserialize)]
pub(super) struct TypeOnly {
    #[serde(rename = "type")]
    pub(super) kind: Option<String>,
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TrimDoc {
    pub(super) u: [f64; 2],
    pub(super) v: [f64; 2],
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CurveDoc {
    pub(super) degree: usize,
    pub(super) knots: Vec<f64>,
    pub(super) control_points: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) weights: Option<Vec<f64>>,
}

pub(super) type V3 = [f64; 3];

/// A surface object, read by its `type`.
#[derive(Serialize)]
#[serde(untagged)]
pub(super) enum SurfaceDoc {
    Plane(PlaneDoc),
    Sphere(SphereDoc),
    Cylinder(CylinderDoc),
    Cone(ConeDoc),
    Torus(TorusDoc),
    Paraboloid(ParaboloidDoc),
    Asphere(AsphereDoc),
    Helicoid(HelicoidDoc),
    Extrusion(ExtrusionDoc),
    Revolution(RevolutionDoc),
    Nurbs(NurbsDoc),
    /// A custom surface: written by name, not read back.
    Custom(CustomDoc),
}

/// The surface types of the format, by their `type` names.
pub(super) const TYPES: [&str; 11] = [
    PlaneDoc::TYPE,
    SphereDoc::TYPE,
    CylinderDoc::TYPE,
    ConeDoc::TYPE,
    TorusDoc::TYPE,
    ParaboloidDoc::TYPE,
    AsphereDoc::TYPE,
    HelicoidDoc::TYPE,
    ExtrusionDoc::TYPE,
    RevolutionDoc::TYPE,
    NurbsDoc::TYPE,
];

/// The `type` name of a surface object of the format: the one place each name is spelled,
/// for the reader's dispatch and the writer's tag.
pub(super) trait Tagged {
    /// The value of the object's `type` field.
    const TYPE: &'static str;
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PlaneDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) origin: V3,
    pub(super) normal: V3,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
}

impl Tagged for PlaneDoc {
    const TYPE: &'static str = "plane";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SphereDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) center: V3,
    pub(super) radius: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) axis: Option<V3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
}

impl Tagged for SphereDoc {
    const TYPE: &'static str = "sphere";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CylinderDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) origin: V3,
    pub(super) axis: V3,
    pub(super) radius: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
}

impl Tagged for CylinderDoc {
    const TYPE: &'static str = "cylinder";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ConeDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) apex: V3,
    pub(super) axis: V3,
    pub(super) half_angle_deg: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
}

impl Tagged for ConeDoc {
    const TYPE: &'static str = "cone";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TorusDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) center: V3,
    pub(super) axis: V3,
    pub(super) major_radius: f64,
    pub(super) minor_radius: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
}

impl Tagged for TorusDoc {
    const TYPE: &'static str = "torus";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ParaboloidDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) vertex: V3,
    pub(super) axis: V3,
    pub(super) p: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
}

impl Tagged for ParaboloidDoc {
    const TYPE: &'static str = "paraboloid";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AsphereDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) vertex: V3,
    pub(super) axis: V3,
    pub(super) radius: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) conic: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) coefficients: Option<Vec<f64>>,
    pub(super) semi_aperture: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
}

impl Tagged for AsphereDoc {
    const TYPE: &'static str = "asphere";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct HelicoidDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) origin: V3,
    pub(super) axis: V3,
    pub(super) pitch: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
}

impl Tagged for HelicoidDoc {
    const TYPE: &'static str = "helicoid";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ExtrusionDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) origin: V3,
    pub(super) direction: V3,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
    pub(super) curve: CurveDoc,
}

impl Tagged for ExtrusionDoc {
    const TYPE: &'static str = "extrusion";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RevolutionDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) origin: V3,
    pub(super) axis: V3,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) x_axis: Option<V3>,
    pub(super) profile: CurveDoc,
}

impl Tagged for RevolutionDoc {
    const TYPE: &'static str = "revolution";
}

#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct NurbsDoc {
    #[serde(rename = "type")]
    pub(super) kind: String,
    pub(super) degree_u: usize,
    pub(super) degree_v: usize,
    pub(super) knots_u: Vec<f64>,
    pub(super) knots_v: Vec<f64>,
    pub(super) control_points: Vec<Vec<V3>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) weights: Option<Vec<Vec<f64>>>,
}

impl Tagged for NurbsDoc {
    const TYPE: &'static str = "nurbs";
}

/// A custom surface ([`crate::CustomSurface`]), written as its name.
#[derive(Serialize)]
pub(super) struct CustomDoc {
    #[serde(rename = "type")]
    pub(super) kind: &'static str,
    pub(super) name: String,
}

/// The `boundary` object of a face (see [`super::boundary`]).
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BoundaryDoc {
    pub(super) loops: Vec<LoopDoc>,
}

/// One loop of a `boundary`.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LoopDoc {
    pub(super) outer: bool,
    pub(super) edges: Vec<EdgeDoc>,
    pub(super) uv: Vec<[f64; 2]>,
    /// The largest gap (mm) between an edge's end and the next edge's start that the loop is
    /// closed across (a STEP file's loops close at shared vertices within its tolerance);
    /// without it the edges must meet to 1e-6.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) closure: Option<f64>,
}

/// One edge of a loop.
#[derive(Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub(super) enum EdgeDoc {
    Segment {
        from: V3,
        to: V3,
    },
    Arc {
        center: V3,
        x_axis: V3,
        y_axis: V3,
        radius: f64,
        t0: f64,
        t1: f64,
    },
    Ellipse {
        center: V3,
        x_axis: V3,
        y_axis: V3,
        a: f64,
        b: f64,
        t0: f64,
        t1: f64,
    },
    Nurbs {
        degree: usize,
        knots: Vec<f64>,
        control_points: Vec<V3>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        weights: Option<Vec<f64>>,
        t0: f64,
        t1: f64,
    },
}
