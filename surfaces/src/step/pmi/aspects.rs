//! The faces of a shape aspect: the B-rep items its usages identify, and those of its
//! components.
//!
//! A GEOMETRIC_ITEM_SPECIFIC_USAGE (or ITEM_IDENTIFIED_REPRESENTATION_USAGE) names the items of
//! an aspect: ADVANCED_FACEs (the faces), edges (the faces that bound by them), a solid (all
//! its faces), or construction geometry (points, axes: no face). A SHAPE_ASPECT_RELATIONSHIP
//! (and its subtypes) relates a composite aspect to its components, a derived aspect to the
//! features it derives from, a datum feature or datum target to its DATUM, and a
//! FEATURE_FOR_DATUM_TARGET_RELATIONSHIP a feature to the target on it. The faces of an aspect
//! are its own and those of its components, never passing into a datum; a datum's are those of
//! the features and targets related to it; a target's those of the feature it lies on.

use super::super::part21::{Exchange, Instance, Value};
use super::construction::Construction;
use std::collections::{BTreeSet, HashMap, HashSet};

/// The instances of a file with the indexes the PMI needs.
pub(super) struct Graph<'x> {
    pub(super) x: &'x Exchange,
    faces: &'x HashMap<u64, Vec<String>>,
    /// aspect → the items its usages identify.
    items: HashMap<u64, Vec<u64>>,
    /// relating → related, every SHAPE_ASPECT_RELATIONSHIP but the datum-target ones.
    components: HashMap<u64, Vec<u64>>,
    /// related → relating, the same relationships.
    owners: HashMap<u64, Vec<u64>>,
    /// datum target → the feature it lies on (FEATURE_FOR_DATUM_TARGET_RELATIONSHIP).
    target_features: HashMap<u64, Vec<u64>>,
    /// edge → the faces it bounds (imported faces only).
    edge_faces: HashMap<u64, Vec<u64>>,
    /// The faces construction geometry lies on.
    construction: Construction<'x>,
}

/// Whether an instance is a DATUM.
pub(super) fn is_datum(i: &Instance) -> bool {
    i.part("DATUM").is_some()
}

/// Whether an instance is a datum target.
pub(super) fn is_target(i: &Instance) -> bool {
    i.parts
        .iter()
        .any(|e| e.name == "DATUM_TARGET" || e.name == "PLACED_DATUM_TARGET_FEATURE")
}

impl<'x> Graph<'x> {
    pub(super) fn new(
        x: &'x Exchange,
        faces: &'x HashMap<u64, Vec<String>>,
        construction: Construction<'x>,
    ) -> Self {
        let mut g = Self {
            x,
            faces,
            construction,
            items: HashMap::new(),
            components: HashMap::new(),
            owners: HashMap::new(),
            target_features: HashMap::new(),
            edge_faces: HashMap::new(),
        };
        let mut wants_edges = false;
        // A datum target's shape: PROPERTY_DEFINITION → SHAPE_DEFINITION_REPRESENTATION →
        // SHAPE_REPRESENTATION_WITH_PARAMETERS (its placement, width, length).
        let mut property_of: HashMap<u64, u64> = HashMap::new();
        let mut shapes: Vec<(u64, u64)> = Vec::new();
        for (n, i) in &x.instances {
            for e in &i.parts {
                let p = &e.params;
                if e.name == "PROPERTY_DEFINITION" {
                    if let Some(d) = p.get(2).and_then(Value::as_ref_id) {
                        property_of.insert(*n, d);
                    }
                    break;
                }
                if e.name == "SHAPE_DEFINITION_REPRESENTATION" {
                    if let (Some(d), Some(rep)) = (
                        p.first().and_then(Value::as_ref_id),
                        p.get(1).and_then(Value::as_ref_id),
                    ) {
                        shapes.push((d, rep));
                    }
                    break;
                }
                if e.name == "GEOMETRIC_ITEM_SPECIFIC_USAGE"
                    || e.name == "ITEM_IDENTIFIED_REPRESENTATION_USAGE"
                {
                    let (Some(aspect), Some(item)) =
                        (p.get(2).and_then(Value::as_ref_id), p.get(4))
                    else {
                        continue;
                    };
                    let list = g.items.entry(aspect).or_default();
                    collect_refs(item, list);
                    wants_edges |= list.iter().any(|r| {
                        x.instances
                            .get(r)
                            .is_some_and(|i| i.part("EDGE_CURVE").is_some())
                    });
                } else if e.name.ends_with("SHAPE_ASPECT_RELATIONSHIP")
                    || e.name == "SHAPE_ASPECT_DERIVING_RELATIONSHIP"
                    || e.name == "FEATURE_FOR_DATUM_TARGET_RELATIONSHIP"
                {
                    let (Some(a), Some(b)) = (
                        p.get(2).and_then(Value::as_ref_id),
                        p.get(3).and_then(Value::as_ref_id),
                    ) else {
                        continue;
                    };
                    if i.part("FEATURE_FOR_DATUM_TARGET_RELATIONSHIP").is_some() {
                        g.target_features.entry(b).or_default().push(a);
                    } else {
                        g.components.entry(a).or_default().push(b);
                        g.owners.entry(b).or_default().push(a);
                    }
                    break;
                }
            }
        }
        for (pd, rep) in shapes {
            let Some(&target) = property_of.get(&pd) else {
                continue;
            };
            if !x.instances.get(&target).is_some_and(is_target) {
                continue;
            }
            let Some(items) = x
                .instances
                .get(&rep)
                .and_then(|r| r.part("SHAPE_REPRESENTATION_WITH_PARAMETERS"))
                .and_then(|e| e.params.get(1))
                .and_then(Value::as_list)
            else {
                continue;
            };
            let placements = items.iter().filter_map(Value::as_ref_id).filter(|r| {
                x.instances
                    .get(r)
                    .is_some_and(|i| i.part("AXIS2_PLACEMENT_3D").is_some())
            });
            g.items.entry(target).or_default().extend(placements);
        }
        if wants_edges {
            g.edge_faces = edge_faces(x, faces);
        }
        g
    }

    pub(super) fn get(&self, n: u64) -> Option<&'x Instance> {
        self.x.instances.get(&n)
    }

    /// The faces of aspect `n` (a shape aspect, a datum, a datum target, a dimension's
    /// feature), sorted, with the kinds of construction items that gave none.
    pub(super) fn faces(&self, n: u64) -> (Vec<String>, BTreeSet<String>) {
        let mut out = BTreeSet::new();
        let mut other = BTreeSet::new();
        let mut seen = HashSet::new();
        // Depth first, on a stack of its own (a file may chain aspects without end).
        let mut todo = vec![(n, true)];
        while let Some((n, start)) = todo.pop() {
            if !seen.insert(n) {
                continue;
            }
            let Some(i) = self.get(n) else { continue };
            if i.part("PRODUCT_DEFINITION_SHAPE").is_some() {
                // The whole part.
                out.extend(self.faces.values().flatten().cloned());
                continue;
            }
            let items = self.items.get(&n).map_or(&[][..], Vec::as_slice);
            if is_datum(i) {
                if start {
                    // Its features and targets; some writers name its faces on the DATUM itself.
                    todo.extend(self.owners_of(n).iter().map(|&f| (f, false)));
                    for &item in items {
                        self.item_faces(item, &mut out, &mut other);
                    }
                }
                continue;
            }
            if is_target(i) {
                let on = self.target_features.get(&n).map_or(&[][..], Vec::as_slice);
                todo.extend(on.iter().map(|&f| (f, false)));
            }
            for &item in items {
                self.item_faces(item, &mut out, &mut other);
            }
            for &c in self.components.get(&n).map_or(&[][..], Vec::as_slice) {
                if !self.get(c).is_some_and(|ci| is_datum(ci) || is_target(ci)) {
                    todo.push((c, false));
                }
            }
        }
        (out.into_iter().collect(), other)
    }

    /// The datums and datum targets related to `n` (the features' own and each target's).
    pub(super) fn owners_of(&self, n: u64) -> &[u64] {
        self.owners.get(&n).map_or(&[], Vec::as_slice)
    }

    /// The faces of one B-rep item.
    fn item_faces(&self, item: u64, out: &mut BTreeSet<String>, other: &mut BTreeSet<String>) {
        if let Some(ids) = self.faces.get(&item) {
            out.extend(ids.iter().cloned());
            return;
        }
        let Some(i) = self.get(item) else { return };
        let name = i.parts.first().map_or("", |e| e.name.as_str());
        match name {
            "ADVANCED_FACE" | "FACE_SURFACE" => {
                // A face of a solid not imported (another --solid).
            }
            "EDGE_CURVE" => {
                for f in self.edge_faces.get(&item).map_or(&[][..], Vec::as_slice) {
                    if let Some(ids) = self.faces.get(f) {
                        out.extend(ids.iter().cloned());
                    }
                }
            }
            "MANIFOLD_SOLID_BREP" | "BREP_WITH_VOIDS" | "SHELL_BASED_SURFACE_MODEL" => {
                out.extend(self.faces.values().flatten().cloned());
            }
            _ => match self.construction.faces(item) {
                Some(on) if !on.is_empty() => out.extend(on),
                _ => {
                    other.insert(i.type_name());
                }
            },
        }
    }
}

/// The references in a parameter (a usage's identified item: one, a list, or a typed
/// SET_REPRESENTATION_ITEM), however nested.
pub(super) fn collect_refs(v: &Value, out: &mut Vec<u64>) {
    match v {
        Value::Ref(r) => out.push(*r),
        Value::List(l) => l.iter().for_each(|v| collect_refs(v, out)),
        Value::Typed(_, v) => collect_refs(v, out),
        _ => {}
    }
}

/// The faces each edge bounds: ADVANCED_FACE → bounds → EDGE_LOOP → ORIENTED_EDGE → edge.
fn edge_faces(x: &Exchange, faces: &HashMap<u64, Vec<String>>) -> HashMap<u64, Vec<u64>> {
    let mut out: HashMap<u64, Vec<u64>> = HashMap::new();
    let params = |n: u64| {
        x.instances
            .get(&n)
            .and_then(|i| i.parts.first())
            .map(|e| e.params.as_slice())
            .unwrap_or(&[])
    };
    let refs = |v: Option<&Value>| -> Vec<u64> {
        v.and_then(Value::as_list)
            .map(|l| l.iter().filter_map(Value::as_ref_id).collect())
            .unwrap_or_default()
    };
    for &f in faces.keys() {
        for bound in refs(params(f).get(1)) {
            let Some(lp) = params(bound).get(1).and_then(Value::as_ref_id) else {
                continue;
            };
            for oe in refs(params(lp).get(1)) {
                if let Some(e) = params(oe).get(3).and_then(Value::as_ref_id) {
                    out.entry(e).or_default().push(f);
                }
            }
        }
    }
    out
}
