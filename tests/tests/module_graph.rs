//! Dependencies run one way, between the top-level modules of every crate of the workspace and
//! between the files of each crate: no module or file reaches, through `crate::`, `super::`,
//! `self::` or a child module's paths, one that reaches back to it. A circle (the harness taking
//! a constant from the sweeps, the sweeps a function from the harness; the report's tables
//! calling its discussion, the discussion reading the tables' rows) makes the pieces one piece
//! that can only be understood, tested and moved together; this test keeps new ones out.
//!
//! It reads the sources as text: the top-level modules are the `mod` lines of each crate root,
//! and every path in code (not comments) that starts at the crate root, `crate::a` or enough
//! `super::` to climb there, is an edge to `a`. Test code counts too.
//!
//! Between files, each path is followed to the file of the deepest module it names, and on
//! through that file's `pub use` of the item, so a name re-exported by a `mod.rs` leads to the
//! file that defines it. A file's uses of the modules that contain it (its `mod.rs`, the crate
//! root) are left out: those hold what all their files share and use those files in turn.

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

/// A path's segments, with a name it is bound to: its alias (`as`) in a use tree, the name a
/// `pub use` re-exports it as in a file's paths.
type PathUse = (Vec<String>, Option<String>);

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

/// One source file of a crate: its path in the repository, the module it holds
/// (`["paper", "tables"]`), the modules it declares in files of their own, and its code without
/// comments and literals.
struct SourceFile {
    path: String,
    module: Vec<String>,
    children: BTreeSet<String>,
    code: String,
}

/// The modules a file's code declares in files of their own (`mod x;`, whatever comes before).
fn file_modules(code: &str) -> BTreeSet<String> {
    let bytes = code.as_bytes();
    code.match_indices("mod ")
        .filter(|&(i, _)| i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'))
        .filter_map(|(i, _)| {
            let after = code[i + 4..].trim_start();
            let name = identifier(after);
            let declared = !name.is_empty() && after[name.len()..].trim_start().starts_with(';');
            declared.then(|| name.to_owned())
        })
        .collect()
}

/// Every file of the crate whose root is `root`, found through the `mod x;` lines: `x.rs` or
/// `x/mod.rs` in the folder of a `lib.rs`, `main.rs` or `mod.rs`, in `a/` for a file `a.rs`.
fn crate_files(root: &str) -> Vec<SourceFile> {
    let mut files = Vec::new();
    let mut pending = vec![(root.to_owned(), Vec::new())];
    while let Some((path, module)) = pending.pop() {
        let text = std::fs::read_to_string(repo(&path)).unwrap_or_else(|e| panic!("{path}: {e}"));
        let code = code_only(&text);
        let (folder, name) = path.rsplit_once('/').expect("a file in a folder");
        let dir = match name {
            "lib.rs" | "main.rs" | "mod.rs" => folder.to_owned(),
            _ => path.trim_end_matches(".rs").to_owned(),
        };
        let children = file_modules(&code);
        for child in &children {
            let file = [format!("{dir}/{child}.rs"), format!("{dir}/{child}/mod.rs")]
                .into_iter()
                .find(|f| repo(f).is_file())
                .unwrap_or_else(|| panic!("{path}: no file for `mod {child};`"));
            let mut m = module.clone();
            m.push(child.clone());
            pending.push((file, m));
        }
        files.push(SourceFile {
            path,
            module,
            children,
            code,
        });
    }
    files.sort_by(|a, b| a.path.cmp(&b.path));
    files
}

fn skip_space(s: &str, at: usize) -> usize {
    at + (s[at..].len() - s[at..].trim_start().len())
}

/// The paths of a use tree, or of a path in code, at the start of `s`: their segments, each
/// with the name it is bound to where renamed (`as`), and the bytes they span (0: none there).
/// A glob ends its path with no segment for the `*`.
fn use_tree(s: &str) -> (Vec<PathUse>, usize) {
    let at = skip_space(s, 0);
    let rest = &s[at..];
    if rest.starts_with('*') {
        return (vec![(Vec::new(), None)], at + 1);
    }
    if rest.starts_with('{') {
        let (mut paths, mut at) = (Vec::new(), at + 1);
        loop {
            at = skip_space(s, at);
            if s[at..].starts_with('}') {
                return (paths, at + 1);
            }
            if s[at..].starts_with(',') {
                at += 1;
                continue;
            }
            let (inner, used) = use_tree(&s[at..]);
            if used == 0 {
                return (paths, at);
            }
            paths.extend(inner);
            at += used;
        }
    }
    let name = identifier(rest);
    if name.is_empty() {
        return (Vec::new(), 0);
    }
    let end = at + name.len();
    let next = skip_space(s, end);
    if let Some(tail) = s[next..].strip_prefix("::") {
        let (tails, used) = use_tree(tail);
        if used > 0 {
            let paths = tails
                .into_iter()
                .map(|(mut p, alias)| {
                    p.insert(0, name.to_owned());
                    (p, alias)
                })
                .collect();
            return (paths, next + 2 + used);
        }
    }
    if s[next..].starts_with("as ") {
        let alias_at = skip_space(s, next + 3);
        let alias = identifier(&s[alias_at..]);
        return (
            vec![(vec![name.to_owned()], Some(alias.to_owned()))],
            alias_at + alias.len(),
        );
    }
    (vec![(vec![name.to_owned()], None)], end)
}

/// A path written in module `scope` (`file` the module of its file, `children` the modules
/// that file declares) as a path from the crate root, or `None` when it leaves the crate (a
/// dependency, `std`) or names something local.
fn absolute(
    path: &[String],
    scope: &[String],
    file: &SourceFile,
    in_inline: bool,
) -> Option<Vec<String>> {
    let first = path.first()?;
    let mut out = match first.as_str() {
        "crate" => Vec::new(),
        "self" => scope.to_vec(),
        "super" => {
            let up = path.iter().take_while(|s| *s == "super").count();
            let mut out = scope.get(..scope.len().checked_sub(up)?)?.to_vec();
            out.extend(path[up..].iter().filter(|s| *s != "self").cloned());
            return Some(out);
        }
        child if !in_inline && file.children.contains(child) => {
            let mut out = file.module.clone();
            out.push(child.to_owned());
            out
        }
        _ => return None,
    };
    out.extend(path[1..].iter().filter(|s| *s != "self").cloned());
    Some(out)
}

/// Every path from the crate root that a file's code writes, each with the name it re-exports
/// when it is a `pub use` of the file's own module.
fn file_paths(file: &SourceFile) -> Vec<PathUse> {
    let code = file.code.as_str();
    let bytes = code.as_bytes();
    let mut found = Vec::new();
    // Inline modules (`mod tests {`): their names and the brace depth they open at.
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut braces = 0usize;
    let mut i = 0;
    while i < code.len() {
        let rest = &code[i..];
        let word_start = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        let after_colons = code[..i].ends_with("::");
        if word_start && !after_colons {
            let word = identifier(rest);
            if word == "mod" {
                let after = rest[3..].trim_start();
                let name = identifier(after);
                if after[name.len()..].trim_start().starts_with('{') {
                    inline.push((name.to_owned(), braces));
                }
            }
            let in_use = word == "use";
            let tree_at = if in_use { 3 } else { 0 };
            let is_path = in_use || rest[word.len()..].trim_start().starts_with("::");
            if is_path && !word.is_empty() {
                let reexport = in_use && inline.is_empty() && is_pub(&code[..i]);
                let (paths, used) = use_tree(&rest[tree_at..]);
                let scope: Vec<String> = file
                    .module
                    .iter()
                    .chain(inline.iter().map(|(m, _)| m))
                    .cloned()
                    .collect();
                for (path, alias) in paths {
                    let Some(to) = absolute(&path, &scope, file, !inline.is_empty()) else {
                        continue;
                    };
                    let glob = path.last().is_none_or(|s| s == "*");
                    let name = match (reexport, alias) {
                        (true, Some(alias)) => Some(alias),
                        (true, None) if !glob => to.last().cloned(),
                        _ => None,
                    };
                    found.push((to, name));
                }
                if used > 0 {
                    i += tree_at + used;
                    continue;
                }
            }
        }
        match bytes[i] {
            b'{' => braces += 1,
            b'}' => {
                braces = braces.saturating_sub(1);
                if inline.last().is_some_and(|(_, at)| *at == braces) {
                    inline.pop();
                }
            }
            _ => {}
        }
        i += rest.chars().next().map_or(1, char::len_utf8);
    }
    found
}

/// Whether the code before a `use` makes it public (`pub`, `pub(crate)`, `pub(super)`).
fn is_pub(before: &str) -> bool {
    let before = before.trim_end();
    let before = match before.strip_suffix(')') {
        Some(b) => b.rfind("pub(").map_or(before, |k| &b[..k + 3]),
        None => before,
    };
    before
        .strip_suffix("pub")
        .is_some_and(|b| !b.ends_with(|c: char| c.is_ascii_alphanumeric() || c == '_'))
}

/// The graph of one crate's files: an edge from each file to the files its paths lead to,
/// followed through re-exports, leaving out the files of the modules that contain it.
fn file_graph(files: &[SourceFile]) -> Graph {
    let by_module: BTreeMap<&[String], usize> = files
        .iter()
        .enumerate()
        .map(|(k, f)| (f.module.as_slice(), k))
        .collect();
    let paths: Vec<Vec<PathUse>> = files.iter().map(file_paths).collect();
    let reexports: Vec<BTreeMap<&str, &[String]>> = paths
        .iter()
        .map(|p| {
            p.iter()
                .filter_map(|(to, name)| Some((name.as_deref()?, to.as_slice())))
                .collect()
        })
        .collect();
    // The file a path leads to: the deepest module it names, then on through that file's
    // re-export of the next name, if it has one.
    let file_of = |path: &[String]| -> Option<usize> {
        let mut path = path.to_vec();
        let mut at = None;
        for _ in 0..8 {
            let depth = (0..=path.len())
                .rev()
                .find(|&k| by_module.contains_key(&path[..k]))?;
            let file = by_module[&path[..depth]];
            at = Some(file);
            let next = path
                .get(depth)
                .and_then(|name| reexports[file].get(name.as_str()));
            let Some(&target) = next else {
                break;
            };
            let mut followed = target.to_vec();
            followed.extend_from_slice(&path[depth + 1..]);
            path = followed;
        }
        at
    };
    let mut graph = Graph::new();
    for (k, file) in files.iter().enumerate() {
        let edges = paths[k]
            .iter()
            .filter_map(|(to, _)| file_of(to))
            .filter(|&t| t != k && !file.module.starts_with(&files[t].module))
            .map(|t| files[t].path.clone())
            .collect();
        graph.insert(file.path.clone(), edges);
    }
    graph
}

#[test]
fn no_crate_has_a_circle_between_its_files() {
    for root in CRATE_ROOTS {
        let graph = file_graph(&crate_files(root));
        if let Some(circle) = find_circle(&graph) {
            panic!("{root}: the files {} use each other", circle.join(" -> "));
        }
    }
}

/// A crate of four files in memory: `lib.rs` declaring `a`, whose `mod.rs` declares `b` and
/// `c` and re-exports `c`'s `Thing`.
fn synthetic_crate(c_code: &str) -> Vec<SourceFile> {
    let file = |path: &str, module: &[&str], children: &[&str], code: &str| SourceFile {
        path: path.to_owned(),
        module: module.iter().map(|s| (*s).to_owned()).collect(),
        children: children.iter().map(|s| (*s).to_owned()).collect(),
        code: code_only(code),
    };
    vec![
        file("lib.rs", &[], &["a"], "pub mod a;"),
        file(
            "a/mod.rs",
            &["a"],
            &["b", "c"],
            "mod b;\nmod c;\npub use c::Thing;\npub fn run() { b::step(); }",
        ),
        file(
            "a/b.rs",
            &["a", "b"],
            &[],
            "use super::{Thing, run};\npub fn step() -> Thing { Thing }",
        ),
        file("a/c.rs", &["a", "c"], &[], c_code),
    ]
}

/// The file graph sees what the rules above say: a name re-exported by `mod.rs` leads to its
/// file, a file's uses of its own `mod.rs` are left out, and a circle between two files is
/// found and named.
#[test]
fn the_file_graph_finds_a_circle_between_two_files() {
    let one_way = file_graph(&synthetic_crate("pub struct Thing;"));
    assert_eq!(one_way["a/b.rs"], ["a/c.rs".to_owned()].into());
    assert_eq!(
        one_way["a/mod.rs"],
        ["a/b.rs".to_owned(), "a/c.rs".to_owned()].into()
    );
    assert_eq!(find_circle(&one_way), None);
    // The re-exported type's file calls back into the file that uses it.
    let circle = file_graph(&synthetic_crate(
        "pub struct Thing;\nimpl Thing { fn again() { crate::a::b::step(); } }",
    ));
    assert_eq!(
        find_circle(&circle),
        Some(["a/b.rs", "a/c.rs", "a/b.rs"].map(String::from).to_vec())
    );
    // A comment or a string naming the other file is no edge.
    let quoted = file_graph(&synthetic_crate(
        "pub struct Thing; // super::b::step\nconst S: &str = \"super::b::step\";",
    ));
    assert_eq!(find_circle(&quoted), None);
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
