//! The module stack, checked from the source text: every top-level module of `src/` may use
//! only the modules of the layers below its own ([`LAYERS`]), and no two file modules use
//! each other, directly or through others (no import circle at file level).
//!
//! A use is any `crate::`, `super::` or `self::` path in code (comments and string literals
//! are skipped), `use` groups (`use crate::{a::b, c}`) included. A path that names an item
//! re-exported by a `mod.rs`/parent file (`pub use child::Item`) counts as a use of the child
//! that defines it. Uses between a module and its own ancestors (a child naming its parent's
//! items, a parent declaring and re-exporting its children) are the module tree itself and
//! are not counted as edges; everything else is.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, lowest first. A module may use modules of lower layers only.
const LAYERS: &[&[&str]] = &[
    &["real", "error", "wgsl", "digest"],
    &["profile", "integrate"],
    &["contact"],
    &["geometry"],
    &["vehicle"],
    &["track"],
    &["model"],
    &["classify"],
    &["ensemble"],
    &["simulate"],
    &["gpu"],
    &["analysis"],
    &["sensitivity"],
    &["report"],
    &["cli"],
];

type Module = Vec<String>;

/// Every `.rs` file under `src/` as its module path (`geometry/tables.rs` -> geometry::tables).
fn modules(src: &Path) -> BTreeMap<Module, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(src).unwrap().with_extension("");
                let mut module: Module = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                if matches!(
                    module.last().map(String::as_str),
                    Some("mod" | "lib" | "main")
                ) {
                    module.pop();
                }
                out.insert(module, path);
            }
        }
    }
    out
}

/// The source without comments, string and char literals (replaced by spaces).
fn code_only(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < bytes.len() {
        let rest = &text[i..];
        if rest.starts_with("//") {
            let end = rest.find('\n').unwrap_or(rest.len());
            i += end;
        } else if rest.starts_with("/*") {
            let end = rest.find("*/").map_or(rest.len(), |e| e + 2);
            i += end;
        } else if rest.starts_with("r#\"") || rest.starts_with("r\"") {
            let hashes = rest[1..].chars().take_while(|&c| c == '#').count();
            let close = format!("\"{}", "#".repeat(hashes));
            let start = 2 + hashes;
            let end = rest[start..]
                .find(&close)
                .map_or(rest.len(), |e| start + e + close.len());
            i += end;
            out.push(' ');
        } else if bytes[i] == b'"' {
            let mut j = i + 1;
            while j < bytes.len() && bytes[j] != b'"' {
                j += if bytes[j] == b'\\' { 2 } else { 1 };
            }
            i = j + 1;
            out.push(' ');
        } else if bytes[i] == b'\''
            && rest.len() > 2
            && (rest[1..].starts_with('\\') || rest[2..].starts_with('\''))
        {
            // a char literal ('a', '\n'); lifetimes ('a) have no closing quote
            let end = rest[1..].find('\'').map_or(rest.len(), |e| e + 2);
            i += end;
            out.push(' ');
        } else {
            let c = rest.chars().next().unwrap();
            out.push(c);
            i += c.len_utf8();
        }
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Expands the path starting at `text[start..]` (after its root keyword and `::`) into every
/// full path it names: `a::b::{c, d::e}` -> [a::b::c, a::b::d::e].
fn expand(text: &str) -> Vec<Vec<String>> {
    let text = text.trim_start();
    let ident: String = text.chars().take_while(|&c| is_ident(c)).collect();
    if ident.is_empty() {
        if let Some(inner) = text.strip_prefix('{') {
            let mut depth = 0;
            let mut parts = Vec::new();
            let mut start = 0;
            for (k, c) in inner.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        parts.push(&inner[start..k]);
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        parts.push(&inner[start..k]);
                        start = k + 1;
                    }
                    _ => {}
                }
            }
            return parts
                .into_iter()
                .filter(|p| !p.trim().is_empty())
                .flat_map(expand)
                .collect();
        }
        return vec![vec![]];
    }
    let rest = text[ident.len()..].trim_start();
    if let Some(after) = rest.strip_prefix("::") {
        expand(after)
            .into_iter()
            .map(|mut tail| {
                tail.insert(0, ident.clone());
                tail
            })
            .collect()
    } else {
        vec![vec![ident]]
    }
}

/// Every path in `code` as an absolute module path, resolved against `module` (the module
/// the file is; a mod.rs/lib.rs file is the module of its folder).
fn paths(code: &str, module: &Module) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    for root in ["crate::", "super::", "self::"] {
        let mut from = 0;
        while let Some(found) = code[from..].find(root) {
            let at = from + found;
            from = at + root.len();
            if at > 0 && (is_ident(bytes[at - 1] as char) || bytes[at - 1] == b':') {
                continue;
            }
            let mut base: Module = match root {
                "crate::" => vec![],
                _ => module.clone(),
            };
            let mut tail = &code[at + root.len()..];
            if root == "super::" {
                base.pop();
                while let Some(t) = tail.strip_prefix("super::") {
                    base.pop();
                    tail = t;
                }
            }
            for p in expand(tail) {
                let mut full = base.clone();
                full.extend(p.into_iter().filter(|s| s != "self"));
                out.push(full);
            }
        }
    }
    out
}

/// Names a module re-exports from its children: (module, name) -> the child module path.
/// Renaming re-exports (`pub use child::item as alias`) are not followed: `src/` has none.
fn reexports(sources: &BTreeMap<Module, String>) -> BTreeMap<(Module, String), Module> {
    let mut out = BTreeMap::new();
    for (module, code) in sources {
        let mut from = 0;
        while let Some(found) = code[from..].find("pub use ") {
            let at = from + found + "pub use ".len();
            from = at;
            let stmt_end = code[at..].find(';').map_or(code.len(), |e| at + e);
            let stmt = &code[at..stmt_end];
            let (base, tail) = if let Some(t) = stmt.strip_prefix("crate::") {
                (vec![], t)
            } else if let Some(t) = stmt.strip_prefix("self::") {
                (module.clone(), t)
            } else if stmt.starts_with("super::") {
                continue;
            } else {
                (module.clone(), stmt)
            };
            for p in expand(tail) {
                let Some(name) = p.last().cloned() else {
                    continue;
                };
                let mut target = base.clone();
                target.extend(p[..p.len() - 1].iter().cloned());
                out.insert((module.clone(), name), target);
            }
        }
    }
    out
}

/// The file module a path refers to: the longest prefix that is a module, followed through
/// re-exports to the child that defines the item.
fn target(
    path: &[String],
    known: &BTreeSet<Module>,
    reexported: &BTreeMap<(Module, String), Module>,
) -> Option<Module> {
    let mut depth = (0..=path.len())
        .rev()
        .find(|&n| known.contains(&path[..n].to_vec()))?;
    let mut module = path[..depth].to_vec();
    for _ in 0..8 {
        let Some(item) = path.get(depth) else { break };
        match reexported.get(&(module.clone(), item.clone())) {
            Some(child) if known.contains(child) && child != &module => {
                module = child.clone();
                depth += 1;
            }
            _ => break,
        }
    }
    Some(module)
}

fn is_ancestor(a: &Module, b: &Module) -> bool {
    a.len() <= b.len() && b[..a.len()] == a[..]
}

fn graph() -> BTreeMap<Module, BTreeSet<Module>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = modules(&src);
    let sources: BTreeMap<Module, String> = files
        .iter()
        .map(|(m, p)| (m.clone(), code_only(&fs::read_to_string(p).unwrap())))
        .collect();
    let known: BTreeSet<Module> = sources.keys().cloned().collect();
    let reexported = reexports(&sources);
    let mut edges = BTreeMap::new();
    for (module, code) in &sources {
        let set: &mut BTreeSet<Module> = edges.entry(module.clone()).or_default();
        for path in paths(code, module) {
            if let Some(t) = target(&path, &known, &reexported) {
                if !is_ancestor(&t, module) && !is_ancestor(module, &t) {
                    set.insert(t);
                }
            }
        }
    }
    edges
}

fn name(m: &Module) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

/// Strongly connected components with more than one module (Tarjan).
fn circles(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<Vec<String>> {
    struct State<'a> {
        edges: &'a BTreeMap<Module, BTreeSet<Module>>,
        index: BTreeMap<Module, usize>,
        low: BTreeMap<Module, usize>,
        stack: Vec<Module>,
        on: BTreeSet<Module>,
        found: Vec<Vec<String>>,
    }
    fn visit(s: &mut State, v: &Module) {
        let i = s.index.len();
        s.index.insert(v.clone(), i);
        s.low.insert(v.clone(), i);
        s.stack.push(v.clone());
        s.on.insert(v.clone());
        let next: Vec<Module> = s.edges.get(v).into_iter().flatten().cloned().collect();
        for w in next {
            if !s.index.contains_key(&w) {
                visit(s, &w);
                let lw = s.low[&w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on.contains(&w) {
                let iw = s.index[&w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on.remove(&w);
                let done = &w == v;
                component.push(name(&w));
                if done {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.found.push(component);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        found: Vec::new(),
    };
    for v in edges.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.found
}

fn layer_of(top: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&top))
}

#[test]
fn no_import_circle_between_file_modules() {
    let found = circles(&graph());
    assert!(found.is_empty(), "import circles: {found:?}");
}

#[test]
fn top_level_modules_use_only_lower_layers() {
    let mut wrong = Vec::new();
    for (module, uses) in graph() {
        let Some(top) = module.first() else { continue };
        let Some(own) = layer_of(top) else {
            wrong.push(format!(
                "src module '{top}' is in no layer of tests/layers.rs"
            ));
            continue;
        };
        for used in uses {
            let Some(used_top) = used.first() else {
                continue;
            };
            if used_top == top {
                continue;
            }
            match layer_of(used_top) {
                Some(l) if l < own => {}
                _ => wrong.push(format!("{} uses {}", name(&module), name(&used))),
            }
        }
    }
    wrong.sort();
    wrong.dedup();
    assert!(
        wrong.is_empty(),
        "uses against the layer order:\n{}",
        wrong.join("\n")
    );
}

/// The physics core, the run and the batch engine know neither the command line nor the GPU
/// API: no `clap` or `wgpu` in their code (comments aside).
#[test]
fn below_the_gpu_layer_no_clap_and_no_wgpu() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let gpu = layer_of("gpu").unwrap();
    let mut wrong = Vec::new();
    for (module, path) in modules(&src) {
        let Some(top) = module.first() else { continue };
        if layer_of(top).is_none_or(|l| l >= gpu) {
            continue;
        }
        let code = code_only(&fs::read_to_string(&path).unwrap());
        for foreign in ["clap", "wgpu"] {
            let used = code.match_indices(foreign).any(|(at, _)| {
                let before = code[..at].chars().next_back();
                let after = code[at + foreign.len()..].chars().next();
                !before.is_some_and(is_ident) && after == Some(':')
            });
            if used {
                wrong.push(format!("{} uses {foreign}", name(&module)));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_checker_sees_uses_and_circles() {
    let code = code_only(
        "use crate::{a::b, c::{d, e::f}};\n// crate::x::y\nlet s = \"crate::q\"; super::g::h();",
    );
    let found = paths(&code, &vec!["m".into(), "n".into()]);
    let names: Vec<String> = found.iter().map(|p| p.join("::")).collect();
    assert!(names.contains(&"a::b".to_string()), "{names:?}");
    assert!(names.contains(&"c::e::f".to_string()), "{names:?}");
    assert!(names.contains(&"m::g::h".to_string()), "{names:?}");
    assert!(
        !names.iter().any(|n| n.contains('x') || n.contains('q')),
        "{names:?}"
    );
    let mut edges = BTreeMap::new();
    let a: Module = vec!["a".into()];
    let b: Module = vec!["b".into()];
    edges.insert(a.clone(), BTreeSet::from([b.clone()]));
    edges.insert(b.clone(), BTreeSet::from([a.clone()]));
    assert_eq!(
        circles(&edges),
        vec![vec!["a".to_string(), "b".to_string()]]
    );
}
