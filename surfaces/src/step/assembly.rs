//! The product structure of an exchange file: which shells make the part, and where each is
//! placed in the root frame.
//!
//! A shape representation (SHAPE_REPRESENTATION, ADVANCED_BREP_SHAPE_REPRESENTATION, …) holds
//! solids and placements in its own frame. Representations related without a transformation
//! (SHAPE_REPRESENTATION_RELATIONSHIP: a product's shape and its B-rep) share one frame and
//! are read as one group. A component is placed into its assembly by a
//! REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION whose ITEM_DEFINED_TRANSFORMATION names a
//! placement in each of the two representations: the child's placement is carried onto the
//! parent's, x_parent = P · C⁻¹ · x_child (which of the two is the child is read from the
//! NEXT_ASSEMBLY_USAGE_OCCURRENCE the relationship's CONTEXT_DEPENDENT_SHAPE_REPRESENTATION
//! names, else it is rep_1 as the CAx-IF recommends; which placement belongs to which
//! representation from their items, else item 1 to rep 1). A MAPPED_ITEM in a shape
//! representation places its REPRESENTATION_MAP's representation by x = T · O⁻¹ · x_mapped
//! (O its mapping origin, T the item's target). Mapped items of presentation representations
//! (drawings, PMI views) are not shape and are not read.
//!
//! The groups nobody places are the roots; each solid is reached from them along every path
//! (a part used twice is read twice, at each placement) with the units of its own
//! representation context.

use super::part21::{Exchange, Instance, Value};
use super::reader::{Reader, R};
use super::units::{context_units, Length};
use lie::SE3;
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// One shell of the part, placed.
pub(crate) struct PlacedShell {
    /// The shell instance (CLOSED_SHELL, OPEN_SHELL, ORIENTED_CLOSED_SHELL).
    pub(crate) shell: u64,
    /// The solid it bounds (MANIFOLD_SOLID_BREP, BREP_WITH_VOIDS, SHELL_BASED_SURFACE_MODEL;
    /// the shell itself for a loose shell).
    pub(crate) solid: u64,
    /// Where its representation is placed in the root frame (millimetres).
    pub(crate) frame: SE3<f64>,
    /// The names of the placements from the root to it (empty at the root).
    pub(crate) path: Vec<String>,
    /// Its representation context's units, when it assigns them.
    pub(crate) units: Option<(Length, f64)>,
}

/// At most this many placed solids (a file that places its parts into each other a million
/// times is refused rather than read for hours).
const MAX_PLACED: usize = 100_000;
/// At most this deep an assembly tree.
const MAX_DEPTH: usize = 64;

/// A placement of one group into another.
struct Placement {
    child: usize,
    /// Read with the parent's units: the parent's placement; with the child's, the child's.
    parent_item: u64,
    child_item: u64,
    /// The placement's name (the occurrence's, the relationship's, the mapped item's).
    name: String,
    /// Its other name (the occurrence's id), used when the names of a group's placements are
    /// not unique.
    alias: String,
    /// The instance that places it (the relationship or the mapped item).
    at: u64,
}

/// The shells of the file with their placements, in the order of the file's instances; `None`
/// when the file has no shape representation that holds a solid (loose shells are then read
/// as they are, in the file's one frame).
pub(crate) fn placed_shells(r: &Reader<'_>) -> R<Option<Vec<PlacedShell>>> {
    let x = r.x;
    // Shape representations and their items.
    let mut reps: BTreeMap<u64, (Vec<u64>, Option<u64>, String)> = BTreeMap::new();
    for (n, i) in &x.instances {
        if let Some(e) = i.parts.iter().find(|e| is_shape_representation(&e.name)) {
            let items = e
                .params
                .get(1)
                .and_then(Value::as_list)
                .map(|l| l.iter().filter_map(Value::as_ref_id).collect())
                .unwrap_or_default();
            let ctx = e.params.get(2).and_then(Value::as_ref_id);
            let name = e.params.first().and_then(Value::as_str).unwrap_or("");
            reps.insert(*n, (items, ctx, name.to_string()));
        }
    }
    let holds_solid = |items: &[u64]| {
        items.iter().any(|i| {
            x.instances
                .get(i)
                .is_some_and(|i| !solid_shells(i).is_empty())
        })
    };
    if !reps.values().any(|(items, _, _)| holds_solid(items)) {
        return Ok(None);
    }
    // Groups: representations in one frame.
    let ids: Vec<u64> = reps.keys().copied().collect();
    let index: HashMap<u64, usize> = ids.iter().enumerate().map(|(k, n)| (*n, k)).collect();
    let mut parent: Vec<usize> = (0..ids.len()).collect();
    fn find(p: &mut [usize], mut a: usize) -> usize {
        while p[a] != a {
            p[a] = p[p[a]];
            a = p[a];
        }
        a
    }
    let mut transformed: Vec<(u64, u64, u64, u64)> = Vec::new(); // (relationship, rep1, rep2, idt)
    for (n, i) in &x.instances {
        let Some(rr) = i
            .part("REPRESENTATION_RELATIONSHIP")
            .or_else(|| i.part("SHAPE_REPRESENTATION_RELATIONSHIP"))
            .filter(|e| e.params.len() >= 4)
        else {
            continue;
        };
        let (Some(a), Some(b)) = (
            rr.params.get(2).and_then(Value::as_ref_id),
            rr.params.get(3).and_then(Value::as_ref_id),
        ) else {
            continue;
        };
        let (Some(&ka), Some(&kb)) = (index.get(&a), index.get(&b)) else {
            continue;
        };
        match i.part("REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION") {
            Some(t) => {
                let op = r.reference(*n, &t.params, 0)?;
                transformed.push((*n, a, b, op));
            }
            None => {
                let (ra, rb) = (find(&mut parent, ka), find(&mut parent, kb));
                parent[ra] = rb;
            }
        }
    }
    let group_of = |p: &mut Vec<usize>, rep: u64| index.get(&rep).map(|&k| find(p, k));
    // Which representation is the child's: NEXT_ASSEMBLY_USAGE_OCCURRENCE → its related
    // product definition → its shape's representations.
    let mut product_reps: HashMap<u64, Vec<u64>> = HashMap::new(); // product definition → reps
    let mut pds_definition: HashMap<u64, u64> = HashMap::new(); // PRODUCT_DEFINITION_SHAPE → definition
    for (n, i) in &x.instances {
        if let Some(e) = i.part("PRODUCT_DEFINITION_SHAPE") {
            if let Some(d) = e.params.get(2).and_then(Value::as_ref_id) {
                pds_definition.insert(*n, d);
            }
        }
    }
    for i in x.instances.values() {
        if let Some(e) = i.part("SHAPE_DEFINITION_REPRESENTATION") {
            if let (Some(pds), Some(rep)) = (
                e.params.first().and_then(Value::as_ref_id),
                e.params.get(1).and_then(Value::as_ref_id),
            ) {
                if let Some(pd) = pds_definition.get(&pds) {
                    product_reps.entry(*pd).or_default().push(rep);
                }
            }
        }
    }
    let mut occurrence: HashMap<u64, (u64, String, String)> = HashMap::new(); // relationship → (child PD, name, id)
    for i in x.instances.values() {
        let Some(e) = i.part("CONTEXT_DEPENDENT_SHAPE_REPRESENTATION") else {
            continue;
        };
        let (Some(rel), Some(pds)) = (
            e.params.first().and_then(Value::as_ref_id),
            e.params.get(1).and_then(Value::as_ref_id),
        ) else {
            continue;
        };
        let Some(nauo) = pds_definition.get(&pds) else {
            continue;
        };
        let Some(u) = x
            .instances
            .get(nauo)
            .and_then(|u| u.part("NEXT_ASSEMBLY_USAGE_OCCURRENCE"))
        else {
            continue;
        };
        if let Some(child) = u.params.get(4).and_then(Value::as_ref_id) {
            let text = |k: usize| {
                u.params
                    .get(k)
                    .and_then(Value::as_str)
                    .unwrap_or("")
                    .to_string()
            };
            let (id, name) = (text(0), text(1));
            let name = if name.is_empty() { id.clone() } else { name };
            occurrence.insert(rel, (child, name, id));
        }
    }
    let mut placements: Vec<Vec<Placement>> = (0..ids.len()).map(|_| Vec::new()).collect();
    let mut placed: BTreeSet<usize> = BTreeSet::new();
    for (rel, a, b, op) in transformed {
        let (Some(ga), Some(gb)) = (group_of(&mut parent, a), group_of(&mut parent, b)) else {
            continue;
        };
        let (_, t) = r.params(op, &["ITEM_DEFINED_TRANSFORMATION"]).map_err(|_| {
            r.err(
                Some(op),
                "an assembly placing a component by a transformation other than an ITEM_DEFINED_TRANSFORMATION is not supported yet: export the part as one solid",
            )
        })?;
        let (i1, i2) = (r.reference(op, t, 2)?, r.reference(op, t, 3)?);
        // The child: the related product's representation, else rep_1.
        let name_of_rel = x
            .instances
            .get(&rel)
            .and_then(|i| i.part("REPRESENTATION_RELATIONSHIP"))
            .and_then(|e| e.params.first())
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string();
        let (child_is_a, name, alias) = match occurrence.get(&rel) {
            Some((pd, name, id)) => {
                let child_groups: Vec<usize> = product_reps
                    .get(pd)
                    .into_iter()
                    .flatten()
                    .filter_map(|rep| group_of(&mut parent, *rep))
                    .collect();
                let a_child = child_groups.contains(&ga) || !child_groups.contains(&gb);
                (
                    a_child,
                    if name.is_empty() {
                        name_of_rel.clone()
                    } else {
                        name.clone()
                    },
                    id.clone(),
                )
            }
            None => (true, name_of_rel.clone(), String::new()),
        };
        let (gc, gp) = if child_is_a { (ga, gb) } else { (gb, ga) };
        // ITEM_DEFINED_TRANSFORMATION's transform_item_1 is rep_1's placement and
        // transform_item_2 rep_2's, by position, whichever representation lists them: Alibre
        // (trj4) writes rep_1 = the assembly with item_1 listed in the component. Read by
        // position its eleven components touch their neighbours with 1,359 mm³ of overlap in all;
        // read by where the items are listed they fly apart (3 contacts), and with no
        // transformation (OCCT 7.8's reading) they overlap by 329,362 mm³.
        let i1_in_child = child_is_a;
        let (child_item, parent_item) = if i1_in_child { (i1, i2) } else { (i2, i1) };
        placements[gp].push(Placement {
            child: gc,
            parent_item,
            child_item,
            name,
            alias,
            at: rel,
        });
        placed.insert(gc);
    }
    // Mapped items of shape representations.
    for (rep, (items, _, _)) in &reps {
        let Some(g) = group_of(&mut parent, *rep) else {
            continue;
        };
        for &item in items {
            let Some(mi) = x.instances.get(&item).and_then(|i| i.part("MAPPED_ITEM")) else {
                continue;
            };
            let k = if mi.params.len() >= 3 { 1 } else { 0 };
            let source = r.reference(item, &mi.params, k)?;
            let target = r.reference(item, &mi.params, k + 1)?;
            let (_, m) = r.params(source, &["REPRESENTATION_MAP"])?;
            let origin = r.reference(source, m, 0)?;
            let mapped = r.reference(source, m, 1)?;
            let Some(gc) = group_of(&mut parent, mapped) else {
                continue;
            };
            if r.params(target, &["AXIS2_PLACEMENT_3D"]).is_err() {
                return Err(r.err(
                    Some(target),
                    "a mapped item's target must be an AXIS2_PLACEMENT_3D (a transformation operator is not supported yet): export the part as one solid",
                ));
            }
            let name = mi
                .params
                .first()
                .filter(|_| k == 1)
                .and_then(Value::as_str)
                .filter(|s| !s.is_empty())
                .map(str::to_string)
                .unwrap_or_else(|| reps.get(&mapped).map(|r| r.2.clone()).unwrap_or_default());
            placements[g].push(Placement {
                child: gc,
                parent_item: target,
                child_item: origin,
                name,
                alias: String::new(),
                at: item,
            });
            placed.insert(gc);
        }
    }
    for group in &mut placements {
        distinct_names(group);
    }
    // Each group's solids and units.
    let mut shells_of: Vec<Vec<(u64, u64)>> = vec![Vec::new(); ids.len()];
    let mut units_of: Vec<Option<(Length, f64)>> = vec![None; ids.len()];
    for (rep, (items, ctx, _)) in &reps {
        let Some(g) = group_of(&mut parent, *rep) else {
            continue;
        };
        for item in items {
            if let Some(i) = x.instances.get(item) {
                for s in solid_shells(i) {
                    if !shells_of[g].contains(&(s, *item)) {
                        shells_of[g].push((s, *item));
                    }
                }
            }
        }
        if units_of[g].is_none() {
            if let Some(c) = ctx {
                units_of[g] = context_units(x, *c)?;
            }
        }
    }
    let mut out = Vec::new();
    let unplaced: Vec<usize> = (0..ids.len())
        .filter(|&k| find(&mut parent, k) == k && !placed.contains(&k))
        .collect();
    // The roots: the shapes of the products no assembly uses (as OCCT reads a file), then any
    // other unplaced group that holds a solid not read from them (a shape outside the product
    // structure). A representation of a shape aspect's property is not a root.
    let children: BTreeSet<u64> = x
        .instances
        .values()
        .filter_map(|i| i.part("NEXT_ASSEMBLY_USAGE_OCCURRENCE"))
        .filter_map(|u| u.params.get(4).and_then(Value::as_ref_id))
        .collect();
    let mut roots: Vec<usize> = Vec::new();
    for (pd, reps_of) in &product_reps {
        let is_product = x.instances.get(pd).is_some_and(|i| {
            i.parts
                .iter()
                .any(|e| e.name.starts_with("PRODUCT_DEFINITION"))
        });
        if is_product && !children.contains(pd) {
            for rep in reps_of {
                if let Some(g) = group_of(&mut parent, *rep) {
                    if unplaced.contains(&g) && !roots.contains(&g) {
                        roots.push(g);
                    }
                }
            }
        }
    }
    roots.sort_unstable();
    // Everything a group places, from the root frame.
    let tree = |g: usize| -> R<Vec<PlacedShell>> {
        let mut tree = Vec::new();
        walk(
            r,
            g,
            SE3::identity(),
            &mut Vec::new(),
            &mut Vec::new(),
            &placements,
            &shells_of,
            &units_of,
            &mut tree,
        )?;
        Ok(tree)
    };
    let mut rest = unplaced.clone();
    rest.retain(|g| !roots.contains(g));
    let mut order: Vec<(usize, bool)> = roots.iter().map(|&g| (g, false)).collect();
    order.extend(rest.iter().map(|&g| (g, true)));
    for (g, only_new) in order {
        // A group outside the product structure counts when it (or what it places) holds a
        // solid not read yet.
        let placed_here = tree(g)?;
        let done: BTreeSet<u64> = out.iter().map(|s: &PlacedShell| s.shell).collect();
        if !only_new || placed_here.iter().any(|s| !done.contains(&s.shell)) {
            out.extend(placed_here);
        }
    }
    // A solid no root reaches is placed only from inside a cycle of placements: walking from
    // its group finds the cycle.
    for g in 0..ids.len() {
        let done: BTreeSet<u64> = out.iter().map(|s| s.shell).collect();
        if find(&mut parent, g) == g && shells_of[g].iter().any(|s| !done.contains(&s.0)) {
            out.extend(tree(g)?);
        }
    }
    if out.is_empty() {
        return Ok(None);
    }
    Ok(Some(out))
}

/// Places the solids of group `g` at `frame`, then its components.
#[allow(clippy::too_many_arguments)]
fn walk(
    r: &Reader<'_>,
    g: usize,
    frame: SE3<f64>,
    path: &mut Vec<String>,
    stack: &mut Vec<usize>,
    placements: &[Vec<Placement>],
    shells_of: &[Vec<(u64, u64)>],
    units_of: &[Option<(Length, f64)>],
    out: &mut Vec<PlacedShell>,
) -> R<()> {
    if stack.contains(&g) {
        return Err(r.err(
            None,
            "the assembly places a component inside itself (a cycle of placements): the file is corrupt",
        ));
    }
    if stack.len() >= MAX_DEPTH {
        return Err(r.err(
            None,
            format!(
                "the assembly is nested more than {MAX_DEPTH} levels deep: the file is corrupt"
            ),
        ));
    }
    for &(s, solid) in &shells_of[g] {
        if out.len() >= MAX_PLACED {
            return Err(r.err(
                None,
                format!("the assembly places more than {MAX_PLACED} solids: split the file"),
            ));
        }
        out.push(PlacedShell {
            shell: s,
            solid,
            frame,
            path: path.clone(),
            units: units_of[g].clone(),
        });
    }
    stack.push(g);
    for p in &placements[g] {
        let with_units = |u: &Option<(Length, f64)>| Reader {
            x: r.x,
            scale: u.as_ref().map_or(r.scale, |u| u.0 .1),
            angle: u.as_ref().map_or(r.angle, |u| u.1),
            face: None,
            frame: SE3::identity(),
            flip: false,
            tolerance: r.tolerance,
        };
        let at_parent = with_units(&units_of[g]).local_placement(p.parent_item)?;
        let at_child = with_units(&units_of[p.child]).local_placement(p.child_item)?;
        let child_frame = frame * at_parent * at_child.inverse();
        path.push(p.name.clone());
        walk(
            r,
            p.child,
            child_frame,
            path,
            stack,
            placements,
            shells_of,
            units_of,
            out,
        )?;
        path.pop();
    }
    stack.pop();
    Ok(())
}

/// Names the placements of one group apart: a name shared by several (OCCT's writer names
/// every occurrence of a part alike) gives way to the occurrence's id when those are distinct,
/// else to the placing instance (`#123`).
fn distinct_names(group: &mut [Placement]) {
    let shared = |pick: fn(&Placement) -> &String, value: &String| {
        group.iter().filter(|q| pick(q) == value).count() > 1
    };
    let renamed: Vec<Option<String>> = group
        .iter()
        .map(|p| {
            (p.name.is_empty() || shared(|q| &q.name, &p.name)).then(|| {
                if !p.alias.is_empty() && !shared(|q| &q.alias, &p.alias) {
                    p.alias.clone()
                } else {
                    format!("#{}", p.at)
                }
            })
        })
        .collect();
    for (p, name) in group.iter_mut().zip(renamed) {
        if let Some(name) = name {
            p.name = name;
        }
    }
}

/// Whether an entity name is a shape representation (not a presentation, a drawing, or a
/// relationship).
fn is_shape_representation(name: &str) -> bool {
    name.ends_with("SHAPE_REPRESENTATION") && name != "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION"
}

/// The shells of a representation item that is a solid or a shell-based model (none for
/// another item).
fn solid_shells(i: &Instance) -> Vec<u64> {
    let mut out = Vec::new();
    for e in &i.parts {
        match e.name.as_str() {
            "MANIFOLD_SOLID_BREP" => out.extend(e.params.get(1).and_then(Value::as_ref_id)),
            "BREP_WITH_VOIDS" => {
                out.extend(e.params.get(1).and_then(Value::as_ref_id));
                out.extend(
                    e.params
                        .get(2)
                        .and_then(Value::as_list)
                        .into_iter()
                        .flatten()
                        .filter_map(Value::as_ref_id),
                );
            }
            "SHELL_BASED_SURFACE_MODEL" => out.extend(
                e.params
                    .get(1)
                    .and_then(Value::as_list)
                    .into_iter()
                    .flatten()
                    .filter_map(Value::as_ref_id),
            ),
            _ => {}
        }
    }
    out.dedup();
    out
}

/// The shells of the solids and shell-based models of the whole file, with the solid of each
/// (shell, solid), in the order of its instances (for a file without shape representations).
pub(crate) fn all_shells(x: &Exchange) -> Vec<(u64, u64)> {
    let mut out: Vec<(u64, u64)> = Vec::new();
    for (n, i) in &x.instances {
        for s in solid_shells(i) {
            if !out.iter().any(|o| o.0 == s) {
                out.push((s, *n));
            }
        }
    }
    out
}
