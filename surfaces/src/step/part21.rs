//! The instances of an exchange file: `#n = NAME(params);` and complex `#n = (A(..) B(..));`.

use super::lexer::{Kind, Lexer, Token};
use std::collections::BTreeMap;

/// A parameter value.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// An integer.
    Integer(i64),
    /// A real.
    Real(f64),
    /// A string.
    Str(String),
    /// An enumeration value (`.T.` → `"T"`).
    Enum(String),
    /// A binary (hexadecimal digits).
    Binary(String),
    /// A reference to another instance.
    Ref(u64),
    /// An aggregate `( ... )`.
    List(Vec<Value>),
    /// A typed value such as `LENGTH_MEASURE(2.5)`.
    Typed(String, Box<Value>),
    /// `$`.
    Unset,
    /// `*`.
    Derived,
}

impl Value {
    /// The number, for an integer or a real.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Self::Real(x) => Some(*x),
            Self::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }
    /// The referenced instance.
    pub fn as_ref_id(&self) -> Option<u64> {
        match self {
            Self::Ref(r) => Some(*r),
            _ => None,
        }
    }
    /// The items of an aggregate.
    pub fn as_list(&self) -> Option<&[Value]> {
        match self {
            Self::List(v) => Some(v),
            _ => None,
        }
    }
    /// The text of a string.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Self::Str(s) => Some(s),
            _ => None,
        }
    }
}

/// One entity: its name and parameters.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Entity {
    /// The entity name, upper-cased.
    pub name: String,
    /// Its parameters.
    pub params: Vec<Value>,
}

/// An instance of the data section.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// Its line in the file.
    pub line: usize,
    /// One entity for a simple instance; the partial entities, in the file's order, for a
    /// complex one.
    pub parts: Vec<Entity>,
}

impl Instance {
    /// Whether this is a complex instance (several partial entities).
    pub fn is_complex(&self) -> bool {
        self.parts.len() > 1
    }
    /// The partial entity named `name`.
    pub fn part(&self, name: &str) -> Option<&Entity> {
        self.parts.iter().find(|e| e.name == name)
    }
    /// The name of a simple instance, or the names of a complex one joined by `+`.
    pub fn type_name(&self) -> String {
        self.parts
            .iter()
            .map(|e| e.name.as_str())
            .collect::<Vec<_>>()
            .join("+")
    }
}

/// A parsed exchange file.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Exchange {
    /// The header entities (FILE_DESCRIPTION, FILE_NAME, FILE_SCHEMA, ...).
    pub header: Vec<Entity>,
    /// The instances by number.
    pub instances: BTreeMap<u64, Instance>,
}

impl Exchange {
    /// The schema names of FILE_SCHEMA (e.g. `AUTOMOTIVE_DESIGN` for AP214, `AP242_...`).
    pub fn schemas(&self) -> Vec<String> {
        self.header
            .iter()
            .filter(|e| e.name == "FILE_SCHEMA")
            .flat_map(|e| e.params.iter())
            .flat_map(|p| p.as_list().unwrap_or_default())
            .filter_map(|v| v.as_str().map(str::to_string))
            .collect()
    }
}

/// A syntax error: the line, the instance when inside one, and what is wrong.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}, column {column}{}: {message}", instance.map_or(String::new(), |n| format!(", instance #{n}")))]
pub struct SyntaxError {
    /// The 1-based line.
    pub line: usize,
    /// The 1-based column (in bytes) of the token at fault.
    pub column: usize,
    /// The instance being read.
    pub instance: Option<u64>,
    /// What is wrong, and what to do.
    pub message: String,
}

/// Aggregates nested deeper than this are refused (a defence against stack exhaustion).
pub const MAX_DEPTH: usize = 64;

/// The tokens of the statement being read (up to its `;`), lexed as the parser reaches them:
/// memory for one instance, not for the file.
struct Parser<'t> {
    t: Vec<Token>,
    i: usize,
    instance: Option<u64>,
    lexer: Lexer<'t>,
    ended: bool,
    /// The lexical error that ended the file early: the error any parse error becomes.
    lex_error: Option<SyntaxError>,
}

impl Parser<'_> {
    /// Lexes the next statement (its tokens up to and including a `;`) when the parser has
    /// read every token held.
    fn fill(&mut self) -> Result<(), SyntaxError> {
        if self.i < self.t.len() || self.ended {
            return Ok(());
        }
        loop {
            match self.lexer.next() {
                None => {
                    self.ended = true;
                    return Ok(());
                }
                Some(Err(e)) => {
                    self.ended = true;
                    let e = SyntaxError {
                        line: e.line,
                        column: e.column,
                        instance: self.instance,
                        message: e.message,
                    };
                    self.lex_error = Some(e.clone());
                    return Err(e);
                }
                Some(Ok(t)) => {
                    let end = t.kind == Kind::Semicolon;
                    self.t.push(t);
                    if end {
                        return Ok(());
                    }
                }
            }
        }
    }
    /// Forgets the tokens read, but the last (a missing terminator is reported after it).
    fn forget(&mut self) {
        if self.i > 1 {
            let keep = self.i - 1;
            self.t.drain(..keep);
            self.i -= keep;
        }
    }
    fn line(&self) -> usize {
        self.position().0
    }
    /// The line and column of the current token (the last at the end).
    fn position(&self) -> (usize, usize) {
        self.t
            .get(self.i)
            .or_else(|| self.t.last())
            .map_or((1, 1), |t| (t.line, t.column))
    }
    fn err(&self, message: impl Into<String>) -> SyntaxError {
        if let Some(e) = &self.lex_error {
            return e.clone();
        }
        SyntaxError {
            line: self.line(),
            column: self.position().1,
            instance: self.instance,
            message: message.into(),
        }
    }
    fn peek(&mut self) -> Option<&Kind> {
        // A lexical error ends the file here; it is reported when the parser moves past it.
        if self.fill().is_err() {
            return None;
        }
        self.t.get(self.i).map(|t| &t.kind)
    }
    fn next(&mut self) -> Option<&Kind> {
        if self.fill().is_err() {
            return None;
        }
        let k = self.t.get(self.i).map(|t| &t.kind);
        self.i += 1;
        k
    }
    fn expect(&mut self, want: &Kind, what: &str) -> Result<(), SyntaxError> {
        match self.peek() {
            Some(k) if k == want => {
                self.i += 1;
                Ok(())
            }
            Some(k) => {
                let k = describe(k);
                Err(self.err(format!("expected {what}, found {k}")))
            }
            None => Err(self.err(format!("expected {what}, found the end of the file"))),
        }
    }
    /// [`Self::expect`] for a terminator: a missing one is reported on the line of the token
    /// it should follow.
    fn expect_after(&mut self, want: &Kind, what: &str) -> Result<(), SyntaxError> {
        self.expect(want, what).map_err(|mut e| {
            if let Some(prev) = self.i.checked_sub(1).and_then(|k| self.t.get(k)) {
                (e.line, e.column) = (prev.line, prev.column);
            }
            e
        })
    }
    fn keyword(&mut self, what: &str) -> Result<String, SyntaxError> {
        match self.peek() {
            Some(Kind::Keyword(k)) => {
                let k = k.clone();
                self.i += 1;
                Ok(k)
            }
            Some(k) => {
                let k = describe(k);
                Err(self.err(format!("expected {what}, found {k}")))
            }
            None => Err(self.err(format!("expected {what}, found the end of the file"))),
        }
    }

    /// `NAME(params)`.
    fn entity(&mut self) -> Result<Entity, SyntaxError> {
        let name = self.keyword("an entity name")?;
        self.expect(&Kind::Open, &format!("'(' after {name}"))?;
        let params = self.items(0)?;
        Ok(Entity { name, params })
    }

    /// The items of an aggregate after its '(' up to and including its ')'.
    fn items(&mut self, depth: usize) -> Result<Vec<Value>, SyntaxError> {
        if depth > MAX_DEPTH {
            return Err(self.err(format!("aggregates nested deeper than {MAX_DEPTH}")));
        }
        let mut out = Vec::new();
        if self.peek() == Some(&Kind::Close) {
            self.i += 1;
            return Ok(out);
        }
        loop {
            out.push(self.value(depth)?);
            match self.next() {
                Some(Kind::Comma) => continue,
                Some(Kind::Close) => return Ok(out),
                Some(k) => {
                    let k = describe(&k.clone());
                    self.i -= 1;
                    return Err(self.err(format!(
                        "expected ',' or ')' in a parameter list, found {k}"
                    )));
                }
                None => return Err(self.err("a parameter list is not closed by ')'")),
            }
        }
    }

    fn value(&mut self, depth: usize) -> Result<Value, SyntaxError> {
        let Some(k) = self.next().cloned() else {
            return Err(self.err("a parameter is missing at the end of the file"));
        };
        Ok(match k {
            Kind::Integer(i) => Value::Integer(i),
            Kind::Real(x) => Value::Real(x),
            Kind::Str(s) => Value::Str(s),
            Kind::Enum(e) => Value::Enum(e),
            Kind::Binary(b) => Value::Binary(b),
            Kind::Instance(n) => Value::Ref(n),
            Kind::Unset => Value::Unset,
            Kind::Derived => Value::Derived,
            Kind::Open => Value::List(self.items(depth + 1)?),
            Kind::Keyword(name) => {
                self.expect(&Kind::Open, &format!("'(' after the type {name}"))?;
                let mut inner = self.items(depth + 1)?;
                if inner.len() != 1 {
                    return Err(self.err(format!(
                        "the typed value {name}(...) must hold one value, not {}",
                        inner.len()
                    )));
                }
                Value::Typed(name, Box::new(inner.remove(0)))
            }
            other => {
                self.i -= 1;
                return Err(self.err(format!("expected a parameter, found {}", describe(&other))));
            }
        })
    }
}

fn describe(k: &Kind) -> String {
    match k {
        Kind::Keyword(w) => format!("the word {w}"),
        Kind::Instance(n) => format!("#{n}"),
        Kind::Integer(i) => format!("the number {i}"),
        Kind::Real(x) => format!("the number {x}"),
        Kind::Str(_) => "a string".into(),
        Kind::Enum(e) => format!(".{e}."),
        Kind::Binary(_) => "a binary".into(),
        Kind::Unset => "'$'".into(),
        Kind::Derived => "'*'".into(),
        Kind::Open => "'('".into(),
        Kind::Close => "')'".into(),
        Kind::Comma => "','".into(),
        Kind::Semicolon => "';'".into(),
        Kind::Equals => "'='".into(),
    }
}

/// Parses an exchange file: `ISO-10303-21;`, the header section, one or more data sections,
/// `END-ISO-10303-21;`. Instance numbers must be unique.
pub fn parse(text: &str) -> Result<Exchange, SyntaxError> {
    let mut p = Parser {
        t: Vec::new(),
        i: 0,
        instance: None,
        lexer: Lexer::new(text),
        ended: false,
        lex_error: None,
    };
    let section = |p: &mut Parser<'_>, word: &str| -> Result<(), SyntaxError> {
        match p.peek() {
            Some(Kind::Keyword(k)) if k == word => {
                p.i += 1;
                p.expect(&Kind::Semicolon, &format!("';' after {word}"))
            }
            _ => Err(p.err(format!("expected {word};"))),
        }
    };
    section(&mut p, "ISO-10303-21").map_err(|mut e| {
        e.message = format!("{}: this is not a STEP (ISO 10303-21) file", e.message);
        e
    })?;
    section(&mut p, "HEADER")?;
    let mut out = Exchange::default();
    while !matches!(p.peek(), Some(Kind::Keyword(k)) if k == "ENDSEC") {
        if p.peek().is_none() {
            return Err(p.err("the header section is not closed by ENDSEC;"));
        }
        let e = p.entity()?;
        p.expect(
            &Kind::Semicolon,
            &format!("';' after the header entity {}", e.name),
        )?;
        out.header.push(e);
    }
    section(&mut p, "ENDSEC")?;
    let mut data_sections = 0;
    loop {
        match p.peek() {
            Some(Kind::Keyword(k)) if k == "DATA" => {
                p.i += 1;
                // DATA; or DATA(name, (schemas));
                if p.peek() == Some(&Kind::Open) {
                    p.i += 1;
                    p.items(0)?;
                }
                p.expect(&Kind::Semicolon, "';' after DATA")?;
                data_sections += 1;
                data(&mut p, &mut out)?;
            }
            Some(Kind::Keyword(k)) if k == "END-ISO-10303-21" => {
                p.i += 1;
                p.expect(&Kind::Semicolon, "';' after END-ISO-10303-21")?;
                break;
            }
            Some(_) => return Err(p.err("expected DATA; or END-ISO-10303-21;")),
            None => return Err(p.err("the file ends without END-ISO-10303-21;")),
        }
    }
    if data_sections == 0 {
        return Err(p.err("the file has no DATA section"));
    }
    Ok(out)
}

/// The instances of one data section, up to and including its ENDSEC;.
fn data(p: &mut Parser<'_>, out: &mut Exchange) -> Result<(), SyntaxError> {
    loop {
        p.instance = None;
        p.forget();
        p.fill()?;
        let (line, column) = p.position();
        match p.next().cloned() {
            Some(Kind::Keyword(k)) if k == "ENDSEC" => {
                return p.expect(&Kind::Semicolon, "';' after ENDSEC");
            }
            Some(Kind::Instance(n)) => {
                p.instance = Some(n);
                p.expect(&Kind::Equals, &format!("'=' after #{n}"))?;
                let parts = if p.peek() == Some(&Kind::Open) {
                    p.i += 1;
                    let mut parts = Vec::new();
                    while p.peek() != Some(&Kind::Close) {
                        if p.peek().is_none() {
                            return Err(p.err("a complex instance is not closed by ')'"));
                        }
                        parts.push(p.entity()?);
                    }
                    p.i += 1;
                    if parts.is_empty() {
                        return Err(p.err("a complex instance without entities"));
                    }
                    parts
                } else {
                    vec![p.entity()?]
                };
                p.expect_after(&Kind::Semicolon, "';' at the end of the instance")?;
                if let Some(first) = out.instances.get(&n) {
                    return Err(SyntaxError {
                        line,
                        column,
                        instance: Some(n),
                        message: format!(
                            "instance #{n} is defined twice (first on line {})",
                            first.line
                        ),
                    });
                }
                out.instances.insert(n, Instance { line, parts });
            }
            Some(k) => {
                p.i -= 1;
                return Err(p.err(format!(
                    "expected an instance (#n = ...) or ENDSEC;, found {}",
                    describe(&k)
                )));
            }
            None => return Err(p.err("the data section is not closed by ENDSEC;")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "ISO-10303-21;
HEADER;
FILE_DESCRIPTION(('a test'),'2;1');
FILE_NAME('part.stp','2026-12-16T00:00:00',('it''s me'),(''),'','','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));
ENDSEC;
DATA;
/* a point and a direction */
#10 = CARTESIAN_POINT('',(0.,0.,1.5E1));
#11=DIRECTION('axis',(0.,0.,1.));
#12 = AXIS2_PLACEMENT_3D('',#10,#11,$);
#20 = ( BOUNDED_SURFACE() B_SPLINE_SURFACE(1,1,((#10,#10),(#10,#10)),.UNSPECIFIED.,.F.,.F.,.F.)
  RATIONAL_B_SPLINE_SURFACE(((1.,2.),(3.,4.))) REPRESENTATION_ITEM('') SURFACE() );
#30 = UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#31,'distance_accuracy_value','');
#31 = ( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) );
ENDSEC;
END-ISO-10303-21;
";

    #[test]
    fn simple_complex_and_typed_instances() {
        let x = parse(FILE).unwrap();
        assert_eq!(x.header.len(), 3);
        assert_eq!(
            x.schemas(),
            vec!["AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }"]
        );
        assert_eq!(
            x.header[1].params[2],
            Value::List(vec![Value::Str("it's me".into())])
        );
        assert_eq!(x.instances.len(), 6);
        let p = &x.instances[&10];
        assert_eq!(p.line, 9);
        assert_eq!(p.type_name(), "CARTESIAN_POINT");
        assert_eq!(
            p.parts[0].params[1],
            Value::List(vec![Value::Real(0.0), Value::Real(0.0), Value::Real(15.0)])
        );
        assert_eq!(x.instances[&12].parts[0].params[3], Value::Unset);
        let s = &x.instances[&20];
        assert!(s.is_complex());
        assert_eq!(s.line, 12);
        assert_eq!(
            s.type_name(),
            "BOUNDED_SURFACE+B_SPLINE_SURFACE+RATIONAL_B_SPLINE_SURFACE+REPRESENTATION_ITEM+SURFACE"
        );
        assert_eq!(
            s.part("B_SPLINE_SURFACE").unwrap().params[3],
            Value::Enum("UNSPECIFIED".into())
        );
        let w = &s.part("RATIONAL_B_SPLINE_SURFACE").unwrap().params[0];
        assert_eq!(
            w.as_list().unwrap()[1].as_list().unwrap()[0].as_f64(),
            Some(3.0)
        );
        assert_eq!(
            x.instances[&30].parts[0].params[0],
            Value::Typed("LENGTH_MEASURE".into(), Box::new(Value::Real(1e-7)))
        );
        assert_eq!(
            x.instances[&31].part("NAMED_UNIT").unwrap().params[0],
            Value::Derived
        );
        assert_eq!(
            x.instances[&31].part("SI_UNIT").unwrap().params,
            vec![Value::Enum("MILLI".into()), Value::Enum("METRE".into())]
        );
    }

    #[test]
    fn errors_name_the_line_and_the_instance() {
        let cases: [(&str, &str, usize, Option<u64>, &str); 8] = [
            (
                "#11=DIRECTION('axis',(0.,0.,1.));",
                "#11=DIRECTION('axis',(0.,0.,1.))",
                10,
                Some(11),
                "';' at the end",
            ),
            (
                "#11=DIRECTION('axis',(0.,0.,1.));",
                "#10=DIRECTION('axis',(0.,0.,1.));",
                10,
                Some(10),
                "defined twice",
            ),
            (
                "#11=DIRECTION('axis',(0.,0.,1.));",
                "#11=DIRECTION('axis',(0. 0.,1.));",
                10,
                Some(11),
                "expected ',' or ')'",
            ),
            (
                "#11=DIRECTION('axis',(0.,0.,1.));",
                "#11 DIRECTION('axis',(0.,0.,1.));",
                10,
                Some(11),
                "'=' after #11",
            ),
            (
                "#11=DIRECTION('axis',(0.,0.,1.));",
                "#11=DIRECTION('axis',(0.,0.,1.);",
                10,
                Some(11),
                "expected ',' or ')'",
            ),
            ("NAMED_UNIT(*)", "NAMED_UNIT('*)", 15, None, "never closed"),
            (
                "ENDSEC;\nEND-ISO",
                "ENDSEC;\nFOO;\nEND-ISO",
                17,
                None,
                "DATA; or END",
            ),
            ("ISO-10303-21;", "ISO-10303-22;", 1, None, "not a STEP"),
        ];
        for (from, to, line, instance, what) in cases {
            let text = FILE.replacen(from, to, 1);
            assert_ne!(text, FILE, "{to}");
            let e = parse(&text).unwrap_err();
            assert_eq!((e.line, e.instance), (line, instance), "{to}: {e}");
            assert!(e.to_string().contains(what), "{to}: {e}");
        }
        // The column of the token at fault: the second number of "(0. 0.,1.)", column 26.
        let text = FILE.replacen(
            "#11=DIRECTION('axis',(0.,0.,1.));",
            "#11=DIRECTION('axis',(0. 0.,1.));",
            1,
        );
        let e = parse(&text).unwrap_err();
        assert_eq!((e.line, e.column), (10, 26), "{e}");
        assert!(
            e.to_string()
                .starts_with("line 10, column 26, instance #11: "),
            "{e}"
        );
        let deep = FILE.replacen(
            "(0.,0.,1.5E1)",
            &format!("{}0.{}", "(".repeat(100), ")".repeat(100)),
            1,
        );
        assert!(parse(&deep).unwrap_err().message.contains("nested deeper"));
        assert!(parse(&FILE.replace("DATA;", "DATA(); ")).is_ok());
        let no_data = "ISO-10303-21;HEADER;ENDSEC;END-ISO-10303-21;";
        assert!(parse(no_data).unwrap_err().message.contains("no DATA"));
    }

    /// Random edits of a valid file (bytes deleted, duplicated, replaced by syntax characters)
    /// never make the reader panic, and every error names a line within the file.
    #[test]
    fn mutated_files_give_errors_not_panics() {
        // A small xorshift generator (uniform in [0, 1)).
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let bytes = FILE.as_bytes();
        let alphabet = b"#=();,'.$*\"/0123456789E-+ \nABZ_";
        let n: usize = std::env::var("FUZZ_ITERATIONS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(3000);
        for _ in 0..n {
            let mut b = bytes.to_vec();
            for _ in 0..1 + (uniform() * 4.0) as usize {
                let at = ((uniform() * b.len() as f64) as usize).min(b.len() - 1);
                match (uniform() * 3.0) as usize {
                    0 => {
                        b.remove(at);
                    }
                    1 => {
                        let len = ((uniform() * 30.0) as usize).min(b.len() - at);
                        let piece = b[at..at + len].to_vec();
                        b.splice(at..at, piece);
                    }
                    _ => {
                        b[at] =
                            alphabet[(uniform() * alphabet.len() as f64) as usize % alphabet.len()]
                    }
                }
                if b.is_empty() {
                    b.push(b'#');
                }
            }
            let text = String::from_utf8_lossy(&b);
            if let Err(e) = parse(&text) {
                let lines = text.lines().count().max(1);
                assert!(
                    e.line >= 1 && e.line <= lines + 1,
                    "line {} of {lines}: {e}",
                    e.line
                );
                assert!(!e.message.is_empty());
            }
        }
    }
}
