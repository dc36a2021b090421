//! The small expression language of a sweep's ties (`KEY=EXPR`).
//!
//! ```text
//! expr   := term (('+' | '-') term)*
//! term   := unary (('*' | '/') unary)*
//! unary  := '-' unary | '+' unary | atom
//! atom   := NUMBER | KEY | '(' expr ')'
//! NUMBER := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]   (or '.' digits ...)
//! KEY    := NAME ('.' NAME)*,  NAME := [A-Za-z_][A-Za-z0-9_]*
//! ```
//!
//! Whitespace is ignored. Keys are scenario key paths such as `beam.length`; which keys exist
//! is checked by the caller ([`Expr::keys`]). An expression is at most [`MAX_LENGTH`] bytes and
//! nests parentheses and signs at most [`MAX_DEPTH`] deep, so parsing cannot exhaust the stack;
//! it is kept in postfix order and evaluated with an explicit stack, in plain `f64` arithmetic,
//! so the same expression always gives the same bits.

use std::fmt;

/// Longest expression accepted, bytes.
pub const MAX_LENGTH: usize = 1000;
/// Deepest nesting of parentheses and unary signs accepted.
pub const MAX_DEPTH: usize = 32;

/// A parsed expression, in postfix order.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    program: Vec<Step>,
}

/// One step of the postfix program.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    Number(f64),
    Key(String),
    Neg,
    Binary(Op),
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// a + b.
    Add,
    /// a − b.
    Sub,
    /// a · b.
    Mul,
    /// a / b.
    Div,
}

/// Why an expression does not parse: the message and the byte offset it refers to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// What is wrong.
    pub message: String,
    /// Byte offset in the expression.
    pub offset: usize,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at character {})", self.message, self.offset + 1)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Number(f64),
    Key(String),
    Plus,
    Minus,
    Star,
    Slash,
    Open,
    Close,
}

fn describe(t: Option<&(Token, usize)>) -> String {
    match t.map(|(t, _)| t) {
        None => "the end".into(),
        Some(Token::Number(v)) => format!("number {v}"),
        Some(Token::Key(k)) => format!("key `{k}`"),
        Some(Token::Plus) => "`+`".into(),
        Some(Token::Minus) => "`-`".into(),
        Some(Token::Star) => "`*`".into(),
        Some(Token::Slash) => "`/`".into(),
        Some(Token::Open) => "`(`".into(),
        Some(Token::Close) => "`)`".into(),
    }
}

fn is_name_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_'
}

fn is_name_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

fn tokenize(s: &str) -> Result<Vec<(Token, usize)>, ParseError> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    let err = |message: String, offset: usize| Err(ParseError { message, offset });
    while i < b.len() {
        let c = b[i];
        let start = i;
        match c {
            b' ' | b'\t' => {
                i += 1;
                continue;
            }
            b'+' => out.push((Token::Plus, i)),
            b'-' => out.push((Token::Minus, i)),
            b'*' => out.push((Token::Star, i)),
            b'/' => out.push((Token::Slash, i)),
            b'(' => out.push((Token::Open, i)),
            b')' => out.push((Token::Close, i)),
            b'0'..=b'9' | b'.' => {
                let digits = |i: &mut usize| {
                    let s = *i;
                    while *i < b.len() && b[*i].is_ascii_digit() {
                        *i += 1;
                    }
                    *i - s
                };
                let mut n = digits(&mut i);
                if i < b.len() && b[i] == b'.' {
                    i += 1;
                    n += digits(&mut i);
                }
                if n == 0 {
                    return err("expected a number".into(), start);
                }
                if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                    let mut j = i + 1;
                    if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                        j += 1;
                    }
                    let mut k = j;
                    if digits(&mut k) == 0 {
                        return err("expected digits after the exponent".into(), i);
                    }
                    i = k;
                }
                if i < b.len() && is_name_char(b[i]) {
                    return err(format!("unexpected `{}` after a number", b[i] as char), i);
                }
                let v: f64 = s[start..i].parse().map_err(|_| ParseError {
                    message: "not a number".into(),
                    offset: start,
                })?;
                out.push((Token::Number(v), start));
                continue;
            }
            c if is_name_start(c) => {
                loop {
                    while i < b.len() && is_name_char(b[i]) {
                        i += 1;
                    }
                    if i + 1 < b.len() && b[i] == b'.' && is_name_start(b[i + 1]) {
                        i += 1;
                    } else {
                        break;
                    }
                }
                if i < b.len() && b[i] == b'.' {
                    return err("a key path cannot end with `.`".into(), i);
                }
                out.push((Token::Key(s[start..i].to_string()), start));
                continue;
            }
            _ => {
                let ch = s[i..].chars().next().unwrap_or('?');
                return err(format!("unexpected character `{ch}`"), i);
            }
        }
        i += 1;
    }
    Ok(out)
}

struct Parser {
    tokens: Vec<(Token, usize)>,
    pos: usize,
    len: usize,
    depth: usize,
    out: Vec<Step>,
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos).map(|(t, _)| t)
    }

    fn offset(&self) -> usize {
        self.tokens.get(self.pos).map_or(self.len, |(_, o)| *o)
    }

    fn fail<T>(&self, expected: &str) -> Result<T, ParseError> {
        Err(ParseError {
            message: format!(
                "expected {expected}, found {}",
                describe(self.tokens.get(self.pos))
            ),
            offset: self.offset(),
        })
    }

    /// Enters one level of nesting, refusing more than [`MAX_DEPTH`].
    fn enter(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ParseError {
                message: format!("parentheses and signs nest more than {MAX_DEPTH} deep"),
                offset: self.offset(),
            });
        }
        Ok(())
    }

    fn expr(&mut self) -> Result<(), ParseError> {
        self.term()?;
        loop {
            let op = match self.peek() {
                Some(Token::Plus) => Op::Add,
                Some(Token::Minus) => Op::Sub,
                _ => return Ok(()),
            };
            self.pos += 1;
            self.term()?;
            self.out.push(Step::Binary(op));
        }
    }

    fn term(&mut self) -> Result<(), ParseError> {
        self.unary()?;
        loop {
            let op = match self.peek() {
                Some(Token::Star) => Op::Mul,
                Some(Token::Slash) => Op::Div,
                _ => return Ok(()),
            };
            self.pos += 1;
            self.unary()?;
            self.out.push(Step::Binary(op));
        }
    }

    fn unary(&mut self) -> Result<(), ParseError> {
        match self.peek() {
            Some(Token::Minus) => {
                self.pos += 1;
                self.enter()?;
                self.unary()?;
                self.depth -= 1;
                self.out.push(Step::Neg);
                Ok(())
            }
            Some(Token::Plus) => {
                self.pos += 1;
                self.enter()?;
                self.unary()?;
                self.depth -= 1;
                Ok(())
            }
            _ => self.atom(),
        }
    }

    fn atom(&mut self) -> Result<(), ParseError> {
        match self.peek().cloned() {
            Some(Token::Number(v)) => {
                self.pos += 1;
                self.out.push(Step::Number(v));
                Ok(())
            }
            Some(Token::Key(k)) => {
                self.pos += 1;
                self.out.push(Step::Key(k));
                Ok(())
            }
            Some(Token::Open) => {
                self.pos += 1;
                self.enter()?;
                self.expr()?;
                if self.peek() != Some(&Token::Close) {
                    return self.fail("`)`");
                }
                self.depth -= 1;
                self.pos += 1;
                Ok(())
            }
            _ => self.fail("a number, a key or `(`"),
        }
    }
}

impl Expr {
    /// Parses an expression of at most [`MAX_LENGTH`] bytes.
    ///
    /// # Errors
    /// The first syntax error, with its offset; too long or too deeply nested an expression.
    pub fn parse(s: &str) -> Result<Expr, ParseError> {
        if s.len() > MAX_LENGTH {
            return Err(ParseError {
                message: format!(
                    "the expression is {} bytes long; at most {MAX_LENGTH} are allowed",
                    s.len()
                ),
                offset: MAX_LENGTH,
            });
        }
        let tokens = tokenize(s)?;
        if tokens.is_empty() {
            return Err(ParseError {
                message: "the expression is empty".into(),
                offset: 0,
            });
        }
        let mut p = Parser {
            tokens,
            pos: 0,
            len: s.len(),
            depth: 0,
            out: Vec::new(),
        };
        p.expr()?;
        if p.pos < p.tokens.len() {
            return p.fail("an operator or the end");
        }
        Ok(Expr { program: p.out })
    }

    /// Every key the expression reads, in order of appearance (with repeats).
    pub fn keys(&self) -> Vec<&str> {
        self.program
            .iter()
            .filter_map(|s| match s {
                Step::Key(k) => Some(k.as_str()),
                _ => None,
            })
            .collect()
    }

    /// Evaluates with `lookup` giving each key's value (`Err(key)` for a key without one).
    pub fn eval<'a>(&'a self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, &'a str> {
        let mut stack: Vec<f64> = Vec::with_capacity(8);
        for step in &self.program {
            let v = match step {
                Step::Number(v) => *v,
                Step::Key(k) => lookup(k).ok_or(k.as_str())?,
                Step::Neg => -stack.pop().unwrap_or(f64::NAN),
                Step::Binary(op) => {
                    let y = stack.pop().unwrap_or(f64::NAN);
                    let x = stack.pop().unwrap_or(f64::NAN);
                    match op {
                        Op::Add => x + y,
                        Op::Sub => x - y,
                        Op::Mul => x * y,
                        Op::Div => x / y,
                    }
                }
            };
            stack.push(v);
        }
        Ok(stack.pop().unwrap_or(f64::NAN))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(s: &str) -> f64 {
        let e = Expr::parse(s).unwrap();
        e.eval(&|k| match k {
            "beam.length" => Some(10.0),
            "load.stop" => Some(5.0),
            "load.start" => Some(1.0),
            _ => None,
        })
        .unwrap()
    }

    #[test]
    fn precedence_parentheses_and_unary_minus() {
        assert_eq!(ev("1 + 2 * 3"), 7.0);
        assert_eq!(ev("(1 + 2) * 3"), 9.0);
        assert_eq!(ev("-2 * -3"), 6.0);
        assert_eq!(ev("--2"), 2.0);
        assert_eq!(ev("8 / 4 / 2"), 1.0);
        assert_eq!(ev("10 - 4 - 3"), 3.0);
        assert_eq!(ev("0.5*beam.length"), 5.0);
        assert_eq!(ev("(load.stop-load.start)/0.5"), 8.0);
        assert_eq!(ev("1e-3 * 2E+2"), 0.2);
        assert_eq!(ev(".5 + 1."), 1.5);
        assert_eq!(ev("-(beam.length)"), -10.0);
    }

    #[test]
    fn syntax_errors_say_where() {
        for (s, at) in [
            ("", 0),
            ("1 +", 3),
            ("(1 + 2", 6),
            ("1 2", 2),
            ("2 ** 3", 3),
            ("beam.", 4),
            ("3x", 1),
            ("1e", 1),
            ("a % b", 2),
            (")", 0),
        ] {
            let e = Expr::parse(s).unwrap_err();
            assert_eq!(e.offset, at, "{s}: {e}");
        }
    }

    /// Issue 9 item 2: 20 000 nested parentheses and a flat 30 000-term chain overflowed the
    /// stack; both are refused with a message, and the limits themselves still parse.
    #[test]
    fn deep_and_long_expressions_are_refused_not_overflowing() {
        let nested = format!("{}1{}", "(".repeat(20_000), ")".repeat(20_000));
        let e = Expr::parse(&nested).unwrap_err();
        assert!(e.message.contains("at most 1000"), "{e}");
        let flat = format!("{}0.1", "0-".repeat(30_000));
        assert!(Expr::parse(&flat).unwrap_err().message.contains("at most"));
        let deep = format!(
            "{}1{}",
            "(".repeat(MAX_DEPTH + 1),
            ")".repeat(MAX_DEPTH + 1)
        );
        assert!(Expr::parse(&deep).unwrap_err().message.contains("nest"));
        let signs = format!("{}1", "-".repeat(MAX_DEPTH + 1));
        assert!(Expr::parse(&signs).unwrap_err().message.contains("nest"));
        let ok = format!("{}1{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
        assert_eq!(ev(&ok), 1.0);
        // The longest flat chain allowed evaluates without recursion: 0-0-...-0+0.1.
        let n = (MAX_LENGTH - 3) / 2;
        let flat = format!("{}0.1", "0-".repeat(n));
        assert!(flat.len() <= MAX_LENGTH);
        assert_eq!(ev(&flat), -0.1);
    }

    #[test]
    fn unknown_keys_are_reported() {
        let e = Expr::parse("2 * beam.lenght").unwrap();
        assert_eq!(e.keys(), vec!["beam.lenght"]);
        assert_eq!(e.eval(&|_| None), Err("beam.lenght"));
    }
}
