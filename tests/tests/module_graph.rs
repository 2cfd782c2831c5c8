//! Dependencies between the top-level modules of every crate of the workspace run one way: no
//! module reaches, through `crate::` or `super::` paths, a module that reaches back to it. A
//! circle (the harness taking a constant from the sweeps, the sweeps a function from the harness)
//! makes the modules one piece that can only be understood, tested and moved together; this test
//! keeps new ones out.
//!
//! It reads the sources as text: the top-level modules are the `mod` lines of each crate root,
//! and every path in code (not comments) that starts at the crate root, `crate::a` or enough
//! `super::` to climb there, is an edge to `a`. Test code counts too.

use chassis_tests::repo;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every crate root of the workspace: each package's `lib.rs` and `main.rs`.
const CRATE_ROOTS: [&str; 5] = [
    "chassis_model/src/lib.rs",
    "controllers/src/lib.rs",
    "sim/src/lib.rs",
    "sim/tools/src/lib.rs",
    "sim/tools/src/main.rs",
];

type Graph = BTreeMap<String, BTreeSet<String>>;

/// Code without comments and without the contents of string and char literals.
fn code_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    let mut block_depth = 0;
    while let Some(c) = chars.next() {
        if block_depth > 0 {
            if c == '*' && chars.peek() == Some(&'/') {
                chars.next();
                block_depth -= 1;
            } else if c == '/' && chars.peek() == Some(&'*') {
                chars.next();
                block_depth += 1;
            } else if c == '\n' {
                out.push('\n');
            }
            continue;
        }
        let ident_before = out
            .chars()
            .last()
            .is_some_and(|p| p.is_ascii_alphanumeric() || p == '_');
        match c {
            // A raw string: r"..." or r#"..."#, which may hold quotes.
            'r' if !ident_before && raw_string_hashes(chars.clone()).is_some() => {
                let hashes = raw_string_hashes(chars.clone()).unwrap_or(0);
                for _ in 0..=hashes {
                    chars.next();
                }
                let close: String = std::iter::once('"')
                    .chain(std::iter::repeat_n('#', hashes))
                    .collect();
                let mut body = String::new();
                for c in chars.by_ref() {
                    body.push(c);
                    if body.ends_with(&close) {
                        break;
                    }
                }
                out.push_str("\"\"");
                out.extend(std::iter::repeat_n('\n', body.matches('\n').count()));
            }
            '/' if chars.peek() == Some(&'/') => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        out.push('\n');
                        break;
                    }
                }
            }
            '/' if chars.peek() == Some(&'*') => {
                chars.next();
                block_depth = 1;
            }
            '"' => {
                out.push_str("\"\"");
                let lines = skip_quoted(&mut chars, '"');
                out.extend(std::iter::repeat_n('\n', lines));
            }
            // A char literal ('x', '\n'), not a lifetime ('a).
            '\'' => {
                let rest: String = chars.clone().take(2).collect();
                let literal = rest.starts_with('\\') || rest.chars().nth(1) == Some('\'');
                if literal {
                    skip_quoted(&mut chars, '\'');
                    out.push_str("' '");
                } else {
                    out.push(c);
                }
            }
            c => out.push(c),
        }
    }
    out
}

/// Skip a literal's body up to its closing `quote` (escapes honoured); the lines it spanned.
fn skip_quoted(chars: &mut impl Iterator<Item = char>, quote: char) -> usize {
    let (mut escaped, mut lines) = (false, 0);
    for c in chars.by_ref() {
        lines += usize::from(c == '\n');
        if escaped {
            escaped = false;
        } else if c == '\\' {
            escaped = true;
        } else if c == quote {
            break;
        }
    }
    lines
}

/// After an `r`: the number of `#` before a `"` that opens a raw string, if one does.
fn raw_string_hashes(mut rest: impl Iterator<Item = char>) -> Option<usize> {
    let mut hashes = 0;
    loop {
        match rest.next()? {
            '#' => hashes += 1,
            '"' => return Some(hashes),
            _ => return None,
        }
    }
}

fn identifier(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The first segment of each path in a `{a, b::c, d as e}` group starting at `s` (just after
/// the brace).
fn group_heads(s: &str) -> Vec<String> {
    let mut heads = Vec::new();
    let mut depth = 0;
    let mut at_item = true;
    for (i, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => break,
            '}' => depth -= 1,
            ',' if depth == 0 => at_item = true,
            c if at_item && !c.is_whitespace() => {
                at_item = false;
                let name = identifier(&s[i..]);
                if !name.is_empty() {
                    heads.push(name.to_owned());
                }
            }
            _ => {}
        }
    }
    heads
}

/// The names a path written at `rest` (just after `crate::`, or the last `super::`) reaches
/// at the crate root.
fn heads_at(rest: &str) -> Vec<String> {
    match rest.strip_prefix('{') {
        Some(group) => group_heads(group),
        None => vec![identifier(rest).to_owned()],
    }
}

/// Top-level names one file's code reaches: `crate::x` paths, and `super::` chains that climb
/// from the file's module (`depth` levels below the root, inline `mod x {` blocks adding one
/// each) to the root.
fn root_paths(code: &str, depth: usize) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    // Inline modules open at these brace depths.
    let mut inline: Vec<usize> = Vec::new();
    let mut braces = 0usize;
    let bytes = code.as_bytes();
    let mut i = 0;
    while i < code.len() {
        let rest = &code[i..];
        let word_start = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if word_start && rest.starts_with("mod ") {
            let after = rest[4..].trim_start();
            let name = identifier(after);
            if after[name.len()..].trim_start().starts_with('{') {
                inline.push(braces);
            }
        }
        if word_start && rest.starts_with("crate::") {
            found.extend(heads_at(&rest[7..]));
        }
        if word_start && rest.starts_with("super::") {
            let mut levels = 0;
            let mut tail = rest;
            while let Some(t) = tail.strip_prefix("super::") {
                levels += 1;
                tail = t;
            }
            if levels == depth + inline.len() {
                found.extend(heads_at(tail));
            }
            i += rest.len() - tail.len();
            continue;
        }
        match bytes[i] {
            b'{' => braces += 1,
            b'}' => {
                braces = braces.saturating_sub(1);
                if inline.last() == Some(&braces) {
                    inline.pop();
                }
            }
            _ => {}
        }
        i += rest.chars().next().map_or(1, char::len_utf8);
    }
    found
}

/// The modules a crate root declares (`mod x;`, `pub mod x;`).
fn declared_modules(root: &str) -> Vec<String> {
    code_only(root)
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            let l = l.strip_prefix("pub ").unwrap_or(l);
            let name = l.strip_prefix("mod ")?.strip_suffix(';')?;
            Some(name.trim().to_owned())
        })
        .collect()
}

/// A module's files with their depth below the crate root: `m.rs`, or `m/mod.rs` and every file
/// under `m/`.
fn module_files(src: &Path, module: &str) -> Vec<(PathBuf, usize)> {
    fn walk(dir: &Path, depth: usize, out: &mut Vec<(PathBuf, usize)>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .expect("a module folder")
            .map(|e| e.expect("an entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, depth + 1, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                let own = p.file_name().is_some_and(|n| n == "mod.rs");
                out.push((p, if own { depth } else { depth + 1 }));
            }
        }
    }
    let mut files = Vec::new();
    let single = src.join(format!("{module}.rs"));
    if single.is_file() {
        files.push((single, 1));
    }
    let dir = src.join(module);
    if dir.is_dir() {
        walk(&dir, 1, &mut files);
    }
    files
}

/// The graph of one crate's top-level modules.
fn crate_graph(root_file: &Path) -> Graph {
    let src = root_file.parent().expect("src");
    let modules = declared_modules(&std::fs::read_to_string(root_file).expect("crate root"));
    assert!(!modules.is_empty(), "{}: no modules", root_file.display());
    let names: BTreeSet<&String> = modules.iter().collect();
    let mut graph = Graph::new();
    for m in &modules {
        let files = module_files(src, m);
        assert!(!files.is_empty(), "no files for module {m}");
        let mut edges = BTreeSet::new();
        for (file, depth) in files {
            let code = code_only(&std::fs::read_to_string(&file).expect("a source file"));
            edges.extend(
                root_paths(&code, depth)
                    .into_iter()
                    .filter(|n| n != m && names.contains(n)),
            );
        }
        graph.insert(m.clone(), edges);
    }
    graph
}

/// A circle of the graph, if it has one: the modules along it, the first repeated at the end.
fn find_circle(graph: &Graph) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        graph: &Graph,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = path.iter().position(|p| p == m) {
            let mut circle = path[at..].to_vec();
            circle.push(m.to_owned());
            return Some(circle);
        }
        if done.contains(m) {
            return None;
        }
        path.push(m.to_owned());
        for next in graph.get(m).into_iter().flatten() {
            if let Some(c) = visit(next, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(m.to_owned());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|m| visit(m, graph, &mut Vec::new(), &mut done))
}

#[test]
fn no_crate_has_a_circle_between_its_top_level_modules() {
    for root in CRATE_ROOTS {
        let graph = crate_graph(&repo(root));
        if let Some(circle) = find_circle(&graph) {
            panic!(
                "{root}: the modules {} depend on each other",
                circle.join(" -> ")
            );
        }
    }
}

/// The reader sees what the rules above say: paths in groups and through `super::`, not in
/// comments or strings, and a circle where there is one.
#[test]
fn the_reader_finds_root_paths_and_circles() {
    let code = code_only(
        "use crate::{a::X, b};\n// crate::c\nlet s = \"crate::d\";\nuse super::e;\n\
         mod tests { use super::super::f; const R: &str = r#\"}\"#; }\nfn g() { super::h(); }",
    );
    let names = |n: &[&str]| n.iter().map(|s| (*s).to_owned()).collect::<BTreeSet<_>>();
    assert_eq!(root_paths(&code, 1), names(&["a", "b", "e", "f", "h"]));
    assert_eq!(root_paths(&code, 2), names(&["a", "b"]));
    let mut g = Graph::new();
    g.insert("x".into(), ["y".into()].into());
    g.insert("y".into(), ["z".into()].into());
    g.insert("z".into(), BTreeSet::new());
    assert_eq!(find_circle(&g), None);
    g.insert("z".into(), ["x".into()].into());
    assert_eq!(
        find_circle(&g),
        Some(["x", "y", "z", "x"].map(String::from).to_vec())
    );
}
