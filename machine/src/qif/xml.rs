//! A small XML writer: elements opened and closed in order, text and attributes escaped,
//! numbers in the shortest form that reads back to the same `f64` (Rust's `Display`, which
//! never uses an exponent: valid `xs:decimal` and `xs:double`).

use std::fmt::Write as _;

/// An XML document being written, with the first non-finite number met (a QIF value cannot be
/// NaN or infinite; [`Xml::finish`] reports it).
pub(super) struct Xml {
    out: String,
    open: Vec<String>,
    bad: Option<String>,
}

/// Escapes `&`, `<`, `>`, `"` and drops the characters XML 1.0 cannot hold.
pub(super) fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\t' | '\n' | '\r' => s.push(c),
            c if (c as u32) < 0x20 || c == '\u{fffe}' || c == '\u{ffff}' => s.push('\u{fffd}'),
            c => s.push(c),
        }
    }
    s
}

/// The most digits an `xs:decimal` may have for libxml2 (`xmllint`), whose decimals hold 24.
const DIGITS: usize = 24;

/// A finite number as `xs:decimal` text: the shortest text that reads back to `x` (Rust's
/// `Display`, no exponent) when it has at most [`DIGITS`] digits, which holds for every
/// |x| ≥ 1e-7; a smaller number is rounded to 23 decimals (an absolute change below 5e-24).
pub(super) fn decimal(x: f64) -> String {
    let s = format!("{x}");
    let digits = s.bytes().filter(u8::is_ascii_digit).count();
    let s = if digits > DIGITS {
        let t = format!("{x:.23}");
        let t = t.trim_end_matches('0').trim_end_matches('.').to_string();
        t
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

impl Xml {
    /// A document with its XML declaration.
    pub(super) fn new() -> Self {
        Self {
            out: String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"),
            open: Vec::new(),
            bad: None,
        }
    }

    fn indent(&mut self) {
        for _ in 0..self.open.len() {
            self.out.push_str("  ");
        }
    }

    fn start(&mut self, tag: &str, attrs: &[(&str, String)]) {
        self.indent();
        let _ = write!(self.out, "<{tag}");
        for (k, v) in attrs {
            let _ = write!(self.out, " {k}=\"{}\"", escape(v));
        }
    }

    /// Opens `<tag attrs…>`.
    pub(super) fn open(&mut self, tag: &str, attrs: &[(&str, String)]) {
        self.start(tag, attrs);
        self.out.push_str(">\n");
        self.open.push(tag.to_string());
    }

    /// Closes the innermost open element.
    pub(super) fn close(&mut self) {
        if let Some(tag) = self.open.pop() {
            self.indent();
            let _ = writeln!(self.out, "</{tag}>");
        }
    }

    /// `<tag attrs…>text</tag>` (text escaped).
    pub(super) fn leaf_with(&mut self, tag: &str, attrs: &[(&str, String)], text: &str) {
        self.start(tag, attrs);
        let _ = writeln!(self.out, ">{}</{tag}>", escape(text));
    }

    /// `<tag>text</tag>`.
    pub(super) fn leaf(&mut self, tag: &str, text: &str) {
        self.leaf_with(tag, &[], text);
    }

    /// `<tag/>`.
    pub(super) fn empty(&mut self, tag: &str) {
        self.start(tag, &[]);
        self.out.push_str("/>\n");
    }

    /// A number as text; a non-finite one is remembered (where: `what`) and written as 0.
    pub(super) fn num(&mut self, x: f64, what: &str) -> String {
        if x.is_finite() {
            decimal(x)
        } else {
            if self.bad.is_none() {
                self.bad = Some(format!("{what} is {x}"));
            }
            "0".into()
        }
    }

    /// Numbers separated by spaces.
    pub(super) fn nums(&mut self, xs: impl IntoIterator<Item = f64>, what: &str) -> String {
        let mut s = String::new();
        for (i, x) in xs.into_iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            let t = self.num(x, what);
            s.push_str(&t);
        }
        s
    }

    /// `<tag>number</tag>`.
    pub(super) fn leaf_num(&mut self, tag: &str, x: f64) {
        let t = self.num(x, tag);
        self.leaf(tag, &t);
    }

    /// `<tag>x y z</tag>`.
    pub(super) fn leaf_vec(&mut self, tag: &str, v: &nalgebra::Vector3<f64>) {
        let t = self.nums(v.iter().copied(), tag);
        self.leaf(tag, &t);
    }

    /// The text, or what was not finite.
    pub(super) fn finish(mut self) -> Result<String, String> {
        while !self.open.is_empty() {
            self.close();
        }
        match self.bad {
            Some(b) => Err(b),
            None => Ok(self.out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_exactly_and_never_use_exponents() {
        let mut x = Xml::new();
        for v in [
            0.1,
            1.0 / 3.0,
            1234.5678901234567,
            -2.5e-7,
            1e-7,
            9.87654321e12,
        ] {
            let t = x.num(v, "v");
            assert!(!t.contains('e') && !t.contains('E'), "{t}");
            assert!(
                t.bytes().filter(u8::is_ascii_digit).count() <= DIGITS,
                "{t}"
            );
            assert_eq!(t.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{t}");
        }
        // Below 1e-7 the text is rounded to 23 decimals.
        for v in [4.8789097761855225e-17, -7.5e-31, 1e-300, f64::MIN_POSITIVE] {
            let t = x.num(v, "v");
            assert!(
                t.bytes().filter(u8::is_ascii_digit).count() <= DIGITS,
                "{t}"
            );
            assert!((t.parse::<f64>().unwrap() - v).abs() <= 5e-24, "{t}");
        }
        assert_eq!(x.num(-0.0, "v"), "0");
        assert!(x.finish().is_ok());
    }

    #[test]
    fn a_non_finite_number_is_an_error_naming_it() {
        let mut x = Xml::new();
        x.leaf_num("Value", f64::NAN);
        assert_eq!(x.finish().unwrap_err(), "Value is NaN");
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(
            escape("a<b & \"c\">\u{1}"),
            "a&lt;b &amp; &quot;c&quot;&gt;\u{fffd}"
        );
    }
}
