//! The workspace's structure, checked on its sources: no module imports one that imports it
//! back (in any crate), and no source file is over 500 lines.
//!
//! The module graph has one node per source file (`a/mod.rs` and `a.rs` are module `a`). An
//! edge goes from a module to each module a `use` or inline `crate::`/`super::`/`self::` path
//! names, resolved to the deepest module it reaches, following `pub use` re-exports. Paths
//! to a module's own ancestors are left out: a child using its parent's items is containment,
//! and the parent re-exporting the child is what a facade does. `#[cfg(test)] mod` blocks are
//! left out too, since tests may reach anywhere.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

type Module = Vec<String>;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "target") {
                rust_files(&p, out);
            }
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Source without comments, string contents and `#[cfg(test)] mod … { … }` blocks.
fn strip(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        out.push('\n');
                        break;
                    }
                }
            }
            '"' => {
                out.push('"');
                while let Some(c) = chars.next() {
                    match c {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
                out.push('"');
            }
            _ => out.push(c),
        }
    }
    let mut kept = String::with_capacity(out.len());
    let mut rest = out.as_str();
    while let Some(at) = rest.find("#[cfg(test)]") {
        kept.push_str(&rest[..at]);
        let after = rest[at + "#[cfg(test)]".len()..].trim_start();
        if after.starts_with("mod ")
            && let Some(open) = after.find('{')
            && after[..open].split_whitespace().count() == 2
        {
            let mut depth = 0usize;
            let mut end = after.len();
            for (i, c) in after[open..].char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = open + i + 1;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            rest = &after[end..];
        } else {
            rest = after;
        }
    }
    kept.push_str(rest);
    kept
}

/// `a::{b, c::{d, e}}` → `a::b`, `a::c::d`, `a::c::e` (whitespace removed first).
///
/// Paths keep a renaming as `=alias`; see [`split_alias`].
fn expand_use(tree: &str) -> Vec<String> {
    let Some(open) = tree.find('{') else {
        return vec![tree.to_owned()];
    };
    let (prefix, inner) = (&tree[..open], &tree[open + 1..tree.len() - 1]);
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[start..]);
    parts
        .into_iter()
        .filter(|p| !p.is_empty())
        .flat_map(|p| expand_use(&format!("{prefix}{p}")))
        .collect()
}

/// Every `use` tree of `text` (with `pub` ones flagged), whitespace removed.
fn use_trees(text: &str) -> Vec<(bool, String)> {
    let mut out = Vec::new();
    for (at, _) in text.match_indices("use") {
        let word_start = text[..at]
            .chars()
            .next_back()
            .is_none_or(|c| !(c.is_alphanumeric() || c == '_'));
        let word_end = text[at + 3..].starts_with(char::is_whitespace);
        if !(word_start && word_end) {
            continue;
        }
        let Some(end) = text[at..].find(';') else {
            continue;
        };
        // `a::B as C` is kept as `a::B=C`; all other whitespace goes.
        let tree = text[at + 3..at + end]
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .replace(" as ", "=")
            .replace(' ', "");
        let before = text[..at].trim_end();
        let public = before.ends_with("pub") || before.ends_with("pub(crate)");
        out.push((public, tree));
    }
    out
}

/// Paths starting at `crate`, `super` or `self` written inline, like `crate::files::read`.
fn inline_paths(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for root in ["crate::", "super::", "self::"] {
        for (at, _) in text.match_indices(root) {
            let boundary = text[..at]
                .chars()
                .next_back()
                .is_none_or(|c| !(c.is_alphanumeric() || c == '_' || c == ':'));
            if !boundary {
                continue;
            }
            let path: String = text[at..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            out.push(path.trim_end_matches(':').to_owned());
        }
    }
    out
}

struct Crate {
    name: String,
    modules: BTreeMap<Module, String>,
}

fn crates() -> Vec<Crate> {
    let mut out = Vec::new();
    let dir = workspace().join("crates");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .flatten()
        .map(|e| e.path())
        .collect();
    names.sort();
    for root in names {
        let src = root.join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        let mut modules = BTreeMap::new();
        for f in files {
            let rel = f.strip_prefix(&src).unwrap().with_extension("");
            let mut m: Module = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                m.pop();
            }
            modules.insert(m, strip(&std::fs::read_to_string(&f).unwrap()));
        }
        out.push(Crate {
            name: root.file_name().unwrap().to_string_lossy().into_owned(),
            modules,
        });
    }
    out
}

/// The module `path` (relative to `from`) names, and whether it is a real path at all.
fn base_of(from: &Module, path: &str) -> Option<(Module, Vec<String>)> {
    let mut segs: Vec<String> = path
        .split("::")
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect();
    let mut base = match segs.first().map(String::as_str) {
        Some("crate") => Vec::new(),
        Some("super" | "self") => from.clone(),
        _ => return None,
    };
    if segs[0] == "crate" {
        segs.remove(0);
    }
    while let Some(first) = segs.first() {
        match first.as_str() {
            "super" => {
                base.pop();
            }
            "self" => {}
            _ => break,
        }
        segs.remove(0);
    }
    Some((base, segs))
}

struct Graph<'a> {
    krate: &'a Crate,
    /// `(module, name)` → the module a `pub use` there takes `name` from.
    reexports: HashMap<(Module, String), Module>,
}

impl<'a> Graph<'a> {
    fn new(krate: &'a Crate) -> Self {
        let mut reexports = HashMap::new();
        for (m, text) in &krate.modules {
            for (public, tree) in use_trees(text) {
                if !public {
                    continue;
                }
                for full in expand_use(&tree) {
                    let (path, name) = split_alias(&full);
                    if !path.contains("::") {
                        continue;
                    }
                    let (path, name) = (path.to_owned(), name.to_owned());
                    let target = match base_of(m, &path) {
                        Some((base, segs)) => {
                            let mut t = base;
                            t.extend(segs[..segs.len().saturating_sub(1)].iter().cloned());
                            t
                        }
                        // A child named without `self::`.
                        None => {
                            let mut t = m.clone();
                            t.extend(path.split("::").map(str::to_owned));
                            t.pop();
                            t
                        }
                    };
                    reexports.insert((m.clone(), name), target);
                }
            }
        }
        Self { krate, reexports }
    }

    fn resolve(&self, base: Module, segs: &[String], depth: usize) -> Module {
        let mut cur = base;
        for s in segs {
            let mut next = cur.clone();
            next.push(s.clone());
            if self.krate.modules.contains_key(&next) {
                cur = next;
            } else if let Some(t) = self.reexports.get(&(cur.clone(), s.clone()))
                && depth < 8
            {
                let t = t.clone();
                return self.resolve(Vec::new(), &t, depth + 1);
            } else {
                break;
            }
        }
        cur
    }

    fn edges(&self) -> BTreeMap<Module, BTreeSet<Module>> {
        let mut edges = BTreeMap::new();
        for (m, text) in &self.krate.modules {
            let mut paths: Vec<String> = use_trees(text)
                .into_iter()
                .flat_map(|(_, t)| expand_use(&t))
                .map(|p| split_alias(&p).0.to_owned())
                .collect();
            paths.extend(inline_paths(text));
            let out: &mut BTreeSet<Module> = edges.entry(m.clone()).or_default();
            for p in paths {
                let Some((base, segs)) = base_of(m, &p) else {
                    continue;
                };
                let t = self.resolve(base, &segs, 0);
                if !m.starts_with(&t) {
                    out.insert(t);
                }
            }
        }
        edges
    }
}

/// `a::B=C` (from `a::B as C`) → `("a::B", "C")`; `a::B` → `("a::B", "B")`.
fn split_alias(path: &str) -> (&str, &str) {
    match path.split_once('=') {
        Some((p, alias)) => (p, alias),
        None => (path, path.rsplit("::").next().unwrap_or(path)),
    }
}

/// Each cycle of `edges`, as the modules along it.
fn cycles(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<Vec<Module>> {
    // Colour DFS; each back edge closes one cycle.
    let mut state: HashMap<&Module, u8> = HashMap::new();
    let mut found = Vec::new();
    fn visit<'g>(
        v: &'g Module,
        edges: &'g BTreeMap<Module, BTreeSet<Module>>,
        state: &mut HashMap<&'g Module, u8>,
        stack: &mut Vec<&'g Module>,
        found: &mut Vec<Vec<Module>>,
    ) {
        state.insert(v, 1);
        stack.push(v);
        for w in edges.get(v).into_iter().flatten() {
            match state.get(w) {
                None => visit(w, edges, state, stack, found),
                Some(1) => {
                    let at = stack.iter().position(|s| *s == w).unwrap();
                    found.push(stack[at..].iter().map(|m| (*m).clone()).collect());
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(v, 2);
    }
    for v in edges.keys() {
        if !state.contains_key(v) {
            visit(v, edges, &mut state, &mut Vec::new(), &mut found);
        }
    }
    found
}

fn show(m: &Module) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

#[test]
fn no_module_imports_one_that_imports_it_back() {
    let all = crates();
    assert!(all.len() >= 4, "found only {} crates", all.len());
    let mut problems = Vec::new();
    for krate in &all {
        let graph = Graph::new(krate);
        let edges = graph.edges();
        assert!(
            edges.values().map(BTreeSet::len).sum::<usize>() > 0,
            "{}: no imports found: the scan is broken",
            krate.name
        );
        for c in cycles(&edges) {
            let mut names: Vec<String> = c.iter().map(show).collect();
            names.push(names[0].clone());
            problems.push(format!("{}: {}", krate.name, names.join(" → ")));
        }
    }
    assert!(
        problems.is_empty(),
        "import cycles:\n{}",
        problems.join("\n")
    );
}

/// The scan itself, on a made-up crate with a known cycle, re-export and test module.
#[test]
fn the_scan_finds_a_cycle_through_a_reexport() {
    let text = |s: &str| strip(s);
    let modules: BTreeMap<Module, String> = [
        (vec![], text("mod a;\nmod b;\npub use b::Thing;")),
        (
            vec!["a".into()],
            text("use crate::Thing;\n// use crate::c;\n#[cfg(test)]\nmod tests { use crate::c; }"),
        ),
        (
            vec!["b".into()],
            text("pub struct Thing;\nfn f() { crate::a::g() }"),
        ),
        (vec!["c".into()], text("use super::a;")),
    ]
    .into_iter()
    .collect();
    let krate = Crate {
        name: "made-up".into(),
        modules,
    };
    let edges = Graph::new(&krate).edges();
    let a: Module = vec!["a".into()];
    let b: Module = vec!["b".into()];
    let c: Module = vec!["c".into()];
    assert_eq!(edges[&a], BTreeSet::from([b.clone()]), "{edges:?}");
    assert_eq!(edges[&b], BTreeSet::from([a.clone()]));
    assert_eq!(edges[&c], BTreeSet::from([a.clone()]));
    let found = cycles(&edges);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].contains(&a) && found[0].contains(&b));
}

/// Longest a source file may be before it is split into modules.
const MAX_LINES: usize = 500;

#[test]
fn no_source_file_is_over_500_lines() {
    let mut files = Vec::new();
    for dir in ["crates", "fuzz"] {
        rust_files(&workspace().join(dir), &mut files);
    }
    assert!(files.len() > 50, "found only {} source files", files.len());
    let mut long: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let n = std::fs::read_to_string(f).ok()?.lines().count();
            (n > MAX_LINES).then(|| format!("{} ({n} lines)", f.display()))
        })
        .collect();
    long.sort();
    assert!(
        long.is_empty(),
        "split these into modules:\n{}",
        long.join("\n")
    );
}
