//! The tokens of an ISO 10303-21 exchange file.

/// One token with the 1-based line and column it starts on.
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    /// What it is.
    pub kind: Kind,
    /// Its line in the file.
    pub line: usize,
    /// Its column in the line (1-based, in bytes).
    pub column: usize,
}

/// The kinds of tokens.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// A keyword: an entity or type name (`ADVANCED_FACE`, `LENGTH_MEASURE`, a user-defined
    /// `!NAME`), or a section keyword (`ISO-10303-21`, `HEADER`, `DATA`, `ENDSEC`,
    /// `END-ISO-10303-21`). Upper-cased.
    Keyword(String),
    /// An entity instance name `#123`.
    Instance(u64),
    /// An integer.
    Integer(i64),
    /// A real number.
    Real(f64),
    /// A string, its `''` escapes resolved (other control directives such as `\X2\` kept as
    /// written).
    Str(String),
    /// An enumeration value `.NAME.` (the name, upper-cased).
    Enum(String),
    /// A binary `"..."` (its hexadecimal digits).
    Binary(String),
    /// `$`: an unset optional value.
    Unset,
    /// `*`: a value derived from the others.
    Derived,
    /// `(`.
    Open,
    /// `)`.
    Close,
    /// `,`.
    Comma,
    /// `;`.
    Semicolon,
    /// `=`.
    Equals,
}

/// A lexical error: the line and column of the token at fault, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}, column {column}: {message}")]
pub struct LexError {
    /// The 1-based line.
    pub line: usize,
    /// The 1-based column (in bytes).
    pub column: usize,
    /// What is wrong, and what to do.
    pub message: String,
}

/// The tokens of `text`.
#[cfg(test)]
pub fn tokens(text: &str) -> Result<Vec<Token>, LexError> {
    Lexer::new(text).collect()
}

/// The tokens of a text one at a time (a parser holds only those of the statement it reads).
#[derive(Debug, Clone)]
pub struct Lexer<'a> {
    text: &'a str,
    i: usize,
    line: usize,
    /// Where the current line starts.
    line_start: usize,
    failed: bool,
}

impl<'a> Lexer<'a> {
    /// A lexer at the start of `text`.
    pub fn new(text: &'a str) -> Self {
        Self {
            text,
            i: 0,
            line: 1,
            line_start: 0,
            failed: false,
        }
    }
}

impl Iterator for Lexer<'_> {
    type Item = Result<Token, LexError>;

    /// The next token, or the error at it (after which the lexer ends).
    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        let r = self.token();
        self.failed = matches!(r, Some(Err(_)));
        r
    }
}

impl Lexer<'_> {
    fn token(&mut self) -> Option<Result<Token, LexError>> {
        let text = self.text;
        let b = text.as_bytes();
        let (mut i, mut line, mut line_start) = (self.i, self.line, self.line_start);
        let mut out: Option<Token> = None;
        let r = (|| -> Result<(), LexError> {
            while i < b.len() && out.is_none() {
                let c = b[i];
                let (start_line, start_column) = (line, i - line_start + 1);
                // Errors name where the token at fault starts.
                let err = |_: usize, message: String| LexError {
                    line: start_line,
                    column: start_column,
                    message,
                };
                let push = |out: &mut Option<Token>, kind: Kind| {
                    *out = Some(Token {
                        kind,
                        line: start_line,
                        column: start_column,
                    })
                };
                match c {
                    b'\n' => {
                        line += 1;
                        i += 1;
                        line_start = i;
                    }
                    b' ' | b'\t' | b'\r' | 0x0c => i += 1,
                    b'/' if b.get(i + 1) == Some(&b'*') => {
                        let Some(end) = find(b, i + 2, b"*/") else {
                            return Err(err(line, "a comment '/*' is never closed by '*/'".into()));
                        };
                        line += count_lines(&b[i..end]);
                        if let Some(k) = b[i..end].iter().rposition(|&x| x == b'\n') {
                            line_start = i + k + 1;
                        }
                        i = end + 2;
                    }
                    b'(' | b')' | b',' | b';' | b'=' | b'$' | b'*' => {
                        push(
                            &mut out,
                            match c {
                                b'(' => Kind::Open,
                                b')' => Kind::Close,
                                b',' => Kind::Comma,
                                b';' => Kind::Semicolon,
                                b'=' => Kind::Equals,
                                b'$' => Kind::Unset,
                                _ => Kind::Derived,
                            },
                        );
                        i += 1;
                    }
                    b'\'' => {
                        // A string: '' is one quote; it may run over lines.
                        let mut s = Vec::new();
                        let mut j = i + 1;
                        loop {
                            match b.get(j) {
                                None => {
                                    return Err(err(
                                        start_line,
                                        "a string is never closed: a quote (') is missing".into(),
                                    ))
                                }
                                Some(b'\'') if b.get(j + 1) == Some(&b'\'') => {
                                    s.push(b'\'');
                                    j += 2;
                                }
                                Some(b'\'') => break,
                                Some(&x) => {
                                    if x == b'\n' {
                                        line += 1;
                                        line_start = j + 1;
                                    }
                                    s.push(x);
                                    j += 1;
                                }
                            }
                        }
                        push(
                            &mut out,
                            Kind::Str(String::from_utf8_lossy(&s).into_owned()),
                        );
                        i = j + 1;
                    }
                    b'"' => {
                        let j = b[i + 1..]
                            .iter()
                            .position(|&x| x == b'"')
                            .map(|k| i + 1 + k)
                            .ok_or_else(|| {
                                err(line, "a binary value is never closed by '\"'".into())
                            })?;
                        let digits = &b[i + 1..j];
                        if !digits.iter().all(u8::is_ascii_hexdigit) {
                            return Err(err(
                                line,
                                "a binary value holds other than hexadecimal digits".into(),
                            ));
                        }
                        push(
                            &mut out,
                            Kind::Binary(String::from_utf8_lossy(digits).into_owned()),
                        );
                        i = j + 1;
                    }
                    b'#' => {
                        let j = scan(b, i + 1, |x| x.is_ascii_digit());
                        let n = std::str::from_utf8(&b[i + 1..j])
                            .ok()
                            .and_then(|s| s.parse::<u64>().ok())
                            .ok_or_else(|| {
                                err(
                                    line,
                                    "'#' must be followed by an instance number, e.g. #12".into(),
                                )
                            })?;
                        push(&mut out, Kind::Instance(n));
                        i = j;
                    }
                    b'.' if b
                        .get(i + 1)
                        .is_some_and(|x| x.is_ascii_alphabetic() || *x == b'_') =>
                    {
                        let j = scan(b, i + 1, |x| x.is_ascii_alphanumeric() || x == b'_');
                        if b.get(j) != Some(&b'.') {
                            return Err(err(
                                line,
                                "an enumeration '.NAME' is not closed by '.'".into(),
                            ));
                        }
                        let name = String::from_utf8_lossy(&b[i + 1..j]).to_ascii_uppercase();
                        push(&mut out, Kind::Enum(name));
                        i = j + 1;
                    }
                    b'0'..=b'9' | b'+' | b'-' | b'.' => {
                        let (kind, j) = number(b, i).ok_or_else(|| {
                            err(
                                line,
                                format!(
                                    "'{}' is not a number",
                                    show(&b[i..scan(b, i + 1, is_number_byte)])
                                ),
                            )
                        })?;
                        push(&mut out, kind);
                        i = j;
                    }
                    b'A'..=b'Z' | b'a'..=b'z' | b'_' | b'!' => {
                        // Section keywords contain hyphens (ISO-10303-21, END-ISO-10303-21).
                        let j = scan(b, i + 1, |x| {
                            x.is_ascii_alphanumeric() || x == b'_' || x == b'-'
                        });
                        let word = String::from_utf8_lossy(&b[i..j]).to_ascii_uppercase();
                        push(&mut out, Kind::Keyword(word));
                        i = j;
                    }
                    _ => {
                        let ch = text[i..].chars().next().unwrap_or('?');
                        return Err(err(line, format!("unexpected character {ch:?}")));
                    }
                }
            }
            Ok(())
        })();
        (self.i, self.line, self.line_start) = (i, line, line_start);
        match r {
            Err(e) => Some(Err(e)),
            Ok(()) => out.map(Ok),
        }
    }
}

fn is_number_byte(x: u8) -> bool {
    x.is_ascii_digit() || matches!(x, b'.' | b'e' | b'E' | b'+' | b'-')
}

/// An integer or a real starting at `i`: (token, end).
fn number(b: &[u8], i: usize) -> Option<(Kind, usize)> {
    let mut j = i;
    if matches!(b.get(j), Some(b'+' | b'-')) {
        j += 1;
    }
    let digits = scan(b, j, |x| x.is_ascii_digit());
    let mut real = false;
    let mut k = digits;
    if b.get(k) == Some(&b'.') {
        real = true;
        k = scan(b, k + 1, |x| x.is_ascii_digit());
    }
    if digits == j && !(real && k > digits + 1) {
        return None; // no digit at all (a lone sign or point)
    }
    if matches!(b.get(k), Some(b'e' | b'E')) {
        let mut e = k + 1;
        if matches!(b.get(e), Some(b'+' | b'-')) {
            e += 1;
        }
        let ed = scan(b, e, |x| x.is_ascii_digit());
        if ed == e {
            return None;
        }
        real = true;
        k = ed;
    }
    let s = std::str::from_utf8(&b[i..k]).ok()?;
    if real {
        // Rust does not read "1." with an exponent directly after the point ("1.E3"): insert 0.
        let fixed = s.replacen(".E", ".0E", 1).replacen(".e", ".0e", 1);
        let v: f64 = fixed.parse().ok()?;
        v.is_finite().then_some((Kind::Real(v), k))
    } else {
        s.parse::<i64>().ok().map(|v| (Kind::Integer(v), k))
    }
}

fn scan(b: &[u8], mut i: usize, f: impl Fn(u8) -> bool) -> usize {
    while i < b.len() && f(b[i]) {
        i += 1;
    }
    i
}

fn find(b: &[u8], from: usize, pat: &[u8]) -> Option<usize> {
    b.get(from..)?
        .windows(pat.len())
        .position(|w| w == pat)
        .map(|k| from + k)
}

fn count_lines(b: &[u8]) -> usize {
    b.iter().filter(|&&x| x == b'\n').count()
}

/// A piece of the file for a message: at most 20 characters, escaped.
pub(crate) fn show(b: &[u8]) -> String {
    let s = String::from_utf8_lossy(&b[..b.len().min(20)]);
    s.escape_debug().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(s: &str) -> Vec<Kind> {
        tokens(s).unwrap().into_iter().map(|t| t.kind).collect()
    }

    #[test]
    fn strings_numbers_enumerations_and_references() {
        assert_eq!(
            kinds("#12=FOO('it''s',(1.,-2.5E-3,3),.T.,$,*,\"0F\");"),
            vec![
                Kind::Instance(12),
                Kind::Equals,
                Kind::Keyword("FOO".into()),
                Kind::Open,
                Kind::Str("it's".into()),
                Kind::Comma,
                Kind::Open,
                Kind::Real(1.0),
                Kind::Comma,
                Kind::Real(-2.5e-3),
                Kind::Comma,
                Kind::Integer(3),
                Kind::Close,
                Kind::Comma,
                Kind::Enum("T".into()),
                Kind::Comma,
                Kind::Unset,
                Kind::Comma,
                Kind::Derived,
                Kind::Comma,
                Kind::Binary("0F".into()),
                Kind::Close,
                Kind::Semicolon,
            ]
        );
        assert_eq!(
            kinds("1.E3 1.5e+2 -0. 7"),
            vec![
                Kind::Real(1000.0),
                Kind::Real(150.0),
                Kind::Real(-0.0),
                Kind::Integer(7)
            ]
        );
        assert_eq!(
            kinds("ISO-10303-21; END-ISO-10303-21;")[0],
            Kind::Keyword("ISO-10303-21".into())
        );
    }

    #[test]
    fn columns_count_from_the_start_of_each_line() {
        let t = tokens("#1 = F(1.,\n  'a\nb', /* x\n y */ .T.);").unwrap();
        let at: Vec<(usize, usize)> = t.iter().map(|t| (t.line, t.column)).collect();
        // #1 = F ( 1. , / 'a…' (from line 2) , / .T. ) ; (line 4 is " y */ .T.);")
        assert_eq!(
            at,
            vec![
                (1, 1),
                (1, 4),
                (1, 6),
                (1, 7),
                (1, 8),
                (1, 10),
                (2, 3),
                (3, 3),
                (4, 7),
                (4, 10),
                (4, 11)
            ]
        );
        let e = tokens("#1 = F(\n   @);").unwrap_err();
        assert_eq!((e.line, e.column), (2, 4), "{e}");
    }

    #[test]
    fn comments_and_lines() {
        let t = tokens("/* one\ntwo */\nA\n'x\ny'\nB").unwrap();
        assert_eq!(t.iter().map(|t| t.line).collect::<Vec<_>>(), vec![3, 4, 6]);
    }

    #[test]
    fn bad_tokens_name_their_line() {
        for (text, line, what) in [
            ("A\n'open", 2, "never closed"),
            ("/* x", 1, "comment"),
            ("\n\n#x", 3, "instance number"),
            ("\n.T", 2, "enumeration"),
            ("1.E", 1, "not a number"),
            ("1E999", 1, "not a number"),
            ("@", 1, "unexpected character"),
            ("\"1G\"", 1, "hexadecimal"),
        ] {
            let e = tokens(text).unwrap_err();
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.message.contains(what), "{text:?}: {e}");
        }
    }
}
