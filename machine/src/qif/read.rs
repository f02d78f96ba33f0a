//! Reading a results document back (a QIF file `cas` wrote, or any with the same parts): the
//! pose, the verdict, the measured characteristics with their tolerances, and the measured
//! point sets. Every number is read with Rust's correctly rounded parser, so the values `cas`
//! wrote come back to the last bit.

use super::error::QifError;
use lie::{SE3, SO3};
use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node};
use std::collections::{BTreeMap, HashMap};

/// A characteristic measurement with what defines it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MeasuredCharacteristic {
    /// The QIF type prefix (`Flatness`, `Position`, `SurfaceProfile`, `Diameter`, …).
    pub kind: String,
    /// The characteristic item's name (for `cas`: the control's or size check's id).
    pub name: String,
    /// The measured value.
    pub value: Option<f64>,
    /// The bonus tolerance, when written.
    pub bonus: Option<f64>,
    /// The smallest and largest measured value, when written.
    pub min: Option<f64>,
    /// The largest measured value, when written.
    pub max: Option<f64>,
    /// The status (`PASS`, `FAIL`, …).
    pub status: String,
    /// The definition's tolerance value (geometric characteristics).
    pub tolerance: Option<f64>,
    /// The numeric attributes of the measurement by name (`cas.size`, `cas.least_squares`, …).
    pub values: BTreeMap<String, f64>,
    /// The text attributes of the measurement by name (`cas.status`, `cas.note`).
    pub texts: BTreeMap<String, String>,
}

/// A measured point set: its points and, when written, their deviations.
pub type PointSet = (Vec<Vector3<f64>>, Option<Vec<f64>>);

/// What a results document says.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct QifResults {
    /// The actual transform (model → machine), when there is one.
    pub pose: Option<SE3<f64>>,
    /// The inspection status (`PASS`, `FAIL`, `NOT_CALCULATED`, …).
    pub status: String,
    /// The characteristic measurements in document order.
    pub characteristics: Vec<MeasuredCharacteristic>,
    /// The measured point sets by id, each with its points and deviations (if any).
    pub point_sets: BTreeMap<u64, PointSet>,
    /// The attributes of the measurement results (`cas.status`, `cas.algorithm`, …).
    pub attributes: BTreeMap<String, String>,
}

/// The line of a node.
fn line(doc: &Document<'_>, n: Node<'_, '_>) -> u32 {
    doc.text_pos_at(n.range().start).row
}

/// For every element QIF 3.0 declares, the elements it may contain (its types' content
/// models, substitution groups included; `*` for a wildcard), from the schema by
/// `tests/qif/children.py`; the test `cli_qif` checks its names against the schema.
const CHILDREN: &str = include_str!("children.txt");

/// The elements QIF declares, each with the sorted names it may contain.
fn children() -> &'static std::collections::HashMap<&'static str, Vec<&'static str>> {
    static MAP: std::sync::OnceLock<std::collections::HashMap<&'static str, Vec<&'static str>>> =
        std::sync::OnceLock::new();
    MAP.get_or_init(|| {
        CHILDREN
            .lines()
            .filter_map(|l| {
                let mut w = l.split(' ');
                let name = w.next()?;
                let mut kids: Vec<&str> = w.collect();
                kids.sort_unstable();
                Some((name, kids))
            })
            .collect()
    })
}

/// Why `name` cannot stand under `parent` (None: it can).
fn misplaced(name: &str, parent: Option<&str>) -> Option<String> {
    let map = children();
    if !map.contains_key(name) {
        return Some(
            "is not an element of QIF 3.0 (misspelled? the schema declares no element of this name)"
                .into(),
        );
    }
    let parent = parent?;
    let kids = map.get(parent)?;
    if kids.binary_search(&name).is_ok() || kids.binary_search(&"*").is_ok() {
        None
    } else {
        Some(format!(
            "cannot stand inside <{parent}> (QIF 3.0's {parent} holds no {name}: misplaced?)"
        ))
    }
}

/// The QIF namespace.
const QIF: &str = "http://qifstandards.org/xsd/qif3";

/// Parses a document's XML; the error names the line and column.
pub(super) fn parse<'i>(text: &'i str, file: &str) -> Result<Document<'i>, QifError> {
    Document::parse(text.trim_start_matches('\u{feff}'))
        .map_err(|e| QifError::new(e.pos().row, file, format!("not well-formed XML: {e}")))
}

/// A parsed QIF document with its elements by id.
pub(super) struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
    by_id: HashMap<u64, Node<'a, 'i>>,
}

impl<'a, 'i> Reader<'a, 'i> {
    /// The reader of `doc`: its root must be `QIFDocument`, its ids unique positive integers.
    pub(super) fn new(doc: &'a Document<'i>) -> Result<Self, QifError> {
        let mut r = Self {
            doc,
            by_id: HashMap::new(),
        };
        let root = doc.root_element();
        if root.tag_name().name() != "QIFDocument" {
            return Err(r.fail(
                root,
                "the root element is not <QIFDocument>: this is not a QIF 3.0 file",
            ));
        }
        for n in root.descendants().filter(|n| n.is_element()) {
            // A misspelled or misplaced element is an error, not something passed over.
            let ns = n.tag_name().namespace();
            if ns.is_none() || ns == Some(QIF) {
                let parent = n
                    .parent_element()
                    .filter(|p| matches!(p.tag_name().namespace(), None | Some(QIF)))
                    .map(|p| p.tag_name().name());
                if let Some(why) = misplaced(n.tag_name().name(), parent) {
                    return Err(r.fail(n, why));
                }
            }
            if let Some(v) = n.attribute("id") {
                let id = v.parse().map_err(|_| {
                    r.fail(n, format!("id '{v}' is not a QIF id (a positive integer)"))
                })?;
                if r.by_id.insert(id, n).is_some() {
                    return Err(r.fail(n, format!("id {id} is used twice")));
                }
            }
        }
        Ok(r)
    }

    /// The root element.
    pub(super) fn root(&self) -> Node<'a, 'i> {
        self.doc.root_element()
    }

    /// The element with `id` (referred to from `from`).
    pub(super) fn find(&self, from: Node<'a, 'i>, id: u64) -> Result<Node<'a, 'i>, QifError> {
        self.by_id.get(&id).copied().ok_or_else(|| {
            self.fail(
                from,
                format!("refers to id {id}, which the document does not have"),
            )
        })
    }

    /// The element that the child `<tag>` of `n` refers to.
    pub(super) fn follow(&self, n: Node<'a, 'i>, tag: &str) -> Result<Node<'a, 'i>, QifError> {
        let c = self.need(n, tag)?;
        self.find(c, self.id(c)?)
    }

    /// The ids listed in the child `<tag>` of `n` (`<tag n="k"><Id>…</Id>…</tag>`), none when
    /// it is absent.
    pub(super) fn id_list(&self, n: Node<'a, 'i>, tag: &str) -> Result<Vec<u64>, QifError> {
        match self.child(n, tag) {
            None => Ok(Vec::new()),
            Some(l) => l
                .children()
                .filter(|c| c.is_element())
                .map(|c| self.id(c))
                .collect(),
        }
    }

    /// The document's elements named `tag`, in document order.
    pub(super) fn all(&self, tag: &'static str) -> impl Iterator<Item = Node<'a, 'i>> + '_ {
        self.root()
            .descendants()
            .filter(move |n| n.is_element() && n.tag_name().name() == tag)
    }

    pub(super) fn fail(&self, n: Node<'a, 'i>, message: impl Into<String>) -> QifError {
        QifError::new(line(self.doc, n), n.tag_name().name(), message)
    }

    pub(super) fn child(&self, n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
        n.children()
            .find(|c| c.is_element() && c.tag_name().name() == tag)
    }

    pub(super) fn need(&self, n: Node<'a, 'i>, tag: &str) -> Result<Node<'a, 'i>, QifError> {
        self.child(n, tag).ok_or_else(|| {
            self.fail(
                n,
                format!("has no <{tag}> (the QIF 3.0 schema requires one)"),
            )
        })
    }

    pub(super) fn text(&self, n: Node<'a, 'i>) -> &'a str {
        n.text().unwrap_or("").trim()
    }

    pub(super) fn number(&self, n: Node<'a, 'i>) -> Result<f64, QifError> {
        let t = self.text(n);
        t.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.fail(n, format!("'{t}' is not a finite number")))
    }

    pub(super) fn numbers(&self, n: Node<'a, 'i>) -> Result<Vec<f64>, QifError> {
        self.text(n)
            .split_ascii_whitespace()
            .map(|t| {
                t.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| self.fail(n, format!("'{t}' is not a finite number")))
            })
            .collect()
    }

    pub(super) fn vector(&self, n: Node<'a, 'i>) -> Result<Vector3<f64>, QifError> {
        match self.numbers(n)?.as_slice() {
            [a, b, c] => Ok(Vector3::new(*a, *b, *c)),
            v => Err(self.fail(
                n,
                format!("has {} numbers; a point or direction has 3", v.len()),
            )),
        }
    }

    pub(super) fn id(&self, n: Node<'a, 'i>) -> Result<u64, QifError> {
        let t = self.text(n);
        t.parse()
            .map_err(|_| self.fail(n, format!("'{t}' is not a QIF id (a positive integer)")))
    }

    pub(super) fn optional(&self, n: Node<'a, 'i>, tag: &str) -> Result<Option<f64>, QifError> {
        self.child(n, tag).map(|c| self.number(c)).transpose()
    }
}

/// Reads a QIF results document. `file` names it in errors. Errors: text that is not XML
/// (the line and column), a root that is not `QIFDocument`, a required part missing, a number
/// that is not finite, a reference to an id the document does not have.
pub fn read_results(text: &str, file: &str) -> Result<QifResults, QifError> {
    let doc = parse(text, file)?;
    let r = Reader::new(&doc)?;
    let root = r.root();
    let results = root
        .descendants()
        .find(|n| n.has_tag_name(("http://qifstandards.org/xsd/qif3", "MeasurementResults")))
        .or_else(|| {
            root.descendants()
                .find(|n| n.tag_name().name() == "MeasurementResults")
        })
        .ok_or_else(|| r.fail(root, "has no <MeasurementResults>: not a results document"))?;
    let status = r
        .text(r.need(r.need(results, "InspectionStatus")?, "InspectionStatusEnum")?)
        .to_string();
    let attributes = |n: Node<'_, '_>| {
        let mut texts = BTreeMap::new();
        let mut values = BTreeMap::new();
        if let Some(a) = r.child(n, "Attributes") {
            for c in a.children().filter(|c| c.is_element()) {
                let (Some(k), Some(v)) = (c.attribute("name"), c.attribute("value")) else {
                    continue;
                };
                if c.tag_name().name() == "AttributeD1" {
                    let x = v
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| {
                            r.fail(c, format!("attribute {k}: '{v}' is not a finite number"))
                        })?;
                    values.insert(k.to_string(), x);
                } else {
                    texts.insert(k.to_string(), v.to_string());
                }
            }
        }
        Ok::<_, QifError>((values, texts))
    };
    let pose = match r
        .child(results, "ActualTransforms")
        .and_then(|t| r.child(t, "Transform"))
    {
        None => None,
        Some(t) => {
            let rot = r.need(t, "Rotation")?;
            let mut m = Matrix3::zeros();
            for (k, tag) in ["XDirection", "YDirection", "ZDirection"]
                .iter()
                .enumerate()
            {
                let c = r.vector(r.need(rot, tag)?)?;
                m.set_column(k, &c);
            }
            let p = r.vector(r.need(t, "Origin")?)?;
            Some(SE3::from_parts(SO3::from_matrix_unchecked(m), p))
        }
    };
    let mut characteristics = Vec::new();
    if let Some(list) = r
        .child(results, "MeasuredCharacteristics")
        .and_then(|m| r.child(m, "CharacteristicMeasurements"))
    {
        for m in list.children().filter(|c| c.is_element()) {
            let tag = m.tag_name().name();
            let kind = tag
                .strip_suffix("CharacteristicMeasurement")
                .unwrap_or(tag)
                .to_string();
            let item = r.follow(m, "CharacteristicItemId")?;
            let name = r
                .child(item, "Name")
                .map(|n| r.text(n).to_string())
                .unwrap_or_default();
            let nominal = r.follow(item, "CharacteristicNominalId")?;
            let definition = r.follow(nominal, "CharacteristicDefinitionId")?;
            let (values, texts) = attributes(m)?;
            let st = r.need(m, "Status")?;
            characteristics.push(MeasuredCharacteristic {
                kind,
                name,
                value: r.optional(m, "Value")?,
                bonus: r.optional(m, "Bonus")?,
                min: r.optional(m, "MinValue")?,
                max: r.optional(m, "MaxValue")?,
                status: r
                    .child(st, "CharacteristicStatusEnum")
                    .or_else(|| r.child(st, "OtherCharacteristicStatus"))
                    .map(|s| r.text(s).to_string())
                    .unwrap_or_default(),
                tolerance: r.optional(definition, "ToleranceValue")?,
                values,
                texts,
            });
        }
    }
    let mut point_sets = BTreeMap::new();
    if let Some(sets) = r.child(results, "MeasuredPointSets") {
        for s in sets.children().filter(|c| c.is_element()) {
            let id = s
                .attribute("id")
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| r.fail(s, "has no id"))?;
            let pn = r.need(s, "Points")?;
            let xyz = r.numbers(pn)?;
            if xyz.len() % 3 != 0 {
                return Err(r.fail(
                    pn,
                    format!("has {} numbers, not a multiple of 3", xyz.len()),
                ));
            }
            let points: Vec<Vector3<f64>> = xyz
                .chunks_exact(3)
                .map(|c| Vector3::new(c[0], c[1], c[2]))
                .collect();
            let count: Option<usize> = s.attribute("count").and_then(|c| c.parse().ok());
            if count != Some(points.len()) {
                return Err(r.fail(
                    s,
                    format!(
                        "count says {:?} points but <Points> has {}",
                        count,
                        points.len()
                    ),
                ));
            }
            let deviations = r.child(s, "Deviations").map(|d| r.numbers(d)).transpose()?;
            point_sets.insert(id, (points, deviations));
        }
    }
    let (_, attrs) = attributes(results)?;
    Ok(QifResults {
        pose,
        status,
        characteristics,
        point_sets,
        attributes: attrs,
    })
}
