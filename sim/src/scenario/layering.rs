//! Defaults, then the file, then `--set` overrides, all through one deserializer.
//!
//! The file is parsed to a `toml::Table`; each override walks its dotted path into that table
//! (creating tables as needed) and sets a TOML value; the merged table is deserialized once into
//! [`Scenario`], whose serde defaults are the code defaults. Errors carry the key path
//! (`serde_path_to_error`), so an unknown key from `--set` fails exactly as it would in the file.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use toml::{Table, Value};

use super::Scenario;
use super::error::{Problem, ScenarioError};
use super::manoeuvre::{DriveTurn, Park, SteadyCircle, TiltTable};
use super::sections::{HeightfieldTerrain, PlaneTerrain};

/// Keys holding file paths. Given on the command line they are relative to the current
/// directory (where the user typed them), not to the scenario file.
const PATH_KEYS: &[&str] = &["chassis", "terrain.source.file"];

/// The most segments a `--set` key may have. Scenario keys are a few names deep
/// (`terrain.source.rms_height_m`); a key far deeper can only be a mistake, and one of tens of
/// thousands of segments would nest tables deeper than the deserializer's stack.
const MAX_KEY_SEGMENTS: usize = 16;

/// One `--set key.path=value`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Override {
    pub arg: String,
    pub path: Vec<String>,
    pub value: Value,
}

impl Override {
    pub fn parse(arg: &str, file: &str) -> Result<Self, ScenarioError> {
        let bad = |message: &str| ScenarioError::Override {
            file: file.to_owned(),
            arg: shortened(arg),
            message: message.to_owned(),
        };
        let (key, raw) = arg
            .split_once('=')
            .ok_or_else(|| bad("expected key.path=value"))?;
        let segments = key.trim().split('.').count();
        if segments > MAX_KEY_SEGMENTS {
            return Err(bad(&format!(
                "the key has {segments} dot-separated names; a scenario key has at most {MAX_KEY_SEGMENTS}"
            )));
        }
        let path: Vec<String> = key.trim().split('.').map(str::to_owned).collect();
        let valid_segment = |s: &String| {
            !s.is_empty()
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        };
        if !path.iter().all(valid_segment) {
            return Err(bad(
                "the key must be dot-separated names of letters, digits, `_` or `-`",
            ));
        }
        let mut value = parse_value(raw);
        if PATH_KEYS.contains(&key.trim()) {
            value = absolute_from_cwd(value).map_err(|m| bad(&m))?;
        }
        Ok(Self {
            arg: arg.to_owned(),
            path,
            value,
        })
    }

    pub fn key(&self) -> String {
        self.path.join(".")
    }

    /// Set the value in `table`, creating intermediate tables.
    pub fn apply(&self, table: &mut Table, file: &str) -> Result<(), ScenarioError> {
        let (leaf, parents) = self
            .path
            .split_last()
            .ok_or_else(|| self.err(file, "empty key"))?;
        let mut here = table;
        for (i, segment) in parents.iter().enumerate() {
            let entry = here
                .entry(segment.clone())
                .or_insert_with(|| Value::Table(Table::new()));
            here = match entry {
                Value::Table(t) => t,
                other => {
                    let prefix = self.path[..=i].join(".");
                    let kind = a_type(other);
                    return Err(self.err(file, &format!("`{prefix}` is {kind}, not a table")));
                }
            };
        }
        here.insert(leaf.clone(), self.value.clone());
        Ok(())
    }

    fn err(&self, file: &str, message: &str) -> ScenarioError {
        ScenarioError::Override {
            file: file.to_owned(),
            arg: shortened(&self.arg),
            message: message.to_owned(),
        }
    }
}

/// An argument as a message quotes it: whole, or its start and its length when it is long.
fn shortened(arg: &str) -> String {
    const SHOWN: usize = 80;
    if arg.chars().count() <= SHOWN {
        return arg.to_owned();
    }
    let head: String = arg.chars().take(SHOWN).collect();
    format!("{head}… ({} characters)", arg.chars().count())
}

/// The text as one TOML value (`9`, `true`, `"x"`, `[1, 2]`, `{ type = "park" }`), or else the
/// text itself as a string (`uphill`, `some name`).
pub fn parse_value(raw: &str) -> Value {
    let wrapped = format!("v = {raw}");
    match wrapped.parse::<Table>() {
        Ok(mut t) if t.len() == 1 => t.remove("v").unwrap_or_else(|| Value::String(raw.into())),
        _ => Value::String(raw.to_owned()),
    }
}

fn absolute_from_cwd(value: Value) -> Result<Value, String> {
    match value {
        Value::String(s) => {
            let abs = std::path::absolute(Path::new(&s))
                .map_err(|e| format!("cannot make `{s}` absolute: {e}"))?;
            Ok(Value::String(abs.to_string_lossy().into_owned()))
        }
        other => Ok(other),
    }
}

/// "an integer", "a table", ... for messages.
fn a_type(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a datetime",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// Parse the document, reporting syntax errors with line and column.
pub fn parse_document(text: &str, file: &str) -> Result<Table, ScenarioError> {
    text.parse::<Table>().map_err(|e| {
        let (line, column) = e
            .span()
            .map(|span| line_column(text, span.start))
            .unwrap_or((1, 1));
        ScenarioError::Syntax {
            file: file.to_owned(),
            line,
            column,
            message: plain_syntax(e.message().trim()),
        }
    })
}

/// The TOML reader's words for an integer it cannot hold, in the format's: TOML integers are
/// 64-bit signed.
fn plain_syntax(message: &str) -> String {
    if let Some(rest) = message.strip_prefix("invalid type: integer ")
        && rest.contains(" as i128")
    {
        let number = rest.split(' ').next().unwrap_or_default();
        return format!(
            "the integer {number} is out of TOML's range ({}..={})",
            i64::MIN,
            i64::MAX
        );
    }
    if message.contains("value was too large") || message.contains("value was too small") {
        return format!("{message}: TOML integers are {}..={}", i64::MIN, i64::MAX);
    }
    message.to_owned()
}

/// 1-based line and column (in characters) of a byte offset.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset.min(text.len())).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Tagged sections whose `type` may be left out, and the type it then is. Serde's internally
/// tagged enums need the tag, so it is filled into the merged table before deserializing; this
/// lets `--set terrain.slope_deg=20` work on a file without a `[terrain]` table.
const DEFAULT_TAGS: &[(&str, &str)] = &[("terrain", "plane"), ("controller", "none")];

/// Deserialize the merged table, turning the first serde error into problems with key paths.
pub(crate) fn deserialize(table: &Table) -> Result<Scenario, Vec<Problem>> {
    let mut table = table.clone();
    for (section, tag) in DEFAULT_TAGS {
        if let Some(Value::Table(t)) = table.get_mut(*section) {
            t.entry("type")
                .or_insert_with(|| Value::String((*tag).to_owned()));
        }
    }
    let table = &table;
    match serde_path_to_error::deserialize::<_, Scenario>(table.clone()) {
        Ok(s) => Ok(s),
        Err(e) => {
            let (path, message) = (key_path(e.path()), e.inner().message().to_owned());
            let message = name_expected::<Scenario>(table, &path, &message).unwrap_or(message);
            Err(diagnose_tagged(table, &path).unwrap_or_else(|| vec![problem(&path, &message)]))
        }
    }
}

/// Deserialize any strict table (a sweep file, say) the way a scenario is: the first serde error
/// becomes a problem at its key path, in the same plain words.
pub fn deserialize_strict<T: DeserializeOwned>(table: &Table) -> Result<T, Problem> {
    serde_path_to_error::deserialize::<_, T>(table.clone()).map_err(|e| {
        let (path, message) = (key_path(e.path()), e.inner().message().to_owned());
        let message = name_expected::<T>(table, &path, &message).unwrap_or(message);
        problem(&path, &message)
    })
}

/// Two serde answers that name neither what was wanted nor what was found, said plainly with the
/// value found: a key that takes one of a few names (`turn = "uphill"`) given something else
/// ("expected string only, found unit variant"; the names are learnt by reading the table again
/// as `T` with a name that is none of them), and a table that takes exactly one of its keys given
/// several ("wanted exactly 1 element, more than 1 element").
fn name_expected<T: DeserializeOwned>(table: &Table, path: &str, message: &str) -> Option<String> {
    let found = value_at(table, path)?;
    if message.contains("wanted exactly 1 element") {
        let keys: Vec<String> = found.as_table()?.keys().map(|k| format!("`{k}`")).collect();
        return Some(format!(
            "takes exactly one of its keys, found {}: {}",
            keys.len(),
            keys.join(", ")
        ));
    }
    if !(message.contains("unit variant") || message.contains("string only")) {
        return None;
    }
    let names = names_at::<T>(table, path).map_or_else(String::new, |n| format!(" ({n})"));
    Some(format!(
        "expected one of its names as a string{names}, found {} ({found})",
        a_type(found)
    ))
}

/// The names a key takes, as serde lists them for a name it does not know: "`uphill` or
/// `downhill`".
fn names_at<T: DeserializeOwned>(table: &Table, path: &str) -> Option<String> {
    const NONE_OF_THEM: &str = "\u{1}";
    let mut probe = table.clone();
    *value_at_mut(&mut probe, path)? = Value::String(NONE_OF_THEM.into());
    let err = serde_path_to_error::deserialize::<_, T>(probe).err()?;
    let message = err.inner().message().to_owned();
    let (_, names) = message.split_once(", expected ")?;
    Some(names.replace("one of ", ""))
}

fn value_at_mut<'t>(table: &'t mut Table, path: &str) -> Option<&'t mut Value> {
    let mut segments = path.split('.').map(split_indices);
    let (name, indices) = segments.next()?;
    let mut v = table.get_mut(name)?;
    for (name, indices) in std::iter::once(("", indices)).chain(segments) {
        if !name.is_empty() {
            v = v.as_table_mut()?.get_mut(name)?;
        }
        for i in array_indices(indices) {
            v = v.as_array_mut()?.get_mut(i?)?;
        }
    }
    Some(v)
}

/// The indices of `[2][0]`, each `None` if it is not a number.
fn array_indices(indices: &str) -> impl Iterator<Item = Option<usize>> + '_ {
    indices
        .split(['[', ']'])
        .filter(|s| !s.is_empty())
        .map(|i| i.parse().ok())
}

/// `name[2][0]` as `("name", "[2][0]")`.
fn split_indices(segment: &str) -> (&str, &str) {
    match segment.find('[') {
        Some(i) => (&segment[..i], &segment[i..]),
        None => (segment, ""),
    }
}

/// The value at a key path as [`key_path`] writes it (`a.b[2].c`).
fn value_at<'t>(table: &'t Table, path: &str) -> Option<&'t Value> {
    let mut segments = path.split('.').map(split_indices);
    let (name, indices) = segments.next()?;
    let mut v = table.get(name)?;
    for (name, indices) in std::iter::once(("", indices)).chain(segments) {
        if !name.is_empty() {
            v = v.as_table()?.get(name)?;
        }
        for i in array_indices(indices) {
            v = v.as_array()?.get(i?)?;
        }
    }
    Some(v)
}

/// Keys of a scenario that hold file paths (dotted, from the top of the file).
pub const FILE_KEYS: &[&str] = &[
    "chassis",
    "terrain.source.file",
    "controller.rule_base",
    "controller.fuzzy.rule_base",
    "controller.fmu",
    "expect.golden.file",
];

/// Make every file path in `value`, set at the dotted `key` of a scenario, absolute against
/// `base` (a value may be a whole table holding a path key: `controller = { rule_base = .. }`).
pub fn absolutize_file_keys(key: &str, value: &mut Value, base: &Path) {
    match value {
        Value::String(s) if FILE_KEYS.contains(&key) && Path::new(s.as_str()).is_relative() => {
            *s = base.join(s.as_str()).to_string_lossy().into_owned();
        }
        Value::Table(t) => {
            for (k, v) in t.iter_mut() {
                absolutize_file_keys(&format!("{key}.{k}"), v, base);
            }
        }
        _ => {}
    }
}

fn key_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path.iter() {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => {}
        }
    }
    out
}

/// A problem from a serde message at `path`, with the key named by "unknown/missing field"
/// appended to the path and the wording made plain.
fn problem(path: &str, message: &str) -> Problem {
    let join = |field: &str| {
        if path.is_empty() {
            field.to_owned()
        } else if path == field || path.ends_with(&format!(".{field}")) {
            path.to_owned() // the path already ends at the key
        } else {
            format!("{path}.{field}")
        }
    };
    if let Some(field) = backticked_after(message, "unknown field ") {
        let expected = message
            .split_once(", expected ")
            .map(|(_, e)| format!(" (expected {e})"))
            .unwrap_or_default();
        return Problem::new(join(&field), format!("unknown key{expected}"));
    }
    if let Some(field) = backticked_after(message, "missing field ") {
        return Problem::new(join(&field), "missing required key");
    }
    let key = if path.is_empty() { "(top level)" } else { path };
    Problem::new(key, plain_message(message))
}

fn backticked_after(message: &str, prefix: &str) -> Option<String> {
    let rest = message.strip_prefix(prefix)?.strip_prefix('`')?;
    rest.split_once('`').map(|(name, _)| name.to_owned())
}

/// "invalid type: string \"x\", expected f64" → "expected a number, found a string (\"x\")".
fn plain_message(message: &str) -> String {
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(prefix)
            && let Some((found, expected)) = rest.rsplit_once(", expected ")
        {
            return format!(
                "expected {}, found {}",
                plain_expected(expected),
                plain_found(found)
            );
        }
    }
    if let Some(rest) = message.strip_prefix("unknown variant ") {
        return format!("unknown value {rest}");
    }
    message.to_owned()
}

fn plain_expected(expected: &str) -> String {
    let at_most = |max: u64| format!("a non-negative integer up to {max}");
    match expected {
        "f64" | "f32" => "a number".to_owned(),
        "u8" => at_most(u8::MAX.into()),
        "u16" => at_most(u16::MAX.into()),
        e if e.starts_with("u32") => at_most(u32::MAX.into()),
        e if e.starts_with("u64") || e == "usize" => "a non-negative integer".to_owned(),
        "path string" => "a path (string)".to_owned(),
        e if e.starts_with("struct ") || e.starts_with("internally tagged enum") => {
            "a table".to_owned()
        }
        e => e.to_owned(),
    }
}

fn plain_found(found: &str) -> String {
    let detail = |kind: &str, rest: &str| {
        let v = rest.trim().trim_matches('`');
        if v.is_empty() {
            kind.to_owned()
        } else {
            format!("{kind} ({v})")
        }
    };
    if let Some(rest) = found.strip_prefix("string ") {
        detail("a string", rest)
    } else if let Some(rest) = found.strip_prefix("integer ") {
        detail("an integer", rest)
    } else if let Some(rest) = found.strip_prefix("floating point ") {
        detail("a float", rest)
    } else if let Some(rest) = found.strip_prefix("boolean ") {
        detail("a boolean", rest)
    } else if found == "map" {
        "a table".to_owned()
    } else if found == "sequence" {
        "an array".to_owned()
    } else {
        found.to_owned()
    }
}

/// Serde reads an internally tagged enum (`[manoeuvre] type = ...`) through a buffer, which
/// loses the key path inside it. When the failure lies in one of our tagged sections, read the
/// section again as the variant's own struct to find the exact keys, and name every unknown key
/// at once (switching `type` with `--set` typically leaves several behind).
fn diagnose_tagged(table: &Table, path: &str) -> Option<Vec<Problem>> {
    let section = path.split(['.', '[']).next()?;
    if !KNOWN_TAGS.iter().any(|(s, _)| *s == section) {
        return None; // not one of ours (the controller's is its own): serde's message stands
    }
    let sub = match table.get(section)? {
        Value::Table(t) => t,
        other => {
            let found = a_type(other);
            return Some(vec![Problem::new(
                section,
                format!("expected a table, found {found}"),
            )]);
        }
    };
    let type_key = format!("{section}.type");
    let Some(tag) = sub.get("type") else {
        return Some(vec![Problem::new(
            type_key,
            "missing required key (it selects the kind)",
        )]);
    };
    let Some(tag) = tag.as_str() else {
        let found = a_type(tag);
        return Some(vec![Problem::new(
            type_key,
            format!("expected a string, found {found}"),
        )]);
    };
    if !KNOWN_TAGS.contains(&(section, tag)) {
        let expected: Vec<String> = KNOWN_TAGS
            .iter()
            .filter(|(s, _)| *s == section)
            .map(|(_, t)| format!("`{t}`"))
            .collect();
        let message = format!(
            "unknown type `{tag}`, expected one of {}",
            expected.join(", ")
        );
        return Some(vec![Problem::new(type_key, message)]);
    }
    let mut rest = sub.clone();
    rest.remove("type");
    let problems = match (section, tag) {
        ("terrain", "plane") => check::<PlaneTerrain>(&rest),
        ("terrain", "heightfield") => check::<HeightfieldTerrain>(&rest),
        ("manoeuvre", "drive_turn") => check::<DriveTurn>(&rest),
        ("manoeuvre", "tilt_table") => check::<TiltTable>(&rest),
        ("manoeuvre", "steady_circle") => check::<SteadyCircle>(&rest),
        ("manoeuvre", "park") => check::<Park>(&rest),
        _ => None,
    }?;
    Some(
        problems
            .into_iter()
            .map(|p| Problem::new(format!("{section}.{}", p.key), p.message))
            .map(|p| note_type(p, section, tag))
            .collect(),
    )
}

const KNOWN_TAGS: &[(&str, &str)] = &[
    ("terrain", "plane"),
    ("terrain", "heightfield"),
    ("manoeuvre", "drive_turn"),
    ("manoeuvre", "tilt_table"),
    ("manoeuvre", "steady_circle"),
    ("manoeuvre", "park"),
];

fn note_type(p: Problem, section: &str, tag: &str) -> Problem {
    if p.message.starts_with("unknown key") {
        let message = p.message.replacen(
            "unknown key",
            &format!("unknown key for {section} type `{tag}`"),
            1,
        );
        Problem::new(p.key, message)
    } else {
        p
    }
}

/// The problems of reading `rest` as a `T`, or `None` if it reads.
fn check<T: DeserializeOwned>(rest: &Table) -> Option<Vec<Problem>> {
    let err = serde_path_to_error::deserialize::<_, T>(rest.clone()).err()?;
    let path = key_path(err.path());
    let message = err.inner().message();
    let first = problem(
        &path,
        &name_expected::<T>(rest, &path, message).unwrap_or_else(|| message.to_owned()),
    );
    let fields = struct_fields::<T>();
    if !first.message.starts_with("unknown key") || fields.is_empty() {
        return Some(vec![first]);
    }
    let expected = first
        .message
        .strip_prefix("unknown key")
        .unwrap_or_default()
        .to_owned();
    // Every unknown key at this level, in the table's (sorted) order.
    let unknown: Vec<Problem> = rest
        .keys()
        .filter(|k| !fields.contains(&k.as_str()))
        .map(|k| Problem::new(k.clone(), format!("unknown key{expected}")))
        .collect();
    Some(if unknown.is_empty() {
        vec![first]
    } else {
        unknown
    })
}

/// The field names serde's derive gives a struct, read by asking it to deserialize from a
/// deserializer that only records the `fields` argument of `deserialize_struct`.
fn struct_fields<T: DeserializeOwned>() -> &'static [&'static str] {
    let mut fields: &'static [&'static str] = &[];
    let _ = T::deserialize(FieldNames(&mut fields));
    fields
}

struct FieldNames<'a>(&'a mut &'static [&'static str]);

impl<'de> serde::Deserializer<'de> for FieldNames<'_> {
    type Error = serde::de::value::Error;

    fn deserialize_any<V: serde::de::Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
        Err(serde::de::Error::custom("field names only"))
    }

    fn deserialize_struct<V: serde::de::Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, Self::Error> {
        *self.0 = fields;
        Err(serde::de::Error::custom("field names only"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

/// Make a path from the file absolute, relative to the scenario's directory. An empty path is
/// refused: joined to the directory it would name the directory itself.
pub(crate) fn resolve_path(path: &Path, base_dir: &Path) -> Result<PathBuf, String> {
    if path.as_os_str().is_empty() {
        return Err("empty: name a file, relative to the scenario file's folder".to_owned());
    }
    std::path::absolute(base_dir.join(path))
        .map_err(|e| format!("cannot make `{}` absolute: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_as_toml_or_fall_back_to_strings() {
        assert_eq!(parse_value("9"), Value::Integer(9));
        assert_eq!(parse_value("9.5"), Value::Float(9.5));
        assert_eq!(parse_value("true"), Value::Boolean(true));
        assert_eq!(parse_value("uphill"), Value::String("uphill".into()));
        assert_eq!(parse_value("\"9\""), Value::String("9".into()));
        assert_eq!(parse_value("a b"), Value::String("a b".into()));
        // A value cannot smuggle in a second key.
        assert_eq!(parse_value("1\nx = 2"), Value::String("1\nx = 2".into()));
        assert!(parse_value("{ type = \"park\" }").is_table());
    }

    #[test]
    fn line_and_column_are_one_based() {
        assert_eq!(line_column("ab\ncd", 0), (1, 1));
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
    }

    #[test]
    fn plain_messages() {
        assert_eq!(
            plain_message("invalid type: string \"fast\", expected f64"),
            "expected a number, found a string (\"fast\")"
        );
        assert_eq!(
            plain_message("invalid value: integer `-1`, expected u64"),
            "expected a non-negative integer, found an integer (-1)"
        );
    }

    #[test]
    fn struct_fields_are_introspected() {
        assert_eq!(struct_fields::<Park>(), &["duration_s", "brakes"]);
    }
}
