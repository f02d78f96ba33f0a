//! The house rules that a reader of the workspace relies on, checked from the sources (parsed
//! with `syn`, nothing compiled):
//!
//! - **No import cycle between modules** of any crate. A module depends on another when it
//!   names an item defined there: through a `use`, or a path (`crate::…`, `super::…`, a child
//!   module's name) anywhere in its code. Re-exports are followed to the module that defines the
//!   item, so `use crate::Face` depends on `face`, not on the crate root that re-exports it.
//!   Test modules (`#[cfg(test)]`) are left out: they sit below what they test.
//! - **Public types stay open**: every struct with a public field and every enum reachable from
//!   the crate's public API carries `#[non_exhaustive]`, so that a field or a variant can be
//!   added without breaking users; the closed concepts that stay exhaustive are listed in
//!   [`EXHAUSTIVE`] with their reason.
//!
//! `cargo xtask house` prints both lists; the unit tests below fail on any entry.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use syn::visit::Visit;

/// The library crates of the workspace (their `src/lib.rs` is the root).
pub const CRATES: [&str; 8] = [
    "lie",
    "surfaces",
    "homing",
    "localize",
    "symmetric",
    "envelope",
    "tolerance",
    "machine",
];

/// Public types kept exhaustive on purpose: (crate, type, why). A user may match them
/// exhaustively or build them with a struct literal, and the concept cannot grow.
pub const EXHAUSTIVE: [(&str, &str, &str); 8] = [
    (
        "lie",
        "SymmetryKind",
        "the rows of thesis Fig. 4.1: the invariance classes of a surface are a closed classification",
    ),
    (
        "lie",
        "Twist",
        "a twist is exactly six coordinates (v, ω); users build it field by field",
    ),
    (
        "lie",
        "Twist2",
        "a planar twist is exactly three coordinates (v, ω); users build it field by field",
    ),
    (
        "lie",
        "Chart",
        "the two charts of SO(3) near 0 and near π are all there are",
    ),
    (
        "surfaces",
        "Interval",
        "an interval is its two ends; built as a literal in users' custom surfaces",
    ),
    (
        "surfaces",
        "Derivatives",
        "a point and its first and second partial derivatives, what every Surface returns; users' custom surfaces build it as a literal",
    ),
    (
        "surfaces",
        "Domain",
        "two intervals and their two periodicity flags; users' custom surfaces build it as a literal",
    ),
    (
        "homing",
        "Side",
        "a point is inside, outside or on the surface: there is no fourth case",
    ),
];

/// One module: where it is, what it defines, what it imports.
#[derive(Debug, Default)]
struct Module {
    /// The path from the crate root (`["step", "reader"]`).
    path: Vec<String>,
    file: PathBuf,
    parent: Option<usize>,
    children: BTreeMap<String, usize>,
    /// Declared `pub mod` (or the root).
    public_decl: bool,
    /// Items defined here: name → (line, public).
    items: HashMap<String, (usize, bool)>,
    /// `use` aliases: name → (path, public, line).
    aliases: HashMap<String, (Vec<String>, bool, usize)>,
    /// `use x::*`: (path, public).
    globs: Vec<(Vec<String>, bool)>,
    /// Paths named in the module's code: (path, line).
    named: Vec<(Vec<String>, usize)>,
    /// Structs and enums: (name, line, public, open: has public fields or variants,
    /// non_exhaustive).
    types: Vec<(String, usize, bool, bool, bool)>,
}

/// The modules of one crate, the root first.
#[derive(Debug, Default)]
pub struct Tree {
    name: String,
    modules: Vec<Module>,
}

fn line_of(span: proc_macro2::Span) -> usize {
    span.start().line
}

fn is_cfg_test(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("cfg")
            && a.parse_args::<syn::Meta>()
                .is_ok_and(|m| m.path().is_ident("test"))
    })
}

fn has_non_exhaustive(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| a.path().is_ident("non_exhaustive"))
}

fn path_attr(attrs: &[syn::Attribute]) -> Option<String> {
    attrs.iter().find_map(|a| match &a.meta {
        syn::Meta::NameValue(nv) if nv.path.is_ident("path") => match &nv.value {
            syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) => Some(s.value()),
            _ => None,
        },
        _ => None,
    })
}

fn is_pub(v: &syn::Visibility) -> bool {
    matches!(v, syn::Visibility::Public(_))
}

/// The `use` tree flattened: (alias or `*`, path).
fn flatten_use(
    prefix: &mut Vec<String>,
    tree: &syn::UseTree,
    out: &mut Vec<(String, Vec<String>)>,
) {
    match tree {
        syn::UseTree::Path(p) => {
            prefix.push(p.ident.to_string());
            flatten_use(prefix, &p.tree, out);
            prefix.pop();
        }
        syn::UseTree::Name(n) => {
            let name = n.ident.to_string();
            if name == "self" {
                if let Some(last) = prefix.last() {
                    out.push((last.clone(), prefix.clone()));
                }
            } else {
                let mut p = prefix.clone();
                p.push(name.clone());
                out.push((name, p));
            }
        }
        syn::UseTree::Rename(r) => {
            let mut p = prefix.clone();
            let name = r.ident.to_string();
            if name != "self" {
                p.push(name);
            }
            out.push((r.rename.to_string(), p));
        }
        syn::UseTree::Glob(_) => out.push(("*".into(), prefix.clone())),
        syn::UseTree::Group(g) => {
            for t in &g.items {
                flatten_use(prefix, t, out);
            }
        }
    }
}

/// Collects the paths named in code (not descending into nested modules).
struct Paths<'a> {
    out: &'a mut Vec<(Vec<String>, usize)>,
}

impl<'ast> Visit<'ast> for Paths<'_> {
    fn visit_path(&mut self, p: &'ast syn::Path) {
        let segs: Vec<String> = p.segments.iter().map(|s| s.ident.to_string()).collect();
        if segs.len() > 1 {
            let line = p.segments.first().map_or(0, |s| line_of(s.ident.span()));
            self.out.push((segs, line));
        }
        syn::visit::visit_path(self, p);
    }
    fn visit_item_mod(&mut self, _: &'ast syn::ItemMod) {}
    fn visit_item_use(&mut self, _: &'ast syn::ItemUse) {}
}

impl Tree {
    /// Reads the crate whose root file is `root` (its `src/lib.rs`).
    pub fn read(name: &str, root: &Path) -> Result<Self, String> {
        let mut t = Tree {
            name: name.into(),
            modules: Vec::new(),
        };
        let text = std::fs::read_to_string(root).map_err(|e| format!("{}: {e}", root.display()))?;
        let file = syn::parse_file(&text).map_err(|e| format!("{}: {e}", root.display()))?;
        let dir = root.parent().unwrap_or(Path::new(".")).to_path_buf();
        t.modules.push(Module {
            file: root.to_path_buf(),
            public_decl: true,
            ..Module::default()
        });
        t.add_items(0, &file.items, &dir)?;
        Ok(t)
    }

    fn add_items(&mut self, m: usize, items: &[syn::Item], dir: &Path) -> Result<(), String> {
        for item in items {
            let (name, vis, attrs, line) = match item {
                syn::Item::Struct(s) => (
                    s.ident.to_string(),
                    &s.vis,
                    &s.attrs,
                    line_of(s.ident.span()),
                ),
                syn::Item::Enum(e) => (
                    e.ident.to_string(),
                    &e.vis,
                    &e.attrs,
                    line_of(e.ident.span()),
                ),
                syn::Item::Fn(f) => (
                    f.sig.ident.to_string(),
                    &f.vis,
                    &f.attrs,
                    line_of(f.sig.ident.span()),
                ),
                syn::Item::Trait(x) => (
                    x.ident.to_string(),
                    &x.vis,
                    &x.attrs,
                    line_of(x.ident.span()),
                ),
                syn::Item::Type(x) => (
                    x.ident.to_string(),
                    &x.vis,
                    &x.attrs,
                    line_of(x.ident.span()),
                ),
                syn::Item::Const(x) => (
                    x.ident.to_string(),
                    &x.vis,
                    &x.attrs,
                    line_of(x.ident.span()),
                ),
                syn::Item::Static(x) => (
                    x.ident.to_string(),
                    &x.vis,
                    &x.attrs,
                    line_of(x.ident.span()),
                ),
                syn::Item::Union(x) => (
                    x.ident.to_string(),
                    &x.vis,
                    &x.attrs,
                    line_of(x.ident.span()),
                ),
                syn::Item::Macro(x) => match &x.ident {
                    Some(i) => (
                        i.to_string(),
                        &syn::Visibility::Inherited,
                        &x.attrs,
                        line_of(i.span()),
                    ),
                    None => continue,
                },
                syn::Item::Use(u) => {
                    if is_cfg_test(&u.attrs) {
                        continue;
                    }
                    let mut flat = Vec::new();
                    flatten_use(&mut Vec::new(), &u.tree, &mut flat);
                    let line = line_of(u.use_token.span);
                    let public = is_pub(&u.vis);
                    for (alias, path) in flat {
                        if alias == "*" {
                            self.modules[m].globs.push((path, public));
                        } else if alias != "_" {
                            self.modules[m].aliases.insert(alias, (path, public, line));
                        }
                    }
                    continue;
                }
                syn::Item::Mod(md) => {
                    if is_cfg_test(&md.attrs) {
                        continue;
                    }
                    self.add_module(m, md, dir)?;
                    continue;
                }
                _ => continue,
            };
            if is_cfg_test(attrs) {
                continue;
            }
            self.modules[m]
                .items
                .insert(name.clone(), (line, is_pub(vis)));
            let open = match item {
                syn::Item::Struct(s) => s.fields.iter().any(|f| is_pub(&f.vis)),
                syn::Item::Enum(e) => !e.variants.is_empty(),
                _ => continue,
            };
            self.modules[m]
                .types
                .push((name, line, is_pub(vis), open, has_non_exhaustive(attrs)));
        }
        // Paths in the code of this module's items.
        let mut named = Vec::new();
        let mut v = Paths { out: &mut named };
        for item in items {
            match item {
                syn::Item::Mod(_) | syn::Item::Use(_) => {}
                syn::Item::Fn(f) if is_cfg_test(&f.attrs) => {}
                syn::Item::Impl(i) if is_cfg_test(&i.attrs) => {}
                other => v.visit_item(other),
            }
        }
        self.modules[m].named.extend(named);
        Ok(())
    }

    fn add_module(&mut self, parent: usize, md: &syn::ItemMod, dir: &Path) -> Result<(), String> {
        let name = md.ident.to_string();
        let mut path = self.modules[parent].path.clone();
        path.push(name.clone());
        let id = self.modules.len();
        let parent_file = self.modules[parent].file.clone();
        // Where the children of a file module live: beside a mod.rs/lib.rs/main.rs, else in
        // the folder named after the file.
        let (items, file, child_dir) = match &md.content {
            Some((_, items)) => (items.clone(), parent_file.clone(), dir.join(&name)),
            None => {
                let file = match path_attr(&md.attrs) {
                    Some(p) => parent_file.parent().unwrap_or(Path::new(".")).join(p),
                    None => {
                        let a = dir.join(format!("{name}.rs"));
                        if a.exists() {
                            a
                        } else {
                            dir.join(&name).join("mod.rs")
                        }
                    }
                };
                let text = std::fs::read_to_string(&file)
                    .map_err(|e| format!("{}: {e}", file.display()))?;
                let parsed =
                    syn::parse_file(&text).map_err(|e| format!("{}: {e}", file.display()))?;
                let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or("");
                let child_dir = if stem == "mod" {
                    file.parent().unwrap_or(Path::new(".")).to_path_buf()
                } else {
                    file.with_extension("")
                };
                (parsed.items, file, child_dir)
            }
        };
        self.modules.push(Module {
            path,
            file,
            parent: Some(parent),
            public_decl: is_pub(&md.vis),
            ..Module::default()
        });
        self.modules[parent].children.insert(name, id);
        self.add_items(id, &items, &child_dir)
    }

    /// The module and item that `path`, named in module `m`, refers to: (module, item);
    /// `None` for another crate's items or what cannot be resolved.
    fn resolve(&self, m: usize, path: &[String], depth: usize) -> Option<(usize, Option<String>)> {
        if depth > 32 {
            return None;
        }
        let Some((first, rest)) = path.split_first() else {
            return Some((m, None));
        };
        let module = &self.modules[m];
        match first.as_str() {
            "crate" => return self.resolve(0, rest, depth + 1),
            "super" => return self.resolve(module.parent?, rest, depth + 1),
            "self" => return self.resolve(m, rest, depth + 1),
            _ => {}
        }
        if let Some(&c) = module.children.get(first) {
            return self.resolve(c, rest, depth + 1);
        }
        if module.items.contains_key(first) {
            return Some((m, Some(first.clone())));
        }
        if let Some((target, _, _)) = module.aliases.get(first) {
            // A `use` path is relative to the module that holds it.
            if target.first() == Some(first) && target.len() == 1 {
                return None;
            }
            let mut full = target.clone();
            full.extend(rest.iter().cloned());
            return self.resolve(m, &full, depth + 1);
        }
        for (g, _) in &module.globs {
            let mut full = g.clone();
            full.extend(path.iter().cloned());
            if let Some(found) = self.resolve(m, &full, depth + 1) {
                return Some(found);
            }
        }
        None
    }

    fn display(&self, m: usize) -> String {
        if self.modules[m].path.is_empty() {
            format!("{} (crate root)", self.name)
        } else {
            format!("{}::{}", self.name, self.modules[m].path.join("::"))
        }
    }

    /// The dependencies between modules: (from, to) → (file, line) of the first place.
    fn edges(&self) -> BTreeMap<(usize, usize), (PathBuf, usize)> {
        let mut out = BTreeMap::new();
        for (m, module) in self.modules.iter().enumerate() {
            let uses = module
                .aliases
                .values()
                .map(|(p, _, l)| (p.clone(), *l))
                .chain(module.globs.iter().map(|(p, _)| (p.clone(), 0)));
            for (path, line) in uses.chain(module.named.iter().cloned()) {
                // Only paths that start in this crate.
                let first = path.first().map(String::as_str).unwrap_or("");
                let local = matches!(first, "crate" | "super" | "self")
                    || module.children.contains_key(first)
                    || module.aliases.contains_key(first)
                    || module.items.contains_key(first);
                if !local {
                    continue;
                }
                if let Some((to, _)) = self.resolve(m, &path, 0) {
                    if to != m {
                        out.entry((m, to)).or_insert((module.file.clone(), line));
                    }
                }
            }
        }
        out
    }

    /// Every import cycle between modules, each as the modules in order and the place of each
    /// dependency: "a -> b (file:line)".
    pub fn cycles(&self) -> Vec<Vec<String>> {
        let edges = self.edges();
        let n = self.modules.len();
        let mut adj = vec![Vec::new(); n];
        for &(a, b) in edges.keys() {
            adj[a].push(b);
        }
        let sccs = tarjan(&adj);
        let mut out = Vec::new();
        for scc in sccs.into_iter().filter(|s| s.len() > 1) {
            let set: BTreeSet<usize> = scc.iter().copied().collect();
            // One cycle through the component: a shortest way back to its first module.
            let start = *set.iter().next().unwrap_or(&0);
            let cycle = shortest_cycle(start, &adj, &set);
            let mut lines = vec![format!(
                "{} modules depend on each other: {}",
                set.len(),
                set.iter()
                    .map(|&m| self.display(m))
                    .collect::<Vec<_>>()
                    .join(", ")
            )];
            for w in cycle.windows(2) {
                let (file, line) = &edges[&(w[0], w[1])];
                lines.push(format!(
                    "{} -> {} ({}:{line})",
                    self.display(w[0]),
                    self.display(w[1]),
                    file.display()
                ));
            }
            out.push(lines);
        }
        out
    }

    fn public_module(&self, m: usize) -> bool {
        let mut k = Some(m);
        while let Some(q) = k {
            if !self.modules[q].public_decl {
                return false;
            }
            k = self.modules[q].parent;
        }
        true
    }

    /// The public structs with public fields and the public enums without
    /// `#[non_exhaustive]` (less [`EXHAUSTIVE`]): "crate::path::Type (file:line)".
    pub fn exhaustive_types(&self) -> Vec<String> {
        // What the public API reaches: public items of public modules, and the items that
        // public re-exports in public modules name.
        let mut reached: BTreeSet<(usize, String)> = BTreeSet::new();
        for (m, module) in self.modules.iter().enumerate() {
            if !self.public_module(m) {
                continue;
            }
            for (name, (_, public)) in &module.items {
                if *public {
                    reached.insert((m, name.clone()));
                }
            }
            for (path, public, _) in module.aliases.values() {
                if *public {
                    if let Some((d, Some(item))) = self.resolve(m, path, 0) {
                        reached.insert((d, item));
                    }
                }
            }
            for (g, public) in &module.globs {
                if *public {
                    if let Some((d, None)) = self.resolve(m, g, 0) {
                        for (name, (_, p)) in &self.modules[d].items {
                            if *p {
                                reached.insert((d, name.clone()));
                            }
                        }
                    }
                }
            }
        }
        let mut out = Vec::new();
        for (m, module) in self.modules.iter().enumerate() {
            for (name, line, public, open, non_exhaustive) in &module.types {
                if !public || !open || *non_exhaustive || !reached.contains(&(m, name.clone())) {
                    continue;
                }
                if EXHAUSTIVE
                    .iter()
                    .any(|(c, t, _)| *c == self.name && t == name)
                {
                    continue;
                }
                let mut p = vec![self.name.clone()];
                p.extend(module.path.iter().cloned());
                p.push(name.clone());
                out.push(format!(
                    "{} ({}:{line})",
                    p.join("::"),
                    module.file.display()
                ));
            }
        }
        out
    }
}

/// Tarjan's strongly connected components.
fn tarjan(adj: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct S<'a> {
        adj: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut S<'_>, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on[v] = true;
        for &w in &s.adj[v] {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(i) if s.on[w] => s.low[v] = s.low[v].min(i),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut c = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on[w] = false;
                c.push(w);
                if w == v {
                    break;
                }
            }
            s.out.push(c);
        }
    }
    let n = adj.len();
    let mut s = S {
        adj,
        index: vec![None; n],
        low: vec![0; n],
        on: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// A shortest path from `start` back to itself inside `set` (breadth first).
fn shortest_cycle(start: usize, adj: &[Vec<usize>], set: &BTreeSet<usize>) -> Vec<usize> {
    let mut prev: HashMap<usize, usize> = HashMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for &w in &adj[v] {
            if !set.contains(&w) {
                continue;
            }
            if w == start {
                let mut path = vec![start, v];
                let mut x = v;
                while x != start {
                    x = prev[&x];
                    path.push(x);
                }
                path.reverse();
                // path runs start … v, start reversed: fix the order.
                let mut cycle: Vec<usize> = path;
                cycle.dedup();
                if cycle.first() != cycle.last() {
                    cycle.push(start);
                }
                return cycle;
            }
            if let std::collections::hash_map::Entry::Vacant(e) = prev.entry(w) {
                e.insert(v);
                queue.push_back(w);
            }
        }
    }
    vec![start, start]
}

/// The trees of every library crate under the workspace root.
pub fn workspace(root: &Path) -> Result<Vec<Tree>, String> {
    CRATES
        .iter()
        .map(|c| Tree::read(c, &root.join(c).join("src/lib.rs")))
        .collect()
}

/// Prints the cycles and the exhaustive public types; whether there were none.
pub fn run(root: &Path) -> Result<bool, String> {
    let mut clean = true;
    for t in workspace(root)? {
        for c in t.cycles() {
            clean = false;
            println!("import cycle in {}:", t.name);
            for l in c {
                println!("  {l}");
            }
        }
        for e in t.exhaustive_types() {
            clean = false;
            println!("public type without #[non_exhaustive]: {e}");
        }
    }
    Ok(clean)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    #[test]
    fn no_module_imports_itself_through_others() {
        let mut all = Vec::new();
        for t in workspace(&root()).expect("the sources parse") {
            for c in t.cycles() {
                all.push(c.join("\n  "));
            }
        }
        assert!(all.is_empty(), "import cycles:\n  {}", all.join("\n\n  "));
    }

    #[test]
    fn public_types_with_public_fields_or_variants_are_non_exhaustive() {
        let mut all = Vec::new();
        for t in workspace(&root()).expect("the sources parse") {
            all.extend(t.exhaustive_types());
        }
        assert!(
            all.is_empty(),
            "public types without #[non_exhaustive] (add it, or list the type in house::EXHAUSTIVE with its reason):\n  {}",
            all.join("\n  ")
        );
    }

    /// The checker itself finds a cycle and a missing attribute in a made-up crate.
    #[test]
    fn the_checker_sees_a_cycle_and_an_exhaustive_type() {
        let dir = std::env::temp_dir().join(format!("house-check-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("lib.rs"),
            "pub mod a;\nmod b;\npub use b::Hidden;\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("a.rs"),
            "use crate::b::f;\npub struct Open { pub x: f64 }\n#[non_exhaustive]\npub enum Fine { A }\npub struct Closed(f64);\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("b.rs"),
            "pub fn f() { let _ = super::a::Open { x: 1.0 }; }\npub enum Hidden { A, B }\npub enum NotReached { A }\n",
        )
        .unwrap();
        let t = Tree::read("demo", &dir.join("lib.rs")).unwrap();
        let cycles = t.cycles();
        assert_eq!(cycles.len(), 1, "{cycles:?}");
        assert_eq!(cycles[0].len(), 3, "{cycles:?}");
        let open = t.exhaustive_types();
        assert_eq!(open.len(), 2, "{open:?}");
        assert!(
            open.iter().any(|e| e.starts_with("demo::a::Open ")),
            "{open:?}"
        );
        assert!(
            open.iter().any(|e| e.starts_with("demo::b::Hidden ")),
            "{open:?}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
