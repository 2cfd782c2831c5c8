//! A small XML writer for the exports: elements with attributes in the order given, comments,
//! two-space indentation, and numbers written the same way every time, so an export of the same
//! machine is the same bytes.

/// One attribute: its name and its value, unescaped.
pub type Attr<'a> = (&'a str, String);

/// An XML document being written, element by element.
#[derive(Debug)]
pub struct Xml {
    out: String,
    open: Vec<&'static str>,
}

impl Default for Xml {
    fn default() -> Self {
        Self::new()
    }
}

impl Xml {
    /// A document with its declaration.
    pub fn new() -> Self {
        Self {
            out: "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n".to_string(),
            open: Vec::new(),
        }
    }

    fn indent(&mut self) {
        for _ in 0..self.open.len() {
            self.out.push_str("  ");
        }
    }

    fn tag(&mut self, tag: &str, attrs: &[Attr<'_>], end: &str) {
        self.indent();
        self.out.push('<');
        self.out.push_str(tag);
        for (name, value) in attrs {
            self.out.push(' ');
            self.out.push_str(name);
            self.out.push_str("=\"");
            self.out.push_str(&escape(value));
            self.out.push('"');
        }
        self.out.push_str(end);
        self.out.push('\n');
    }

    /// `<tag ...>`, closed by the next [`Xml::close`] at this depth.
    pub fn open(&mut self, tag: &'static str, attrs: &[Attr<'_>]) {
        self.tag(tag, attrs, ">");
        self.open.push(tag);
    }

    /// `<tag .../>`.
    pub fn empty(&mut self, tag: &str, attrs: &[Attr<'_>]) {
        self.tag(tag, attrs, "/>");
    }

    /// The innermost open element's end tag.
    pub fn close(&mut self) {
        let tag = self
            .open
            .pop()
            .unwrap_or_else(|| unreachable!("every close follows an open"));
        self.indent();
        self.out.push_str("</");
        self.out.push_str(tag);
        self.out.push_str(">\n");
    }

    /// A comment, one line of the document per line of `text`, at the present depth. A `--`,
    /// which a comment may not hold, is written `- -`.
    pub fn comment(&mut self, text: &str) {
        let lines: Vec<&str> = text.lines().collect();
        if let [line] = lines[..] {
            self.indent();
            self.out
                .push_str(&format!("<!-- {} -->\n", comment_safe(line)));
            return;
        }
        self.indent();
        self.out.push_str("<!--\n");
        for line in lines {
            if line.is_empty() {
                self.out.push('\n');
            } else {
                self.indent();
                self.out.push_str("  ");
                self.out.push_str(&comment_safe(line));
                self.out.push('\n');
            }
        }
        self.indent();
        self.out.push_str("-->\n");
    }

    /// The document; every element must be closed.
    pub fn finish(self) -> String {
        debug_assert!(self.open.is_empty(), "unclosed: {:?}", self.open);
        self.out
    }
}

fn escape(value: &str) -> String {
    value
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn comment_safe(line: &str) -> String {
    let mut s = line.to_string();
    while s.contains("--") {
        s = s.replace("--", "- -");
    }
    if s.ends_with('-') {
        s.push(' ');
    }
    s
}

/// A length, angle or other computed number to the nanometre (nine decimals, trailing zeros
/// dropped): placements computed in f64 carry no noise into the file.
pub fn num(v: f64) -> String {
    let s = format!("{v:.9}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

/// A value as given (a parameter of the chassis or of the simulator): Rust's shortest form that
/// reads back to the same number.
pub fn exact(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else {
        format!("{v}")
    }
}

/// A value the physics engine holds in single precision (masses, inertias, CMs, its servo
/// gains), in the shortest form that reads back to that single-precision number.
pub fn single(v: f64) -> String {
    let v = v as f32;
    if v == 0.0 {
        "0".to_string()
    } else {
        format!("{v}")
    }
}

/// Numbers separated by spaces, each written by `f`.
pub fn list(values: &[f64], f: fn(f64) -> String) -> String {
    values.iter().map(|&v| f(v)).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_without_noise() {
        assert_eq!(num(0.1 + 0.2), "0.3");
        assert_eq!(num(-1e-12), "0");
        assert_eq!(num(30.0), "30");
        assert_eq!(num(-0.55), "-0.55");
        assert_eq!(exact(4.0e-11), "0.00000000004");
        assert_eq!(single(f64::from(17.1_f32)), "17.1");
        assert_eq!(list(&[1.0, 0.5], num), "1 0.5");
    }

    #[test]
    fn elements_nest_and_escape() {
        let mut x = Xml::new();
        x.comment("a -- b");
        x.open("a", &[("n", "x<y & \"z\"".into())]);
        x.empty("b", &[]);
        x.comment("one\ntwo");
        x.close();
        let text = x.finish();
        assert!(text.contains("<!-- a - - b -->"), "{text}");
        assert!(
            text.contains("<a n=\"x&lt;y &amp; &quot;z&quot;\">"),
            "{text}"
        );
        assert!(text.contains("\n  <b/>\n"), "{text}");
        assert!(text.ends_with("</a>\n"), "{text}");
    }
}
