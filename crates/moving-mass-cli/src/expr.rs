//! The small expression language of `sweep --tie KEY=EXPR`.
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
//! is checked by the caller ([`Expr::keys`]). Evaluation is plain `f64` arithmetic, so the same
//! expression always gives the same bits.

use std::fmt;

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A literal.
    Number(f64),
    /// A scenario key path.
    Key(String),
    /// −e.
    Neg(Box<Expr>),
    /// a op b.
    Binary(Op, Box<Expr>, Box<Expr>),
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Add,
    Sub,
    Mul,
    Div,
}

/// Why an expression does not parse: the message and the byte offset it refers to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    pub message: String,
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

    fn expr(&mut self) -> Result<Expr, ParseError> {
        let mut lhs = self.term()?;
        loop {
            let op = match self.peek() {
                Some(Token::Plus) => Op::Add,
                Some(Token::Minus) => Op::Sub,
                _ => return Ok(lhs),
            };
            self.pos += 1;
            let rhs = self.term()?;
            lhs = Expr::Binary(op, Box::new(lhs), Box::new(rhs));
        }
    }

    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut lhs = self.unary()?;
        loop {
            let op = match self.peek() {
                Some(Token::Star) => Op::Mul,
                Some(Token::Slash) => Op::Div,
                _ => return Ok(lhs),
            };
            self.pos += 1;
            let rhs = self.unary()?;
            lhs = Expr::Binary(op, Box::new(lhs), Box::new(rhs));
        }
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        match self.peek() {
            Some(Token::Minus) => {
                self.pos += 1;
                Ok(Expr::Neg(Box::new(self.unary()?)))
            }
            Some(Token::Plus) => {
                self.pos += 1;
                self.unary()
            }
            _ => self.atom(),
        }
    }

    fn atom(&mut self) -> Result<Expr, ParseError> {
        match self.peek().cloned() {
            Some(Token::Number(v)) => {
                self.pos += 1;
                Ok(Expr::Number(v))
            }
            Some(Token::Key(k)) => {
                self.pos += 1;
                Ok(Expr::Key(k))
            }
            Some(Token::Open) => {
                self.pos += 1;
                let e = self.expr()?;
                if self.peek() != Some(&Token::Close) {
                    return self.fail("`)`");
                }
                self.pos += 1;
                Ok(e)
            }
            _ => self.fail("a number, a key or `(`"),
        }
    }
}

impl Expr {
    /// Parses an expression.
    pub fn parse(s: &str) -> Result<Expr, ParseError> {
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
        };
        let e = p.expr()?;
        if p.pos < p.tokens.len() {
            return p.fail("an operator or the end");
        }
        Ok(e)
    }

    /// Every key the expression reads, in order of appearance (with repeats).
    pub fn keys(&self) -> Vec<&str> {
        let mut out = Vec::new();
        fn walk<'a>(e: &'a Expr, out: &mut Vec<&'a str>) {
            match e {
                Expr::Number(_) => {}
                Expr::Key(k) => out.push(k),
                Expr::Neg(a) => walk(a, out),
                Expr::Binary(_, a, b) => {
                    walk(a, out);
                    walk(b, out);
                }
            }
        }
        walk(self, &mut out);
        out
    }

    /// Evaluates with `lookup` giving each key's value (`Err(key)` for a key without one).
    pub fn eval<'a>(&'a self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, &'a str> {
        Ok(match self {
            Expr::Number(v) => *v,
            Expr::Key(k) => lookup(k).ok_or(k.as_str())?,
            Expr::Neg(a) => -a.eval(lookup)?,
            Expr::Binary(op, a, b) => {
                let (x, y) = (a.eval(lookup)?, b.eval(lookup)?);
                match op {
                    Op::Add => x + y,
                    Op::Sub => x - y,
                    Op::Mul => x * y,
                    Op::Div => x / y,
                }
            }
        })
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

    #[test]
    fn unknown_keys_are_reported() {
        let e = Expr::parse("2 * beam.lenght").unwrap();
        assert_eq!(e.keys(), vec!["beam.lenght"]);
        assert_eq!(e.eval(&|_| None), Err("beam.lenght"));
    }
}
