//! The lexer: a line of G-code as a block of address words, with comments and line numbers.

use crate::toolpath::ToolpathError;

pub(crate) fn err(line: usize, message: impl Into<String>) -> ToolpathError {
    ToolpathError {
        line,
        message: message.into(),
    }
}

/// One word: a letter and its value as written.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Word {
    pub(crate) letter: char,
    pub(crate) value: f64,
    pub(crate) text: String,
}

/// A parsed line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Block {
    pub(crate) words: Vec<Word>,
    pub(crate) comment: String,
    pub(crate) passthrough: bool,
}

/// The modal groups of G-codes (RS-274/NGC): one word of each per block.
const MODAL_GROUPS: [(&str, &[f64]); 4] = [
    ("motion", &[0.0, 1.0, 2.0, 3.0]),
    ("plane", &[17.0, 18.0, 19.0]),
    ("units", &[20.0, 21.0]),
    ("distance mode", &[90.0, 91.0]),
];

/// Two words that contradict each other in one block: the same axis, feed, speed, tool or
/// line-number word twice, or two G-codes of one modal group. (A controller would act on one of
/// them; which one differs between controllers, so the program is refused.)
fn check_conflicts(words: &[Word], line: usize) -> Result<(), ToolpathError> {
    for (i, a) in words.iter().enumerate() {
        for b in &words[i + 1..] {
            if a.letter != b.letter {
                continue;
            }
            let same_group = |g: &[f64]| g.contains(&a.value) && g.contains(&b.value);
            let conflict = match a.letter {
                'G' => MODAL_GROUPS
                    .iter()
                    .find(|(_, g)| same_group(g))
                    .map(|(n, _)| *n),
                'M' => None,
                _ => Some("value"),
            };
            if let Some(group) = conflict {
                let what = if a.letter == 'G' {
                    format!("two {group} codes")
                } else {
                    format!("the word {} twice", a.letter)
                };
                return Err(err(
                    line,
                    format!(
                        "{what} in one block ({}{} and {}{}): keep one of them",
                        a.letter, a.text, b.letter, b.text
                    ),
                ));
            }
        }
    }
    Ok(())
}

pub(crate) fn parse_line(raw: &str, line: usize) -> Result<Block, ToolpathError> {
    let t = raw.trim();
    if t.is_empty() || t == "%" || t.starts_with('%') {
        return Ok(Block {
            words: Vec::new(),
            comment: t.to_string(),
            passthrough: true,
        });
    }
    let mut code = String::new();
    let mut comment = String::new();
    let mut chars = t.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '(' => {
                let mut inner = String::new();
                let mut closed = false;
                for d in chars.by_ref() {
                    if d == ')' {
                        closed = true;
                        break;
                    }
                    inner.push(d);
                }
                if !closed {
                    return Err(err(line, "a '(' comment is not closed"));
                }
                comment.push_str(&format!("({inner})"));
            }
            ';' => {
                let rest: String = chars.by_ref().collect();
                comment.push_str(&format!(";{rest}"));
            }
            _ => code.push(c),
        }
    }
    let mut words = Vec::new();
    let bytes: Vec<char> = code.chars().filter(|c| !c.is_whitespace()).collect();
    let mut i = 0;
    while i < bytes.len() {
        let letter = bytes[i].to_ascii_uppercase();
        if !letter.is_ascii_alphabetic() {
            return Err(err(
                line,
                format!("unexpected '{}': a word is a letter and a number", bytes[i]),
            ));
        }
        i += 1;
        let start = i;
        while i < bytes.len()
            && (bytes[i].is_ascii_digit() || bytes[i] == '.' || bytes[i] == '-' || bytes[i] == '+')
        {
            i += 1;
        }
        let text: String = bytes[start..i].iter().collect();
        let value: f64 = text.parse().map_err(|_| {
            err(
                line,
                format!("word '{letter}' has no valid number ('{text}')"),
            )
        })?;
        if !value.is_finite() {
            return Err(err(
                line,
                format!("word '{letter}{text}' is not a finite number"),
            ));
        }
        if matches!(letter, 'X' | 'Y' | 'Z' | 'I' | 'J' | 'K' | 'R') {
            crate::io::check_coordinate(value)
                .map_err(|m| err(line, format!("word '{letter}{text}': {m}")))?;
        }
        match letter {
            'A' | 'B' | 'C' => {
                return Err(err(line, format!("rotary axis word '{letter}{text}': only 3-axis programs (X, Y, Z) can be transformed")))
            }
            'N' | 'G' | 'M' | 'X' | 'Y' | 'Z' | 'I' | 'J' | 'K' | 'R' | 'F' | 'S' | 'T' => {}
            other => return Err(err(line, format!("word '{other}{text}' is not supported (supported: N G M X Y Z I J K R F S T)"))),
        }
        if letter == 'G'
            && ![0.0, 1.0, 2.0, 3.0, 17.0, 18.0, 19.0, 20.0, 21.0, 90.0, 91.0].contains(&value)
        {
            return Err(err(
                line,
                format!(
                    "G{text} is not supported (supported: G0 G1 G2 G3 G17 G18 G19 G20 G21 G90 G91)"
                ),
            ));
        }
        words.push(Word {
            letter,
            value,
            text,
        });
    }
    check_conflicts(&words, line)?;
    Ok(Block {
        words,
        comment,
        passthrough: false,
    })
}
