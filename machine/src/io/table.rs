//! Delimited text (CSV) through the `csv` crate, forgiving the ordinary: a UTF-8 byte-order
//! mark, CRLF line ends, quoted fields, `#` comment lines (also indented), blank lines and spaces
//! around fields. A row with another number of fields than the header is an error naming its
//! line.

use super::error::InputError;

/// A header and its rows, each with its 1-based line number in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The header fields as written (trimmed).
    pub header: Vec<String>,
    /// The header's line.
    pub header_line: usize,
    /// (line, fields) of each data row.
    pub rows: Vec<(usize, Vec<String>)>,
}

/// A value of a file for a message: control characters escaped, at most 40 characters.
pub fn show(value: &str) -> String {
    let escaped: String = value.escape_debug().collect();
    let mut chars = escaped.chars();
    let head: String = chars.by_ref().take(40).collect();
    if chars.next().is_some() {
        format!("{head}…")
    } else {
        head
    }
}

/// The text without a leading byte-order mark.
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// The probe-plan columns a points file may carry besides its own (ignored by the readers).
pub(crate) const PLAN_COLUMNS: [&str; 6] = ["nx", "ny", "nz", "start_x", "start_y", "start_z"];

impl Table {
    /// Every header field is one of `known` (case-insensitive) or a probe-plan column; otherwise
    /// an error naming the column, `known` listed, so that a misspelled column is never lost.
    pub(crate) fn check_columns(&self, file: &str, known: &[&str]) -> Result<(), InputError> {
        let Some((k, h)) = self.header.iter().enumerate().find(|(_, h)| {
            !known
                .iter()
                .chain(PLAN_COLUMNS.iter())
                .any(|n| h.eq_ignore_ascii_case(n))
        }) else {
            return Ok(());
        };
        Err(InputError::new(
            file,
            self.header_line,
            format!(
                "column {} '{}' is not one of {} (or the probe-plan columns {}); a misspelled column would be lost",
                k + 1,
                show(h),
                known.join(", "),
                PLAN_COLUMNS.join(", ")
            ),
        ))
    }

    /// Reads comma-separated text; `file` names it in errors. An empty file (or one of comments
    /// only) has no header: an error.
    pub fn read(text: &str, file: &str) -> Result<Self, InputError> {
        let text = strip_bom(text);
        // Indented comment lines become blank (line numbers stay), so that '#' after spaces is
        // a comment as well.
        let cleaned: String = text
            .split_inclusive('\n')
            .map(|l| {
                if l.trim_start().starts_with('#') {
                    if l.ends_with("\r\n") {
                        "\r\n"
                    } else if l.ends_with('\n') {
                        "\n"
                    } else {
                        ""
                    }
                } else {
                    l
                }
            })
            .collect();
        let lines = LineIndex::new(&cleaned);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(cleaned.as_bytes());
        let mut header: Option<(usize, Vec<String>)> = None;
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = e.position().map_or(0, |p| lines.line_of(p.byte() as usize));
                InputError::new(file, line, format!("unreadable CSV: {e}"))
            })?;
            let line = record
                .position()
                .map_or(0, |p| lines.line_of(p.byte() as usize));
            let fields: Vec<String> = record.iter().map(str::to_string).collect();
            if let Some(k) = fields.iter().position(|f| f.contains(['\n', '\r'])) {
                return Err(InputError::new(
                    file,
                    line,
                    format!(
                        "field {} runs past the end of its line: a quote (\") is not closed",
                        k + 1
                    ),
                ));
            }
            if fields.iter().all(String::is_empty) {
                continue;
            }
            match &header {
                None => header = Some((line, fields)),
                Some((_, h)) => {
                    if fields.len() != h.len() {
                        return Err(InputError::new(
                            file,
                            line,
                            format!(
                                "{} fields, but the header names {} ({})",
                                fields.len(),
                                h.len(),
                                h.join(",")
                            ),
                        ));
                    }
                    rows.push((line, fields));
                }
            }
        }
        let Some((header_line, header)) = header else {
            return Err(InputError::new(
                file,
                0,
                "no header line found (the file is empty or all comments)",
            ));
        };
        Ok(Self {
            header,
            header_line,
            rows,
        })
    }

    /// The index of the column named `name` (case-insensitive).
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header
            .iter()
            .position(|h| h.eq_ignore_ascii_case(name))
    }
}

/// Line numbers of byte offsets. The `csv` crate counts neither blank nor comment lines, nor
/// CRLF line ends, in its own line numbers; the byte at which it began a record is exact, and
/// the record's line is the first non-blank line starting there or after.
struct LineIndex<'t> {
    text: &'t str,
    starts: Vec<usize>,
}

impl<'t> LineIndex<'t> {
    fn new(text: &'t str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Self { text, starts }
    }

    /// The 1-based line of the record whose parsing began at byte `b`.
    fn line_of(&self, b: usize) -> usize {
        let mut i = self.starts.partition_point(|&s| s < b);
        while i + 1 < self.starts.len() {
            let line = &self.text[self.starts[i]..self.starts[i + 1]];
            if !line.trim().is_empty() {
                break;
            }
            i += 1;
        }
        i + 1
    }
}

/// A hint for a header whose columns are not separated by commas: the separator it uses
/// (semicolon, tab), or nothing.
pub(crate) fn separator_hint(header: &str) -> String {
    for (c, name) in [(';', "semicolons"), ('\t', "tabs"), ('|', "bars")] {
        if header.contains(c) {
            return format!(": separate the columns with commas (this header uses {name}; a decimal comma is not read either)");
        }
    }
    String::new()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_numbers_count_blank_comment_and_crlf_lines() {
        for (text, lines) in [
            ("a,b\n1,2\n\n3,4\n", vec![2, 4]),
            ("a,b\n1,2\n# c\n   # d\n3,4\n", vec![2, 5]),
            ("a,b\r\n1,2\r\n\r\n3,4\r\n", vec![2, 4]),
            ("\u{feff}# x\r\na,b\r\n\"1\", 2 \r\n", vec![3]),
        ] {
            let t = Table::read(text, "t.csv").unwrap();
            let got: Vec<usize> = t.rows.iter().map(|r| r.0).collect();
            assert_eq!(got, lines, "{text:?}");
            assert_eq!(t.header, ["a", "b"]);
        }
        let e = Table::read("a,b\n1,2\n\n3\n", "t.csv").unwrap_err();
        assert_eq!(e.line, 4);
    }
}
