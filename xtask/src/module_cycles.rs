//! No module cycles (ARCHITECTURE.md, the code map): within each crate, the
//! graph of its top-level modules, an edge `a -> b` wherever a file of
//! module `a` names `crate::b`, must have no cycle. Checked by a test over
//! the workspace's crates; the crates that still have one are listed in
//! [`KNOWN_CYCLIC`] until they are cut, and the test fails when one of
//! them no longer has a cycle (so the list only shrinks) or another crate
//! gains one.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Crates with a module cycle still to cut: none now. A crate that gains
/// one fails the test below; listing it here is for a cycle that cannot
/// be cut at once.
pub const KNOWN_CYCLIC: &[&str] = &[];

/// The top-level module graph of the crate whose `src` folder is `src`.
pub fn module_graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut files = Vec::new();
    collect(src, src, &mut files);
    let modules: BTreeSet<String> = files.iter().map(|(m, _)| m.clone()).collect();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (module, text) in &files {
        // Code only: line comments and a file's tests left out.
        let code: String = text
            .split("#[cfg(test)]")
            .next()
            .unwrap_or_default()
            .lines()
            .map(|l| l.split("//").next().unwrap_or_default())
            .collect::<Vec<_>>()
            .join("\n");
        for (at, _) in code.match_indices("crate::") {
            for name in named_modules(&code[at + 7..]) {
                if &name != module && modules.contains(&name) {
                    graph.entry(module.clone()).or_default().insert(name);
                }
            }
        }
    }
    graph
}

/// The first path segments named by the text after a `crate::`: one name
/// (`a::X`), or every name of a group (`{a::X, b, c::{Y, Z}}`).
fn named_modules(after: &str) -> Vec<String> {
    let ident = |t: &str| -> String {
        t.trim_start()
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let Some(group) = after.strip_prefix('{') else {
        return vec![ident(after)];
    };
    // The group's items at depth 0, up to its closing brace.
    let (mut depth, mut items, mut start) = (0usize, Vec::new(), 0);
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                items.push(&group[start..i]);
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&group[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.into_iter().map(ident).filter(|n| !n.is_empty()).collect()
}

/// `(top-level module, text)` of every `.rs` file below `dir`.
fn collect(src: &Path, dir: &Path, out: &mut Vec<(String, String)>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut paths: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for p in paths {
        if p.is_dir() {
            collect(src, &p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p.strip_prefix(src).unwrap_or(&p);
            let first = rel.iter().next().and_then(|s| s.to_str()).unwrap_or_default();
            let module = first.trim_end_matches(".rs").to_string();
            if module == "lib" || module == "main" {
                continue;
            }
            out.push((module, std::fs::read_to_string(&p).unwrap_or_default()));
        }
    }
}

/// A cycle of `graph`, if it has one (depth-first search).
pub fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        v: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(v.to_string(), 1);
        path.push(v.to_string());
        for w in graph.get(v).into_iter().flatten() {
            match state.get(w.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = path.iter().position(|p| p == w).unwrap_or(0);
                    return Some(path[start..].to_vec());
                }
                0 => {
                    if let Some(c) = visit(w, graph, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(v.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in graph.keys() {
        if state.get(v.as_str()).copied().unwrap_or(0) == 0 {
            let mut path = Vec::new();
            if let Some(c) = visit(v, graph, &mut state, &mut path) {
                return Some(c);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search finds a cycle it is given and none in a chain (the check
    /// below can fail).
    /// A grouped import names every module of the group.
    #[test]
    fn grouped_imports_name_each_module() {
        assert_eq!(named_modules("a::X;"), ["a"]);
        assert_eq!(
            named_modules("{a::X, b,\n c::{Y, Z}, self_} rest, d"),
            ["a", "b", "c", "self_"]
        );
    }

    #[test]
    fn a_cycle_is_found_and_a_chain_is_not() {
        let g = |edges: &[(&str, &str)]| {
            let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
            for (a, b) in edges {
                g.entry(a.to_string()).or_default().insert(b.to_string());
            }
            g
        };
        assert_eq!(find_cycle(&g(&[("a", "b"), ("b", "c")])), None);
        let c = find_cycle(&g(&[("a", "b"), ("b", "c"), ("c", "a")])).expect("a cycle");
        assert_eq!(c.len(), 3, "{c:?}");
    }

    /// Every crate of the workspace: no module cycle, except the known ones,
    /// which must still have theirs (remove a crate from the list once it
    /// is cut).
    #[test]
    fn no_crate_has_a_module_cycle_but_the_known_ones() {
        let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates");
        let mut names: Vec<String> = std::fs::read_dir(&crates)
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .filter(|n| crates.join(n).join("src").is_dir())
            .collect();
        names.sort();
        assert!(names.len() >= 5, "{names:?}");
        for name in names {
            let cycle = find_cycle(&module_graph(&crates.join(&name).join("src")));
            if KNOWN_CYCLIC.contains(&name.as_str()) {
                assert!(
                    cycle.is_some(),
                    "{name} has no module cycle any more: take it off KNOWN_CYCLIC"
                );
            } else {
                assert_eq!(cycle, None, "{name} has a module cycle");
            }
        }
    }
}
