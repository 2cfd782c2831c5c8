//! The FMU archive read before it is unpacked: its directory checked against limits, and its
//! model description's XML checked, so that a hostile or broken archive is refused with what
//! is wrong and where, before anything is written or allocated for it.
//!
//! The FMI crate unpacks the whole archive into a temporary folder and trusts each entry's
//! declared size (a symbolic link's target is read into memory of that size): an entry that
//! declares 2⁶² bytes would abort the process, and the folder would stay behind. Checked here
//! first, a refused archive is never unpacked.

use super::error::FmuError;
use std::io::Read as _;
use std::path::Path;

/// The most entries an FMU may hold (a model description, binaries for a few platforms,
/// sources, documentation and resources: a few hundred for the largest exported models).
pub const MAX_ENTRIES: usize = 10_000;
/// The most one unpacked entry may take (a platform binary of a large exported model is tens
/// of megabytes).
pub const MAX_ENTRY_BYTES: u64 = 512 << 20;
/// The most the whole archive may take unpacked.
pub const MAX_TOTAL_BYTES: u64 = 2 << 30;
/// The model description file at the archive's root.
pub const MODEL_DESCRIPTION: &str = "modelDescription.xml";

/// Checks the archive `fmu` (a file that exists): a zip archive of at most [`MAX_ENTRIES`]
/// entries, each a file or folder (no symbolic link) inside the archive's folder, of at most
/// [`MAX_ENTRY_BYTES`] and [`MAX_TOTAL_BYTES`] in all, with a `modelDescription.xml` that is
/// well-formed XML. Returns that model description's text.
pub fn check(fmu: &Path) -> Result<String, FmuError> {
    let file = std::fs::File::open(fmu).map_err(|error| FmuError::Read {
        fmu: fmu.to_path_buf(),
        error,
    })?;
    check_reader(fmu, std::io::BufReader::new(file))
}

/// [`check`] on the archive's bytes read from `reader`; `fmu` names it in the errors.
fn check_reader<R: std::io::Read + std::io::Seek>(
    fmu: &Path,
    reader: R,
) -> Result<String, FmuError> {
    let refuse = |message: String| FmuError::Archive {
        fmu: fmu.to_path_buf(),
        message,
    };
    let mut archive =
        zip::ZipArchive::new(reader).map_err(|e| refuse(format!("not a zip archive: {e}")))?;
    if archive.len() > MAX_ENTRIES {
        return Err(refuse(format!(
            "{} entries, more than the {MAX_ENTRIES} an FMU may hold",
            archive.len()
        )));
    }
    let mut total: u64 = 0;
    for i in 0..archive.len() {
        let entry = archive
            .by_index_raw(i)
            .map_err(|e| refuse(format!("entry {i} cannot be read: {e}")))?;
        let name = entry.name().to_owned();
        if entry.is_symlink() {
            return Err(refuse(format!(
                "entry `{name}` is a symbolic link, which an FMU may not hold"
            )));
        }
        if entry.enclosed_name().is_none() {
            return Err(refuse(format!(
                "entry `{name}` is not a path inside the archive's folder (absolute, or with `..`)"
            )));
        }
        let size = entry.size();
        if size > MAX_ENTRY_BYTES {
            return Err(refuse(format!(
                "entry `{name}` declares {size} bytes unpacked, more than the {MAX_ENTRY_BYTES} \
                 one entry may take"
            )));
        }
        total = total.saturating_add(size);
        if total > MAX_TOTAL_BYTES {
            return Err(refuse(format!(
                "its entries declare more than {MAX_TOTAL_BYTES} bytes unpacked in all (at entry \
                 `{name}`)"
            )));
        }
    }
    let mut xml = String::new();
    match archive.by_name(MODEL_DESCRIPTION) {
        Ok(entry) => entry
            .take(MAX_ENTRY_BYTES)
            .read_to_string(&mut xml)
            .map_err(|e| refuse(format!("{MODEL_DESCRIPTION} cannot be read: {e}")))?,
        Err(zip::result::ZipError::FileNotFound) => {
            return Err(refuse(format!(
                "no {MODEL_DESCRIPTION} at the archive's root"
            )));
        }
        Err(e) => return Err(refuse(format!("{MODEL_DESCRIPTION} cannot be read: {e}"))),
    };
    if let Some(problem) = xml_problem(&xml).or_else(|| fmi3_variable_unit(&xml)) {
        return Err(refuse(format!("{MODEL_DESCRIPTION}: {problem}")));
    }
    Ok(xml)
}

/// An FMI 3.0 float variable with a `unit` attribute of its own, which the FMI 3.0 standard
/// allows but the FMI crate's reader refuses without naming the variable: named here, with its
/// line and what to write instead.
fn fmi3_variable_unit(xml: &str) -> Option<String> {
    use xmlparser::{ElementEnd, Token};
    let mut fmi3 = false;
    let mut element = "";
    let mut start = 0;
    let (mut name, mut unit): (Option<&str>, Option<&str>) = (None, None);
    for token in xmlparser::Tokenizer::from(xml) {
        match token.ok()? {
            Token::ElementStart { local, span, .. } => {
                element = local.as_str();
                start = span.start();
                (name, unit) = (None, None);
            }
            Token::Attribute { local, value, .. } => match (element, local.as_str()) {
                ("fmiModelDescription", "fmiVersion") => fmi3 = value.as_str().starts_with('3'),
                ("Float32" | "Float64", "name") => name = Some(value.as_str()),
                ("Float32" | "Float64", "unit") => unit = Some(value.as_str()),
                _ => {}
            },
            Token::ElementEnd {
                end: ElementEnd::Open | ElementEnd::Empty,
                ..
            } if fmi3 && unit.is_some() => {
                let (line, _) = line_column(xml, start);
                return Some(format!(
                    "line {line}: variable `{}` declares its unit (`unit=\"{}\"`) on itself, \
                     which this loader cannot read in FMI 3.0: declare a `Float64Type` with that \
                     unit and name it in the variable's `declaredType`",
                    name.unwrap_or("(no name)"),
                    unit.unwrap_or_default()
                ));
            }
            _ => {}
        }
    }
    None
}

/// What makes `xml` unreadable, with its line and column: not well-formed, or a reference to
/// an entity XML does not define (which the FMI crate's reader refuses without saying where).
fn xml_problem(xml: &str) -> Option<String> {
    use xmlparser::Token;
    for token in xmlparser::Tokenizer::from(xml) {
        let span = match token {
            Err(e) => return Some(format!("not well-formed XML: {e}")),
            Ok(Token::Attribute { value, .. }) => value,
            Ok(Token::Text { text }) => text,
            Ok(_) => continue,
        };
        let text = span.as_str();
        let mut from = 0;
        while let Some(at) = text[from..].find('&').map(|i| from + i) {
            let end = text[at..].find(';').map(|i| at + i);
            let reference = end.map_or(&text[at..], |end| &text[at..=end]);
            let name = reference.trim_start_matches('&').trim_end_matches(';');
            let known = matches!(name, "amp" | "lt" | "gt" | "quot" | "apos")
                || name
                    .strip_prefix("#x")
                    .map(|h| u32::from_str_radix(h, 16))
                    .or_else(|| name.strip_prefix('#').map(str::parse::<u32>))
                    .is_some_and(|c| c.ok().and_then(char::from_u32).is_some());
            if end.is_none() || !known {
                let (line, column) = line_column(xml, span.start() + at);
                let shown: String = reference.chars().take(24).collect();
                return Some(format!(
                    "line {line}, column {column}: `{shown}` is not an XML entity (XML has \
                     &amp; &lt; &gt; &quot; &apos; and character references &#...;)"
                ));
            }
            from = at + reference.len();
        }
    }
    None
}

/// The 1-based line and column (in characters) of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use std::io::{Cursor, Write as _};
    use zip::write::SimpleFileOptions;

    const XML: &str = "<fmiModelDescription fmiVersion=\"2.0\"/>";

    /// An archive of `entries` (name, bytes), with a well-formed model description unless
    /// `entries` names one, and a symbolic link when `link` is given.
    fn archive(entries: &[(&str, &[u8])], link: Option<&str>) -> Vec<u8> {
        let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
        let stored =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
        if !entries.iter().any(|(n, _)| *n == MODEL_DESCRIPTION) {
            zip.start_file(MODEL_DESCRIPTION, stored).unwrap();
            zip.write_all(XML.as_bytes()).unwrap();
        }
        for (name, bytes) in entries {
            zip.start_file(*name, stored).unwrap();
            zip.write_all(bytes).unwrap();
        }
        if let Some(name) = link {
            zip.add_symlink(name, "/etc/passwd", stored).unwrap();
        }
        zip.finish().unwrap().into_inner()
    }

    fn refusal(bytes: Vec<u8>) -> String {
        match check_reader(Path::new("c.fmu"), Cursor::new(bytes)) {
            Ok(_) => String::from("accepted"),
            Err(e) => e.to_string(),
        }
    }

    /// Sets the unpacked size the central directory declares for every entry.
    fn declare_size(mut bytes: Vec<u8>, size: u32) -> Vec<u8> {
        let signature = 0x0201_4b50_u32.to_le_bytes();
        let mut i = 0;
        while i + 28 <= bytes.len() {
            if bytes[i..i + 4] == signature {
                bytes[i + 24..i + 28].copy_from_slice(&size.to_le_bytes());
            }
            i += 1;
        }
        bytes
    }

    #[test]
    fn a_well_formed_archive_gives_its_model_description() {
        let ok = check_reader(
            Path::new("c.fmu"),
            Cursor::new(archive(&[("binaries/x", b"1")], None)),
        );
        assert_eq!(ok.unwrap(), XML);
    }

    #[test]
    fn links_paths_out_and_absurd_sizes_are_refused_naming_the_entry() {
        let e = refusal(archive(&[], Some("binaries/linux64/c.so")));
        assert!(
            e.contains("c.fmu") && e.contains("`binaries/linux64/c.so` is a symbolic link"),
            "{e}"
        );
        let e = refusal(archive(&[("../outside.txt", b"x")], None));
        assert!(e.contains("`../outside.txt` is not a path inside"), "{e}");
        let e = refusal(declare_size(
            archive(&[("big.bin", b"x")], None),
            u32::MAX - 1,
        ));
        assert!(
            e.contains("declares 4294967294 bytes") && e.contains("one entry"),
            "{e}"
        );
        let e = refusal(archive(&[(MODEL_DESCRIPTION, b"<a>&nope;</a>")], None));
        assert!(
            e.contains("modelDescription.xml: line 1, column 4: `&nope;`"),
            "{e}"
        );
        let e = refusal(b"PK not a zip".to_vec());
        assert!(e.contains("not a zip archive"), "{e}");
    }

    #[test]
    fn an_archive_without_a_model_description_says_so() {
        let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
        zip.start_file("readme.txt", SimpleFileOptions::default())
            .unwrap();
        let e = refusal(zip.finish().unwrap().into_inner());
        assert!(
            e.contains("no modelDescription.xml at the archive's root"),
            "{e}"
        );
    }

    #[test]
    fn an_unknown_entity_is_found_at_its_line_and_column() {
        let xml = "<a>\n  <b x=\"1 &amp; 2\" y=\"&bogus;\"/>\n</a>";
        let p = xml_problem(xml).unwrap_or_default();
        assert!(
            p.contains("line 2, column 23") && p.contains("`&bogus;`"),
            "{p}"
        );
        assert_eq!(xml_problem("<a t=\"&#x41;&#66;&lt;\">&gt;</a>"), None);
        let p = xml_problem("<a>&#xD800;</a>").unwrap_or_default();
        assert!(p.contains("line 1, column 4"), "{p}");
    }

    #[test]
    fn an_fmi3_variable_with_its_own_unit_is_named() {
        let xml = "<fmiModelDescription fmiVersion=\"3.0\">\n<ModelVariables>\n\
                   <Float64 name=\"u\" valueReference=\"1\"/>\n\
                   <Float64 name=\"lean\" valueReference=\"2\" unit=\"rad\"/>\n\
                   </ModelVariables></fmiModelDescription>";
        let p = fmi3_variable_unit(xml).unwrap_or_default();
        assert!(
            p.contains("line 4: variable `lean`") && p.contains("`unit=\"rad\"`"),
            "{p}"
        );
        let fmi2 = xml.replace("3.0", "2.0");
        assert_eq!(fmi3_variable_unit(&fmi2), None, "FMI 2.0 units are read");
    }

    #[test]
    fn malformed_xml_is_refused_with_its_place() {
        let p = xml_problem("<a>\n<b x=1/></a>").unwrap_or_default();
        assert!(p.contains("not well-formed") && p.contains("2:"), "{p}");
    }
}
