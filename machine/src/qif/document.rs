//! The document: what a run gives ([`Inspection`]), planned into features and characteristics
//! with their ids, then written in the schema's order.

use super::characteristics::{qif_name, Characteristic, CharacteristicIds, Limits, Zone};
use super::error::QifError;
use super::features::{ids, ConeNominal, Feature};
use super::xml::Xml;
use lie::SE3;
use nalgebra::Vector3;
use std::collections::BTreeMap;
use surfaces::Model;
use tolerance::elements::{ElementFit, ElementKind};
use tolerance::gdt::{Characteristic as Kind, DatumRef, GdtResult, Nominal, Spec};

/// A face's profile tolerance and its measured zone (`cas deviations`).
struct FaceZone {
    face: usize,
    tolerance: f64,
    zone: f64,
    pass: bool,
}

/// What a run gives a QIF document: the model and its file, the measured points (machine
/// frame) with their faces, the pose, and the results (a GD&T evaluation, face tolerances,
/// element fits). Built with the `with_*` methods, written by [`write()`].
pub struct Inspection<'a> {
    command: String,
    model: Option<(&'a Model, String)>,
    points: Vec<Vector3<f64>>,
    faces: Vec<Option<usize>>,
    in_model_frame: bool,
    deviations: Option<Vec<f64>>,
    pose: Option<SE3<f64>>,
    attributes: Vec<(String, String)>,
    gdt: Option<(&'a Spec, &'a GdtResult)>,
    zones: Vec<FaceZone>,
    elements: Vec<(ElementKind, &'a ElementFit, Vec<Vector3<f64>>)>,
}

impl<'a> Inspection<'a> {
    /// An inspection made by `command` (written in the header, e.g. `cas gdt`).
    pub fn new(command: &str) -> Self {
        Self {
            command: command.into(),
            model: None,
            points: Vec::new(),
            faces: Vec::new(),
            in_model_frame: false,
            deviations: None,
            pose: None,
            attributes: Vec::new(),
            gdt: None,
            zones: Vec::new(),
            elements: Vec::new(),
        }
    }

    /// The model and the file it was read from (written as the product's digital model).
    pub fn with_model(mut self, model: &'a Model, file: &str) -> Self {
        self.model = Some((model, file.into()));
        self
    }

    /// The measured points (machine frame) and the model face (index) of each, if known.
    /// Points without a face belong to no feature.
    pub fn with_points(mut self, points: Vec<Vector3<f64>>, faces: Vec<Option<usize>>) -> Self {
        self.points = points;
        self.faces = faces;
        self
    }

    /// The points already in the model frame (not mapped by the pose), with their faces.
    pub fn with_model_frame_points(
        mut self,
        points: Vec<Vector3<f64>>,
        faces: Vec<Option<usize>>,
    ) -> Self {
        self.points = points;
        self.faces = faces;
        self.in_model_frame = true;
        self
    }

    /// The signed deviation of each point (in the order of [`Inspection::with_points`]).
    pub fn with_deviations(mut self, deviations: Vec<f64>) -> Self {
        self.deviations = Some(deviations);
        self
    }

    /// The pose g (model → machine): the localization, or the datum reference frame.
    pub fn with_pose(mut self, pose: SE3<f64>) -> Self {
        self.pose = Some(pose);
        self
    }

    /// A fact of the run (its status, algorithm, iterations), written as an attribute
    /// `cas.<name>` of the measurement results.
    pub fn with_attribute(mut self, name: &str, value: impl ToString) -> Self {
        self.attributes.push((name.into(), value.to_string()));
        self
    }

    /// A GD&T evaluation and its specification: every datum, control and size check.
    pub fn with_gdt(mut self, spec: &'a Spec, result: &'a GdtResult) -> Self {
        self.gdt = Some((spec, result));
        self
    }

    /// A face's profile tolerance, the measured zone and whether it is within.
    pub fn with_face_tolerance(
        mut self,
        face: usize,
        tolerance: f64,
        zone: f64,
        pass: bool,
    ) -> Self {
        self.zones.push(FaceZone {
            face,
            tolerance,
            zone,
            pass,
        });
        self
    }

    /// A fitted element and its points.
    pub fn with_element(
        mut self,
        kind: ElementKind,
        fit: &'a ElementFit,
        points: Vec<Vector3<f64>>,
    ) -> Self {
        self.elements.push((kind, fit, points));
        self
    }
}

/// A sequence of ids.
struct Ids(u64);

impl Ids {
    fn next(&mut self) -> u64 {
        self.0 += 1;
        self.0
    }
}

/// The planned document.
struct Plan {
    features: Vec<Feature>,
    characteristics: Vec<Characteristic>,
    /// Datum label → (definition id, feature index).
    datums: BTreeMap<String, (u64, usize)>,
    /// Datum reference lists (as written) and their frame ids.
    frames: Vec<(Vec<String>, u64)>,
    /// Model face → entity id.
    entities: BTreeMap<usize, u64>,
}

fn err(element: &str, message: impl Into<String>) -> QifError {
    QifError::new(0, element, message)
}

/// The model faces of `ids`.
fn face_indices(model: &Model, faces: &[String], what: &str) -> Result<Vec<usize>, QifError> {
    let mut out: Vec<usize> = faces
        .iter()
        .map(|f| {
            model.face_index(f).ok_or_else(|| {
                err(
                    what,
                    format!("names face '{f}', which the model does not have"),
                )
            })
        })
        .collect::<Result<_, _>>()?;
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// The nominal of a group of faces: the first face's, when every face has the same kind of
/// nominal; otherwise any other surface.
fn group_nominal(model: &Model, faces: &[usize]) -> Nominal {
    let all: Vec<Nominal> = faces
        .iter()
        .map(|&f| Nominal::of(&model.faces()[f]))
        .collect();
    match all.first() {
        Some(first)
            if all
                .iter()
                .all(|n| std::mem::discriminant(n) == std::mem::discriminant(first)) =>
        {
            *first
        }
        _ => Nominal::Other,
    }
}

impl Inspection<'_> {
    /// The feature on `faces` (an index into `features`, added when new).
    fn feature_of(&self, features: &mut Vec<Feature>, faces: Vec<usize>) -> usize {
        if let Some(i) = features.iter().position(|f| f.faces == faces) {
            return i;
        }
        let Some((model, _)) = &self.model else {
            return 0;
        };
        let pose = self.pose.unwrap_or_else(SE3::identity);
        let mut points = Vec::new();
        let mut deviations = Vec::new();
        for (i, y) in self.points.iter().enumerate() {
            if self
                .faces
                .get(i)
                .copied()
                .flatten()
                .is_some_and(|f| faces.contains(&f))
            {
                points.push(if self.in_model_frame {
                    *y
                } else {
                    pose.inverse_act_point(y)
                });
                if let Some(d) = self.deviations.as_ref().and_then(|d| d.get(i)) {
                    deviations.push(*d);
                }
            }
        }
        let name = faces
            .iter()
            .map(|&f| model.faces()[f].id())
            .collect::<Vec<_>>()
            .join("+");
        let deviations =
            (self.deviations.is_some() && deviations.len() == points.len()).then_some(deviations);
        let nominal = group_nominal(model, &faces);
        // A cone (one face, or faces of one cone) where the GD&T nominal sees a free form.
        let cones: Vec<Option<ConeNominal>> = faces
            .iter()
            .map(|&f| ConeNominal::of(&model.faces()[f]))
            .collect();
        let cone = match (nominal, cones.first()) {
            (Nominal::Other, Some(Some(c)))
                if cones.iter().all(|k| {
                    k.is_some_and(|k| {
                        (k.direction - c.direction).norm() < 1e-9
                            && (k.half_angle - c.half_angle).abs() < 1e-12
                            && (k.point - c.point).cross(&c.direction).norm() < 1e-9 * model.size()
                    })
                }) =>
            {
                Some(*c)
            }
            _ => None,
        };
        features.push(Feature::of_faces(
            name,
            faces,
            (nominal, cone),
            points,
            deviations,
        ));
        features.len() - 1
    }

    fn plan(&self) -> Result<Plan, QifError> {
        if self.model.is_none() && (self.gdt.is_some() || !self.zones.is_empty()) {
            return Err(err(
                "Inspection",
                "GD&T results and face tolerances need the model (Inspection::with_model)",
            ));
        }
        let mut features = Vec::new();
        let mut characteristics = Vec::new();
        let mut datums = BTreeMap::new();
        let mut frames: Vec<(Vec<String>, u64)> = Vec::new();
        if let (Some((spec, result)), Some((model, _))) = (&self.gdt, &self.model) {
            for (label, d) in &spec.datums {
                let faces = face_indices(model, &d.faces, &format!("datum {label}"))?;
                let f = self.feature_of(&mut features, faces);
                datums.insert(label.clone(), (0, f));
            }
            for r in &result.controls {
                let c = spec.controls.iter().find(|c| c.id == r.id).ok_or_else(|| {
                    err(
                        "Characteristics",
                        format!("control {} is not in the specification", r.id),
                    )
                })?;
                let what = format!("control {}", c.id);
                let faces = face_indices(model, &c.faces, &what)?;
                let f = self.feature_of(&mut features, faces);
                let frame = if c.datums.is_empty() {
                    None
                } else {
                    Some(match frames.iter().position(|(d, _)| *d == c.datums) {
                        Some(i) => i,
                        None => {
                            frames.push((c.datums.clone(), 0));
                            frames.len() - 1
                        }
                    })
                };
                let nominal = features[f].nominal;
                let zone = match (c.characteristic, nominal) {
                    (Kind::Position, Some(Nominal::Point { .. })) => Zone::Spherical,
                    (
                        Kind::Position
                        | Kind::Parallelism
                        | Kind::Perpendicularity
                        | Kind::Angularity
                        | Kind::Straightness,
                        Some(Nominal::Axis { .. }),
                    ) => Zone::Cylindrical,
                    _ => Zone::Planar,
                };
                let angle = (c.characteristic == Kind::Angularity)
                    .then(|| basic_angle(nominal, c.datums.first(), &datums, &features))
                    .flatten();
                let mut values = Vec::new();
                if let Some(s) = r.size {
                    values.push(("size", s));
                }
                if let Some(u) = r.unshifted_value {
                    values.push(("unshifted_value", u));
                }
                if let Some(s) = r.shift {
                    values.extend([("shift_x", s.x), ("shift_y", s.y), ("shift_z", s.z)]);
                }
                values.push(("worst_deviation", r.worst.deviation));
                let mut texts = vec![("status", r.status.as_str().to_string())];
                if let Some(n) = &r.note {
                    texts.push(("note", n.clone()));
                }
                characteristics.push(Characteristic {
                    qif: qif_name(c.characteristic),
                    name: c.id.clone(),
                    feature: f,
                    limits: Limits::Geometric {
                        tolerance: c.tolerance,
                        modifier: c.modifier,
                        frame,
                        zone,
                        angle,
                        outside: c.zone.map(|z| z.outside),
                    },
                    value: r.value,
                    range: None,
                    bonus: Some(r.bonus),
                    values,
                    texts,
                    pass: r.pass,
                    ids: CharacteristicIds::default(),
                });
            }
            for r in &result.sizes {
                let s = spec.sizes.iter().find(|s| s.id == r.id).ok_or_else(|| {
                    err(
                        "Characteristics",
                        format!("size check {} is not in the specification", r.id),
                    )
                })?;
                let faces = face_indices(model, &s.faces, &format!("size check {}", s.id))?;
                let f = self.feature_of(&mut features, faces);
                let lo = r.mating.min(r.minimum_material);
                let hi = r.mating.max(r.minimum_material);
                characteristics.push(Characteristic {
                    qif: "Diameter",
                    name: s.id.clone(),
                    feature: f,
                    limits: Limits::Size {
                        nominal: s.size.nominal,
                        plus: s.size.plus,
                        minus: s.size.minus,
                    },
                    value: r.mating,
                    range: Some((lo, hi)),
                    bonus: None,
                    values: vec![
                        ("mating", r.mating),
                        ("minimum_material", r.minimum_material),
                        ("least_squares", r.least_squares),
                    ],
                    texts: r.note.iter().map(|n| ("note", n.clone())).collect(),
                    pass: r.pass,
                    ids: CharacteristicIds::default(),
                });
            }
        } else if let Some((model, _)) = &self.model {
            let mut with_points: Vec<usize> = self.faces.iter().flatten().copied().collect();
            with_points.sort_unstable();
            with_points.dedup();
            for f in with_points {
                self.feature_of(&mut features, vec![f]);
            }
            for z in &self.zones {
                let f = self.feature_of(&mut features, vec![z.face]);
                characteristics.push(Characteristic {
                    qif: "SurfaceProfile",
                    name: model.faces()[z.face].id().to_string(),
                    feature: f,
                    limits: Limits::Geometric {
                        tolerance: z.tolerance,
                        modifier: None,
                        frame: None,
                        zone: Zone::Planar,
                        angle: None,
                        outside: None,
                    },
                    value: z.zone,
                    range: None,
                    bonus: None,
                    values: Vec::new(),
                    texts: Vec::new(),
                    pass: z.pass,
                    ids: CharacteristicIds::default(),
                });
            }
        }
        for (kind, fit, points) in &self.elements {
            features.push(Feature {
                name: kind.as_str().to_string(),
                faces: Vec::new(),
                nominal: None,
                cone: None,
                points: points.clone(),
                deviations: Some(fit.residuals.clone()).filter(|r| r.len() == points.len()),
                actual: Some((fit.element, fit.form_error)),
                ids: Default::default(),
            });
        }
        let mut entities = BTreeMap::new();
        for f in &features {
            for &face in &f.faces {
                entities.insert(face, 0);
            }
        }
        Ok(Plan {
            features,
            characteristics,
            datums,
            frames,
            entities,
        })
    }
}

/// The basic angle (degrees) of an angularity control: between the feature's nominal
/// direction (a plane's normal, an axis) and its primary datum's.
fn basic_angle(
    nominal: Option<Nominal>,
    primary: Option<&String>,
    datums: &BTreeMap<String, (u64, usize)>,
    features: &[Feature],
) -> Option<f64> {
    let dir = |n: Option<Nominal>| match n? {
        Nominal::Plane { normal, .. } => Some(normal),
        Nominal::Axis { direction, .. } => Some(direction),
        _ => None,
    };
    let label = DatumRef::parse(primary?).ok()?.label;
    let datum = features[datums.get(&label)?.1].nominal;
    let (a, d) = (dir(nominal)?, dir(datum)?);
    let angle = a.dot(&d).abs().min(1.0).acos().to_degrees();
    // Two planes (normals) or two axes: the angle between the directions; a plane and an
    // axis: its complement.
    let same = matches!(nominal, Some(Nominal::Plane { .. }))
        == matches!(datum, Some(Nominal::Plane { .. }));
    Some(if same { angle } else { 90.0 - angle })
}

/// The model's length unit as QIF names it, with its size in metres when known.
fn length_unit(units: &str) -> (String, Option<f64>) {
    match units.trim().to_ascii_lowercase().as_str() {
        "" | "mm" | "millimetre" | "millimeter" => ("mm".into(), Some(0.001)),
        "in" | "inch" | "inches" => ("inch".into(), Some(0.0254)),
        "m" | "metre" | "meter" => ("m".into(), None),
        "cm" | "centimetre" | "centimeter" => ("cm".into(), Some(0.01)),
        "um" | "µm" | "micrometre" | "micrometer" | "micron" => ("um".into(), Some(1e-6)),
        "ft" | "foot" | "feet" => ("foot".into(), Some(0.3048)),
        _ => (units.trim().to_string(), None),
    }
}

/// A name-based UUID of the text (two FNV-1a hashes), so that the same document has the same
/// `QPId`.
fn uuid_of(text: &str) -> String {
    let fnv = |seed: u64| {
        text.bytes()
            .fold(seed, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100000001b3))
    };
    let (a, b) = (fnv(0xcbf29ce484222325), fnv(0x84222325cbf29ce4));
    // Version 8 (custom), variant 10.
    let a = (a & !0xf000) | 0x8000;
    let b = (b & !(0xc << 60)) | (0x8 << 60);
    format!(
        "{:08x}-{:04x}-{:04x}-{:04x}-{:012x}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// Writes the QIF 3.0 document of an inspection. Errors: a face of the specification the
/// model does not have, a non-finite value among the results.
pub fn write(ins: &Inspection<'_>) -> Result<String, QifError> {
    let mut plan = ins.plan()?;
    // Ids, in a fixed order.
    let mut id = Ids(0);
    let product = ins.model.as_ref().map(|_| {
        let part = id.next();
        let external = id.next();
        let digital = id.next();
        (part, external, digital)
    });
    for v in plan.entities.values_mut() {
        *v = id.next();
    }
    let component = product.map(|_| (id.next(), id.next()));
    for v in plan.datums.values_mut() {
        v.0 = id.next();
    }
    for f in &mut plan.frames {
        f.1 = id.next();
    }
    for f in &mut plan.features {
        if f.nominal.is_some() {
            f.ids.definition = id.next();
            f.ids.nominal = id.next();
            f.ids.item = id.next();
        }
        f.ids.measurement = id.next();
        if !f.points.is_empty() {
            f.ids.points = id.next();
        }
    }
    for c in &mut plan.characteristics {
        c.ids = CharacteristicIds {
            definition: id.next(),
            nominal: id.next(),
            item: id.next(),
            measurement: id.next(),
        };
    }
    let standard = (!plan.characteristics.is_empty()).then(|| id.next());
    let transform = ins.pose.map(|_| id.next());
    let results = id.next();
    let actual = id.next();

    let mut x = Xml::new();
    x.open(
        "QIFDocument",
        &[
            ("xmlns", "http://qifstandards.org/xsd/qif3".into()),
            (
                "xmlns:xsi",
                "http://www.w3.org/2001/XMLSchema-instance".into(),
            ),
            (
                "xsi:schemaLocation",
                "http://qifstandards.org/xsd/qif3 ../QIFApplications/QIFDocument.xsd".into(),
            ),
            ("versionQIF", "3.0.0".into()),
            ("idMax", id.0.to_string()),
        ],
    );
    x.leaf("QPId", "00000000-0000-0000-0000-000000000000");
    x.open("Header", &[]);
    x.open("Application", &[]);
    x.leaf("Name", "cas");
    x.leaf("Organization", "workpiece-localization");
    x.leaf(
        "AddonName",
        &format!("machine {}", env!("CARGO_PKG_VERSION")),
    );
    x.close();
    x.leaf("Description", &ins.command);
    x.close();
    if let Some(sid) = standard {
        // The evaluator reads the controls as ASME Y14.5 does (tolerance::gdt).
        x.open("StandardsDefinitions", &[("n", "1".into())]);
        x.open("Standard", &[("id", sid.to_string())]);
        x.open("Organization", &[]);
        x.leaf("StandardsOrganizationEnum", "ASME");
        x.close();
        x.leaf("Designator", "Y14.5");
        x.close();
        x.close();
    }
    let (unit, factor) = length_unit(ins.model.as_ref().map_or("mm", |(m, _)| m.units()));
    x.open("FileUnits", &[]);
    x.open("PrimaryUnits", &[]);
    x.open("AngularUnit", &[]);
    x.leaf("SIUnitName", "radian");
    x.leaf("UnitName", "degree");
    x.open("UnitConversion", &[]);
    x.leaf_num("Factor", core::f64::consts::PI / 180.0);
    x.close();
    x.close();
    x.open("LinearUnit", &[]);
    x.leaf("SIUnitName", "meter");
    x.leaf("UnitName", &unit);
    if let Some(f) = factor {
        x.open("UnitConversion", &[]);
        x.leaf_num("Factor", f);
        x.close();
    }
    x.close();
    x.close();
    x.close();
    if !plan.datums.is_empty() {
        x.open("DatumDefinitions", &[("n", plan.datums.len().to_string())]);
        for (label, (d, f)) in &plan.datums {
            x.open("DatumDefinition", &[("id", d.to_string())]);
            x.leaf("DatumLabel", label);
            ids(&mut x, "FeatureNominalIds", [plan.features[*f].ids.nominal]);
            x.close();
        }
        x.close();
    }
    if !plan.frames.is_empty() {
        x.open(
            "DatumReferenceFrames",
            &[("n", plan.frames.len().to_string())],
        );
        for (refs, fid) in &plan.frames {
            let precedence = ["PRIMARY", "SECONDARY", "TERTIARY", "QUATERNARY", "QUINARY"];
            if refs.len() > precedence.len() {
                return Err(err(
                    "DatumReferenceFrame",
                    format!(
                        "the datum references {} are more than the 5 a QIF frame holds",
                        refs.join(", ")
                    ),
                ));
            }
            x.open("DatumReferenceFrame", &[("id", fid.to_string())]);
            x.open("Datums", &[("n", refs.len().to_string())]);
            for (r, p) in refs.iter().zip(precedence) {
                let d = DatumRef::parse(r).map_err(|e| err("DatumReferenceFrame", e))?;
                let def = plan.datums.get(&d.label).ok_or_else(|| {
                    err(
                        "DatumReferenceFrame",
                        format!("datum {} is referenced but not defined", d.label),
                    )
                })?;
                x.open("Datum", &[]);
                x.open("SimpleDatum", &[]);
                x.leaf("DatumDefinitionId", &def.0.to_string());
                x.leaf(
                    "MaterialModifier",
                    match d.boundary {
                        Some(tolerance::gdt::Boundary::Mmb) => "MAXIMUM",
                        Some(tolerance::gdt::Boundary::Lmb) => "LEAST",
                        _ => "NONE",
                    },
                );
                x.leaf("ReferencedComponent", "ACTUAL");
                x.close();
                x.open("Precedence", &[]);
                x.leaf("PrecedenceEnum", p);
                x.close();
                x.close();
            }
            x.close();
            x.leaf("Name", &refs.join("|"));
            x.close();
        }
        x.close();
    }
    if let (Some((model, file)), Some((part, external, digital)), Some((comp, path))) =
        (&ins.model, product, component)
    {
        x.open("Product", &[]);
        x.open("PartSet", &[("n", "1".into())]);
        x.open("Part", &[("id", part.to_string())]);
        x.leaf("ModelNumber", model.name());
        ids(
            &mut x,
            "FeatureNominalIds",
            plan.features
                .iter()
                .map(|f| f.ids.nominal)
                .filter(|&i| i > 0),
        );
        ids(
            &mut x,
            "CharacteristicNominalIds",
            plan.characteristics.iter().map(|c| c.ids.nominal),
        );
        ids(
            &mut x,
            "DatumDefinitionIds",
            plan.datums.values().map(|d| d.0),
        );
        ids(
            &mut x,
            "DatumReferenceFrameIds",
            plan.frames.iter().map(|f| f.1),
        );
        x.open(
            "DefinitionExternal",
            &[("n", "1".into()), ("id", external.to_string())],
        );
        x.open("DigitalModel", &[("id", digital.to_string())]);
        x.leaf("Name", model.name());
        x.open("File", &[]);
        x.leaf("Name", file);
        x.open("Format", &[]);
        if crate::io::step::is_step(file) {
            x.leaf("OtherDigitalModelFormat", "STEP (ISO 10303-21)");
        } else {
            x.leaf("OtherDigitalModelFormat", "workpiece model JSON");
        }
        x.close();
        x.close();
        if !plan.entities.is_empty() {
            x.open("Entities", &[("n", plan.entities.len().to_string())]);
            for (&face, &e) in &plan.entities {
                let f = &model.faces()[face];
                x.open("Entity", &[("id", e.to_string())]);
                x.leaf("EntityId", f.id());
                x.leaf("Description", &format!("face {} of {}", f.id(), file));
                x.close();
            }
            x.close();
        }
        x.close();
        x.close();
        x.close();
        x.close();
        x.open("ComponentSet", &[("n", "1".into())]);
        x.open("Component", &[("id", comp.to_string())]);
        x.open("Part", &[]);
        x.leaf("Id", &part.to_string());
        x.close();
        x.close();
        x.close();
        x.open("AsmPaths", &[("n", "1".into())]);
        x.open("AsmPath", &[("id", path.to_string())]);
        ids(&mut x, "ComponentIds", [comp]);
        x.close();
        x.close();
        x.close();
    }
    let modelled: Vec<&Feature> = plan
        .features
        .iter()
        .filter(|f| f.nominal.is_some())
        .collect();
    if !modelled.is_empty() {
        let entity = |f: usize| plan.entities.get(&f).copied().unwrap_or(0);
        x.open("Features", &[]);
        x.open("FeatureDefinitions", &[("n", modelled.len().to_string())]);
        for f in &modelled {
            f.write_definition(&mut x);
        }
        x.close();
        x.open("FeatureNominals", &[("n", modelled.len().to_string())]);
        for f in &modelled {
            f.write_nominal(&mut x, &entity);
        }
        x.close();
        x.open("FeatureItems", &[("n", modelled.len().to_string())]);
        for f in &modelled {
            f.write_item(&mut x);
        }
        x.close();
        x.close();
    }
    if !plan.characteristics.is_empty() {
        let n = plan.characteristics.len().to_string();
        let frame = |i: usize| plan.frames.get(i).map_or(0, |f| f.1);
        x.open("Characteristics", &[]);
        x.leaf("FormalStandardId", &standard.unwrap_or(0).to_string());
        x.open("CharacteristicDefinitions", &[("n", n.clone())]);
        for c in &plan.characteristics {
            c.write_definition(&mut x, &frame);
        }
        x.close();
        x.open("CharacteristicNominals", &[("n", n.clone())]);
        for c in &plan.characteristics {
            c.write_nominal(&mut x, plan.features[c.feature].ids.nominal);
        }
        x.close();
        x.open("CharacteristicItems", &[("n", n)]);
        for c in &plan.characteristics {
            c.write_item(&mut x, plan.features[c.feature].ids.item);
        }
        x.close();
        x.close();
    }
    x.open("Results", &[]);
    x.open("MeasurementResultsSet", &[("n", "1".into())]);
    x.open("MeasurementResults", &[("id", results.to_string())]);
    if !ins.attributes.is_empty() {
        x.open("Attributes", &[("n", ins.attributes.len().to_string())]);
        for (k, v) in &ins.attributes {
            x.leaf_with(
                "AttributeStr",
                &[("name", format!("cas.{k}")), ("value", v.clone())],
                "",
            );
        }
        x.close();
    }
    if !plan.features.is_empty() {
        x.open(
            "MeasuredFeatures",
            &[("n", plan.features.len().to_string())],
        );
        for f in &plan.features {
            f.write_measurement(&mut x);
        }
        x.close();
    }
    let with_points: Vec<&Feature> = plan
        .features
        .iter()
        .filter(|f| !f.points.is_empty())
        .collect();
    if !with_points.is_empty() {
        x.open("MeasuredPointSets", &[("n", with_points.len().to_string())]);
        for f in with_points {
            f.write_points(&mut x);
        }
        x.close();
    }
    if !plan.characteristics.is_empty() {
        x.open("MeasuredCharacteristics", &[]);
        x.open(
            "CharacteristicMeasurements",
            &[("n", plan.characteristics.len().to_string())],
        );
        for c in &plan.characteristics {
            c.write_measurement(&mut x, plan.features[c.feature].ids.measurement);
        }
        x.close();
        x.close();
    }
    if let (Some(g), Some(t)) = (&ins.pose, transform) {
        x.open("ActualTransforms", &[("n", "1".into())]);
        x.open("Transform", &[("id", t.to_string())]);
        let r = g.rotation().matrix();
        x.open("Rotation", &[]);
        for (k, tag) in ["XDirection", "YDirection", "ZDirection"]
            .iter()
            .enumerate()
        {
            let col = Vector3::new(r[(0, k)], r[(1, k)], r[(2, k)]);
            x.leaf_vec(tag, &col);
        }
        x.close();
        x.leaf_vec("Origin", g.translation());
        x.leaf("Name", "model_to_machine");
        x.close();
        x.close();
    }
    let status = if plan.characteristics.is_empty() {
        "NOT_CALCULATED"
    } else if plan.characteristics.iter().all(|c| c.pass) {
        "PASS"
    } else {
        "FAIL"
    };
    x.open("InspectionStatus", &[]);
    x.leaf("InspectionStatusEnum", status);
    x.close();
    ids(&mut x, "ActualComponentIds", [actual]);
    x.close();
    x.close();
    x.open("ActualComponentSets", &[("n", "1".into())]);
    x.open("ActualComponentSet", &[("n", "1".into())]);
    x.open("ActualComponent", &[("id", actual.to_string())]);
    x.open("Status", &[]);
    x.leaf("InspectionStatusEnum", status);
    x.close();
    if let Some((_, path)) = component {
        x.leaf("AsmPathId", &path.to_string());
    }
    x.close();
    x.close();
    x.close();
    x.close();
    let text = x
        .finish()
        .map_err(|what| err("QIFDocument", format!("{what}: a QIF value must be finite")))?;
    let qpid = uuid_of(&text);
    Ok(text.replacen("00000000-0000-0000-0000-000000000000", &qpid, 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_qpid_is_a_uuid_of_the_text() {
        let a = uuid_of("one document");
        assert_eq!(a, uuid_of("one document"));
        assert_ne!(a, uuid_of("another document"));
        let groups: Vec<usize> = a.split('-').map(str::len).collect();
        assert_eq!(groups, [8, 4, 4, 4, 12]);
        assert!(a.chars().all(|c| c == '-' || c.is_ascii_hexdigit()));
    }

    #[test]
    fn face_tolerances_without_a_model_are_an_error() {
        let ins = Inspection::new("cas deviations").with_face_tolerance(0, 0.1, 0.05, true);
        let e = write(&ins).unwrap_err();
        assert!(e.message.contains("need the model"), "{e}");
    }

    #[test]
    fn units_are_named_with_their_size_in_metres() {
        assert_eq!(length_unit("mm"), ("mm".to_string(), Some(0.001)));
        assert_eq!(length_unit("inch"), ("inch".to_string(), Some(0.0254)));
        assert_eq!(length_unit("furlong"), ("furlong".to_string(), None));
    }
}
