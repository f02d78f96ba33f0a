//! The features of a document: the faces inspected together (one face, or the faces a control
//! or datum names), their nominal geometry from the model, their points and the measured
//! actual (a least-squares fit of the points); or, for `cas fit`, the fitted element alone.

use super::xml::Xml;
use nalgebra::Vector3;
use tolerance::elements::{fit, Element, ElementKind, FitMethod};
use tolerance::gdt::Nominal;

/// The ids of a feature's four QIF aspects and of its point set (0: not written).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct FeatureIds {
    pub definition: u64,
    pub nominal: u64,
    pub item: u64,
    pub measurement: u64,
    pub points: u64,
}

/// The nominal of a conical face: its axis (the point at the middle of the face's height),
/// the half-angle, the diameter at that point, and whether it is a hole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ConeNominal {
    pub point: Vector3<f64>,
    pub direction: Vector3<f64>,
    pub half_angle: f64,
    pub diameter: f64,
    pub internal: bool,
}

impl ConeNominal {
    /// The nominal of `face` when it is a cone.
    pub fn of(face: &surfaces::Face) -> Option<Self> {
        let surfaces::AnySurface::Cone(c) = face.surface() else {
            return None;
        };
        let g = face.placement();
        let d = face.domain();
        let (u, v) = (d.u.middle(), d.v.middle());
        let apex = g.act_point(&Vector3::zeros());
        let mut direction = g.act_vector(&Vector3::z());
        let p = face.point(u, v);
        let mut h = (p - apex).dot(&direction);
        // The axis points toward the wider end, as the cone's fitted element does.
        if h < 0.0 {
            direction = -direction;
            h = -h;
        }
        let point = apex + direction * h;
        let n = face.outward_normal(u, v)?;
        Some(Self {
            point,
            direction,
            half_angle: c.half_angle(),
            diameter: 2.0 * (p - point).norm(),
            internal: n.dot(&(p - point)) < 0.0,
        })
    }
}

/// One feature of the document.
pub(super) struct Feature {
    /// Its name (`FeatureName`): the face ids joined by `+`, or the element's kind.
    pub name: String,
    /// The model faces (indices), empty for a fitted element without a model.
    pub faces: Vec<usize>,
    /// The nominal geometry (None without a model).
    pub nominal: Option<Nominal>,
    /// A cone's nominal (the model's `Nominal` has no cones: it is `Other` then).
    pub cone: Option<ConeNominal>,
    /// The measured points, model frame.
    pub points: Vec<Vector3<f64>>,
    /// Their signed deviations, when the run computed them.
    pub deviations: Option<Vec<f64>>,
    /// The measured actual and its form error (the fit's largest minus smallest residual).
    pub actual: Option<(Element, f64)>,
    /// The ids.
    pub ids: FeatureIds,
}

/// The QIF feature type of a nominal.
fn nominal_type(n: &Nominal) -> &'static str {
    match n {
        Nominal::Plane { .. } => "Plane",
        Nominal::Axis { .. } => "Cylinder",
        Nominal::Point { .. } => "Sphere",
        _ => "OtherSurface",
    }
}

/// The QIF feature type of a fitted element.
fn element_type(e: &Element) -> &'static str {
    match e {
        Element::Line2 { .. } | Element::Line3 { .. } => "Line",
        Element::Plane { .. } => "Plane",
        Element::Circle { .. } => "Circle",
        Element::Sphere { .. } => "Sphere",
        Element::Cylinder { .. } => "Cylinder",
        Element::Cone { .. } => "Cone",
        Element::Torus { .. } => "Torus",
        _ => "OtherSurface",
    }
}

impl Feature {
    /// The QIF type name (`Plane`, `Cylinder`, …).
    pub fn qif_type(&self) -> &'static str {
        if self.cone.is_some() {
            return "Cone";
        }
        match (&self.nominal, &self.actual) {
            (Some(n), _) => nominal_type(n),
            (None, Some((e, _))) => element_type(e),
            (None, None) => "OtherSurface",
        }
    }

    /// A feature of the model on `faces` with its points: the actual is the least-squares
    /// element of the nominal's kind (none for other surfaces, or when the points do not
    /// determine it).
    pub fn of_faces(
        name: String,
        faces: Vec<usize>,
        (nominal, cone): (Nominal, Option<ConeNominal>),
        points: Vec<Vector3<f64>>,
        deviations: Option<Vec<f64>>,
    ) -> Self {
        let kind = match nominal {
            Nominal::Plane { .. } => Some(ElementKind::Plane),
            Nominal::Axis { .. } => Some(ElementKind::Cylinder),
            Nominal::Point { .. } => Some(ElementKind::Sphere),
            _ if cone.is_some() => Some(ElementKind::Cone),
            _ => None,
        };
        let actual = kind
            .and_then(|k| fit(k, &points, FitMethod::LeastSquares).ok())
            .filter(|f| f.status.is_converged() && f.form_error.is_finite())
            .map(|f| (f.element, f.form_error));
        Self {
            name,
            faces,
            nominal: Some(nominal),
            cone,
            points,
            deviations,
            actual,
            ids: FeatureIds::default(),
        }
    }

    /// `FeatureDefinitions` entry.
    pub fn write_definition(&self, x: &mut Xml) {
        let Some(n) = &self.nominal else { return };
        if let Some(c) = &self.cone {
            x.open(
                "ConeFeatureDefinition",
                &[("id", self.ids.definition.to_string())],
            );
            x.leaf(
                "InternalExternal",
                if c.internal { "INTERNAL" } else { "EXTERNAL" },
            );
            x.leaf_num("Diameter", c.diameter);
            x.leaf_num("HalfAngle", c.half_angle.to_degrees());
            x.close();
            return;
        }
        let tag = match n {
            Nominal::Plane { .. } => "PlaneFeatureDefinition",
            Nominal::Axis { .. } => "CylinderFeatureDefinition",
            Nominal::Point { .. } => "SphereFeatureDefinition",
            _ => "OtherSurfaceFeatureDefinition",
        };
        x.open(tag, &[("id", self.ids.definition.to_string())]);
        match *n {
            Nominal::Axis {
                radius, internal, ..
            }
            | Nominal::Point {
                radius, internal, ..
            } => {
                x.leaf(
                    "InternalExternal",
                    if internal { "INTERNAL" } else { "EXTERNAL" },
                );
                x.leaf_num("Diameter", 2.0 * radius);
            }
            _ => {}
        }
        x.close();
    }

    /// `FeatureNominals` entry; `entities` gives the QIF id of each model face's entity.
    pub fn write_nominal(&self, x: &mut Xml, entities: &dyn Fn(usize) -> u64) {
        let Some(n) = &self.nominal else { return };
        let tag = match (n, &self.cone) {
            (_, Some(_)) => "ConeFeatureNominal",
            (Nominal::Plane { .. }, _) => "PlaneFeatureNominal",
            (Nominal::Axis { .. }, _) => "CylinderFeatureNominal",
            (Nominal::Point { .. }, _) => "SphereFeatureNominal",
            _ => "OtherSurfaceFeatureNominal",
        };
        x.open(tag, &[("id", self.ids.nominal.to_string())]);
        x.leaf("Name", &self.name);
        x.leaf("FeatureDefinitionId", &self.ids.definition.to_string());
        ids(
            x,
            "EntityExternalIds",
            self.faces.iter().map(|&f| entities(f)),
        );
        match n {
            Nominal::Plane { point, normal } => {
                x.leaf_vec("Location", point);
                x.leaf_vec("Normal", normal);
            }
            Nominal::Axis {
                point, direction, ..
            } => {
                x.open("Axis", &[]);
                x.leaf_vec("AxisPoint", point);
                x.leaf_vec("Direction", direction);
                x.close();
            }
            Nominal::Point { center, .. } => x.leaf_vec("Location", center),
            _ => {
                if let Some(c) = &self.cone {
                    x.open("Axis", &[]);
                    x.leaf_vec("AxisPoint", &c.point);
                    x.leaf_vec("Direction", &c.direction);
                    x.close();
                }
            }
        }
        x.close();
    }

    /// `FeatureItems` entry.
    pub fn write_item(&self, x: &mut Xml) {
        if self.nominal.is_none() {
            return;
        }
        let tag = match self.qif_type() {
            "Plane" => "PlaneFeatureItem",
            "Cylinder" => "CylinderFeatureItem",
            "Sphere" => "SphereFeatureItem",
            "Cone" => "ConeFeatureItem",
            _ => "OtherSurfaceFeatureItem",
        };
        x.open(tag, &[("id", self.ids.item.to_string())]);
        x.leaf("FeatureNominalId", &self.ids.nominal.to_string());
        x.leaf("FeatureName", &self.name);
        x.open("DeterminationMode", &[]);
        x.empty("Checked");
        x.close();
        x.close();
    }

    /// `MeasuredFeatures` entry: the actual and the reference to the point set.
    pub fn write_measurement(&self, x: &mut Xml) {
        let tag = match self.qif_type() {
            "Plane" => "PlaneFeatureMeasurement",
            "Cylinder" => "CylinderFeatureMeasurement",
            "Sphere" => "SphereFeatureMeasurement",
            "Circle" => "CircleFeatureMeasurement",
            "Line" => "LineFeatureMeasurement",
            "Cone" => "ConeFeatureMeasurement",
            "Torus" => "TorusFeatureMeasurement",
            _ => "OtherSurfaceFeatureMeasurement",
        };
        x.open(tag, &[("id", self.ids.measurement.to_string())]);
        if self.nominal.is_some() {
            x.leaf("FeatureItemId", &self.ids.item.to_string());
        }
        x.leaf("FeatureName", &self.name);
        if !self.points.is_empty() {
            x.open("PointList", &[("n", "1".into())]);
            x.leaf("WholePointSetId", &self.ids.points.to_string());
            x.close();
        }
        if let Some((e, form)) = &self.actual {
            write_element(x, e);
            x.leaf_num("Form", *form);
        }
        x.close();
    }

    /// `MeasuredPointSets` entry (none without points).
    pub fn write_points(&self, x: &mut Xml) {
        if self.points.is_empty() {
            return;
        }
        x.open(
            "MeasuredPointSet",
            &[
                ("id", self.ids.points.to_string()),
                ("count", self.points.len().to_string()),
            ],
        );
        let text = x.nums(self.points.iter().flat_map(|p| [p.x, p.y, p.z]), "a point");
        x.leaf("Points", &text);
        // Surface points: probed points are stylus-compensated before they reach a fit, and a
        // scan's points are surface points.
        x.leaf("Compensated", "true");
        if let Some(d) = &self.deviations {
            let text = x.nums(d.iter().copied(), "a deviation");
            x.leaf("Deviations", &text);
        }
        x.close();
    }
}

/// A list of references `<tag n="k"><Id>…</Id>…</tag>` (nothing when empty).
pub(super) fn ids(x: &mut Xml, tag: &str, list: impl IntoIterator<Item = u64>) {
    let list: Vec<u64> = list.into_iter().collect();
    if list.is_empty() {
        return;
    }
    x.open(tag, &[("n", list.len().to_string())]);
    for i in list {
        x.leaf("Id", &i.to_string());
    }
    x.close();
}

/// The measured geometry of an element, in the order of its QIF measurement type.
fn write_element(x: &mut Xml, e: &Element) {
    let axis = |x: &mut Xml, p: &Vector3<f64>, d: &Vector3<f64>| {
        x.open("Axis", &[]);
        x.leaf_vec("AxisPoint", p);
        x.leaf_vec("Direction", d);
        x.close();
    };
    match e {
        Element::Line2 { point, direction } | Element::Line3 { point, direction } => {
            x.leaf_vec("Location", point);
            x.leaf_vec("Direction", direction);
        }
        Element::Plane { point, normal } => {
            x.leaf_vec("Location", point);
            x.leaf_vec("Normal", normal);
        }
        Element::Circle {
            center,
            normal,
            radius,
        } => {
            x.leaf_vec("Location", center);
            x.leaf_vec("Normal", normal);
            x.leaf_num("Diameter", 2.0 * radius);
        }
        Element::Sphere { center, radius } => {
            x.leaf_vec("Location", center);
            x.leaf_num("Diameter", 2.0 * radius);
        }
        Element::Cylinder {
            point,
            direction,
            radius,
        } => {
            axis(x, point, direction);
            x.leaf_num("Diameter", 2.0 * radius);
        }
        Element::Cone {
            point,
            direction,
            half_angle,
            distance,
        } => {
            axis(x, point, direction);
            // The diameter at the axis point: the radius there is s / cos φ.
            x.leaf_num("Diameter", 2.0 * distance / half_angle.cos());
            x.leaf_num("HalfAngle", half_angle.to_degrees());
        }
        Element::Torus {
            center,
            normal,
            major_radius,
            minor_radius,
        } => {
            x.leaf_vec("Location", center);
            x.leaf_vec("AxisVector", normal);
            x.leaf_num("MinorDiameter", 2.0 * minor_radius);
            x.leaf_num("MajorDiameter", 2.0 * major_radius);
        }
        _ => {}
    }
}
