//! The expression language: lexer and precedence-climbing parser producing [`ExprNode`].
//!
//! Grammar (lowest precedence first):
//!
//! ```text
//! sum     := product (('+' | '-') product)*
//! product := unary (('*' | '/') unary)*
//! unary   := '-' unary | power
//! power   := primary ('^' exponent)?          (right-associative)
//! exponent:= '-' exponent | power              (so `2^-1` is allowed)
//! primary := number | name | func '(' sum (',' sum)* ')' | '(' sum ')'
//! name    := ident ('.' ident)?
//! ```
//!
//! So `-a^2 = -(a^2)`, `a^b^c = a^(b^c)` and `a - b - c = (a - b) - c`. Names are resolved by a
//! callback, so the parser knows nothing about the spec's namespaces.
//!
//! An expression has at most [`MAX_EXPR_OPERATORS`] operators and calls and nests at most
//! [`MAX_EXPR_DEPTH`] levels, so every recursive walk of a tree is bounded.

use crate::ast::{BinOp, ExprNode, Func, MathFunc, Ref};
use crate::limits::{exceeded, MAX_EXPR_DEPTH, MAX_EXPR_OPERATORS};

/// What an expression may contain, by where it is written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rules {
    /// `rate()` and `accel()` are allowed (outputs).
    pub derivatives: bool,
    /// The generator differentiates the whole expression (point heights, element ends), so an
    /// exponent must be constant. Arguments of `rate()`/`accel()` are differentiated anyway.
    pub differentiated: bool,
}

/// A name as written in an expression, handed to the resolver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Name<'a> {
    /// The part before the dot (or the whole name).
    pub base: &'a str,
    /// The part after the dot, if any: `tractor.pitch` has field `pitch`.
    pub field: Option<&'a str>,
    /// Byte offset of the name in the expression text.
    pub start: usize,
    /// Byte offset one past the name.
    pub end: usize,
}

/// Why a name could not be resolved (returned by the resolver callback).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NameError {
    /// The message, e.g. "unknown name `m3`".
    pub message: String,
    /// An optional help line, e.g. "did you mean `m2`?".
    pub help: Option<String>,
}

/// A syntax or name error, located by byte offsets in the expression text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExprError {
    /// Byte offset of the offending text.
    pub start: usize,
    /// Byte offset one past it (`start` when it is the end of the text).
    pub end: usize,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub help: Option<String>,
}

impl Func {
    /// Every function, for lookups and suggestions: the math functions of the one table,
    /// then `rate` and `accel`.
    pub fn all() -> impl Iterator<Item = Func> {
        MathFunc::all()
            .map(Func::Math)
            .chain([Func::Rate, Func::Accel])
    }

    /// The name as written in a spec.
    pub fn name(self) -> &'static str {
        match self {
            Func::Math(f) => f.name(),
            Func::Rate => "rate",
            Func::Accel => "accel",
        }
    }

    /// The function of that name.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::all().find(|f| f.name() == name)
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Func::Math(f) => f.arity(),
            Func::Rate | Func::Accel => 1,
        }
    }

    /// True for `rate` and `accel`, which only outputs may use.
    pub fn is_derivative(self) -> bool {
        matches!(self, Func::Rate | Func::Accel)
    }
}

impl ExprNode {
    /// Calls `f` on every reference in the tree, left to right.
    pub fn for_each_ref(&self, f: &mut impl FnMut(Ref)) {
        match self {
            ExprNode::Num(_) => {}
            ExprNode::Ref(r) => f(*r),
            ExprNode::Neg(a) => a.for_each_ref(f),
            ExprNode::Bin(_, a, b) => {
                a.for_each_ref(f);
                b.for_each_ref(f);
            }
            ExprNode::Call(_, args) => args.iter().for_each(|a| a.for_each_ref(f)),
        }
    }

    /// Every reference in the tree, left to right, with repeats.
    pub fn refs(&self) -> Vec<Ref> {
        let mut v = Vec::new();
        self.for_each_ref(&mut |r| v.push(r));
        v
    }

    /// Replaces every reference by `f(ref)` (used to renumber parameters).
    pub fn map_refs(&mut self, f: &mut impl FnMut(Ref) -> Ref) {
        match self {
            ExprNode::Num(_) => {}
            ExprNode::Ref(r) => *r = f(*r),
            ExprNode::Neg(a) => a.map_refs(f),
            ExprNode::Bin(_, a, b) => {
                a.map_refs(f);
                b.map_refs(f);
            }
            ExprNode::Call(_, args) => args.iter_mut().for_each(|a| a.map_refs(f)),
        }
    }

    /// Depth of the tree: 1 for a number or a name.
    pub fn depth(&self) -> usize {
        1 + match self {
            ExprNode::Num(_) | ExprNode::Ref(_) => 0,
            ExprNode::Neg(a) => a.depth(),
            ExprNode::Bin(_, a, b) => a.depth().max(b.depth()),
            ExprNode::Call(_, args) => args.iter().map(ExprNode::depth).max().unwrap_or(0),
        }
    }

    /// True when the tree calls `rate` or `accel`.
    pub fn uses_derivatives(&self) -> bool {
        match self {
            ExprNode::Num(_) | ExprNode::Ref(_) => false,
            ExprNode::Neg(a) => a.uses_derivatives(),
            ExprNode::Bin(_, a, b) => a.uses_derivatives() || b.uses_derivatives(),
            ExprNode::Call(f, args) => {
                f.is_derivative() || args.iter().any(ExprNode::uses_derivatives)
            }
        }
    }
}

/// The names an expression uses: byte ranges of each name's part before the dot (`body` of
/// `body.z`), function names excluded; empty when the text does not lex (the parse reports
/// it).
pub fn name_tokens(text: &str) -> Vec<(usize, usize)> {
    let Ok(tokens) = lex(text) else {
        return Vec::new();
    };
    tokens
        .windows(2)
        .filter_map(|w| match (w[0].tok, w[1].tok) {
            (Tok::Name(_), Tok::LParen) => None,
            (Tok::Name(dot), _) => Some((w[0].start, dot.unwrap_or(w[0].end))),
            _ => None,
        })
        .collect()
}

/// Parses `text`, resolving every name through `resolve`.
///
/// A syntax error (or a limit) stops the parse and is returned alone; name errors are all
/// collected (the parse goes on past them). `rules` says what the place allows.
pub fn parse(
    text: &str,
    rules: Rules,
    resolve: &mut dyn FnMut(&Name) -> Result<Ref, NameError>,
) -> Result<ExprNode, Vec<ExprError>> {
    let tokens = lex(text).map_err(|e| vec![e])?;
    let mut p = Parser {
        text,
        tokens,
        pos: 0,
        rules,
        resolve,
        errors: Vec::new(),
        depth: 0,
        operators: 0,
        in_derivative: 0,
    };
    let node = p.sum().map_err(|e| vec![e])?;
    let t = p.peek();
    if t.tok != Tok::End {
        return Err(vec![p.unexpected(t, "an operator")]);
    }
    if p.errors.is_empty() {
        Ok(node)
    } else {
        Err(p.errors)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Tok {
    Num(f64),
    /// A name; the dot's offset when it has a field.
    Name(Option<usize>),
    Op(u8),
    LParen,
    RParen,
    Comma,
    End,
}

#[derive(Clone, Copy, Debug)]
struct Token {
    tok: Tok,
    start: usize,
    end: usize,
}

fn err(start: usize, end: usize, message: impl Into<String>) -> ExprError {
    ExprError {
        start,
        end,
        message: message.into(),
        help: None,
    }
}

fn is_ident_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_'
}

fn is_ident_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

fn lex(text: &str) -> Result<Vec<Token>, ExprError> {
    let b = text.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let tok =
            if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                if i < b.len() && b[i] == b'.' {
                    i += 1;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                    let e = i;
                    i += 1;
                    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
                        i += 1;
                    }
                    if !(i < b.len() && b[i].is_ascii_digit()) {
                        return Err(err(
                            e,
                            i.max(e + 1),
                            "malformed exponent: expected digits after `e`",
                        ));
                    }
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                let v: f64 = text[start..i]
                    .parse()
                    .map_err(|_| err(start, i, "malformed number"))?;
                if !v.is_finite() {
                    return Err(err(
                        start,
                        i,
                        format!("number `{}` is out of range", &text[start..i]),
                    ));
                }
                Tok::Num(v)
            } else if is_ident_start(c) {
                while i < b.len() && is_ident_char(b[i]) {
                    i += 1;
                }
                let mut dot = None;
                if i < b.len() && b[i] == b'.' {
                    dot = Some(i);
                    i += 1;
                    if !(i < b.len() && is_ident_start(b[i])) {
                        return Err(err(i - 1, i, "expected a field name after `.`"));
                    }
                    while i < b.len() && is_ident_char(b[i]) {
                        i += 1;
                    }
                    if i < b.len() && b[i] == b'.' {
                        return Err(err(i, i + 1, "a name may contain only one `.`"));
                    }
                }
                Tok::Name(dot)
            } else {
                i += 1;
                match c {
                    b'+' | b'-' | b'*' | b'/' | b'^' => Tok::Op(c),
                    b'(' => Tok::LParen,
                    b')' => Tok::RParen,
                    b',' => Tok::Comma,
                    _ => {
                        let ch = text[start..].chars().next().unwrap_or('?');
                        let end = start + ch.len_utf8();
                        let mut e = err(start, end, format!("unexpected character `{ch}`"));
                        if ch == '{' || ch == '}' {
                            e.help = Some(
                                "template placeholders `{key}` need a `for = [...]` on the entry"
                                    .into(),
                            );
                        } else if ch == '*' {
                            e.help = Some("use `^` for powers".into());
                        }
                        return Err(e);
                    }
                }
            };
        out.push(Token { tok, start, end: i });
    }
    out.push(Token {
        tok: Tok::End,
        start: text.len(),
        end: text.len(),
    });
    Ok(out)
}

struct Parser<'t, 'r> {
    text: &'t str,
    tokens: Vec<Token>,
    pos: usize,
    rules: Rules,
    resolve: &'r mut dyn FnMut(&Name) -> Result<Ref, NameError>,
    errors: Vec<ExprError>,
    /// Current nesting depth.
    depth: usize,
    /// Operators and calls so far.
    operators: usize,
    /// Number of enclosing `rate()`/`accel()` calls.
    in_derivative: usize,
}

impl Parser<'_, '_> {
    /// Runs `f` one nesting level deeper; `at` is the token that opens the level.
    fn nested<T>(
        &mut self,
        at: Token,
        f: impl FnOnce(&mut Self) -> Result<T, ExprError>,
    ) -> Result<T, ExprError> {
        if self.depth >= MAX_EXPR_DEPTH {
            let mut e = err(
                at.start,
                at.end.max(at.start + 1),
                format!(
                    "expression nests too deeply: {}",
                    exceeded(
                        "levels of parentheses, signs, powers and calls",
                        MAX_EXPR_DEPTH
                    )
                ),
            );
            e.help = Some("split it with derived parameters or points".into());
            return Err(e);
        }
        self.depth += 1;
        let r = f(self);
        self.depth -= 1;
        r
    }

    /// Counts one operator or call at `at`.
    fn operator(&mut self, at: Token) -> Result<(), ExprError> {
        self.operators += 1;
        if self.operators > MAX_EXPR_OPERATORS {
            let mut e = err(
                at.start,
                at.end,
                format!(
                    "expression is too long: {}",
                    exceeded("operators and calls", MAX_EXPR_OPERATORS)
                ),
            );
            e.help = Some("split it with derived parameters or points".into());
            return Err(e);
        }
        Ok(())
    }

    fn peek(&self) -> Token {
        self.tokens[self.pos]
    }

    fn bump(&mut self) -> Token {
        let t = self.tokens[self.pos];
        if t.tok != Tok::End {
            self.pos += 1;
        }
        t
    }

    fn describe(&self, t: Token) -> String {
        match t.tok {
            Tok::End if self.text.trim().is_empty() => "an empty expression".into(),
            Tok::End => "the end of the expression".into(),
            _ => format!("`{}`", &self.text[t.start..t.end]),
        }
    }

    fn unexpected(&self, t: Token, expected: &str) -> ExprError {
        err(
            t.start,
            t.end,
            format!("expected {expected}, found {}", self.describe(t)),
        )
    }

    fn sum(&mut self) -> Result<ExprNode, ExprError> {
        let mut lhs = self.product()?;
        while let Tok::Op(c @ (b'+' | b'-')) = self.peek().tok {
            let t = self.bump();
            self.operator(t)?;
            let rhs = self.product()?;
            let op = if c == b'+' { BinOp::Add } else { BinOp::Sub };
            lhs = ExprNode::Bin(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    fn product(&mut self) -> Result<ExprNode, ExprError> {
        let mut lhs = self.unary()?;
        while let Tok::Op(c @ (b'*' | b'/')) = self.peek().tok {
            let t = self.bump();
            self.operator(t)?;
            let rhs = self.unary()?;
            let op = if c == b'*' { BinOp::Mul } else { BinOp::Div };
            lhs = ExprNode::Bin(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<ExprNode, ExprError> {
        if self.peek().tok == Tok::Op(b'-') {
            let t = self.bump();
            self.operator(t)?;
            let inner = self.nested(t, Self::unary)?;
            return Ok(ExprNode::Neg(Box::new(inner)));
        }
        self.power()
    }

    fn power(&mut self) -> Result<ExprNode, ExprError> {
        let base = self.primary()?;
        if self.peek().tok == Tok::Op(b'^') {
            let t = self.bump();
            self.operator(t)?;
            let start = self.peek().start;
            let exp = self.nested(t, Self::exponent)?;
            self.check_exponent(&exp, start)?;
            return Ok(ExprNode::Bin(BinOp::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn exponent(&mut self) -> Result<ExprNode, ExprError> {
        if self.peek().tok == Tok::Op(b'-') {
            let t = self.bump();
            self.operator(t)?;
            let inner = self.nested(t, Self::exponent)?;
            return Ok(ExprNode::Neg(Box::new(inner)));
        }
        self.power()
    }

    /// Where the generator differentiates, an exponent must be constant: the derivative of
    /// `a^b` it forms, `b·a^(b-1)·a'`, holds only for a constant `b`.
    fn check_exponent(&self, exp: &ExprNode, start: usize) -> Result<(), ExprError> {
        let differentiated = self.rules.differentiated || self.in_derivative > 0;
        let mut varies = false;
        exp.for_each_ref(&mut |r| varies |= !matches!(r, Ref::Param(_)));
        if !(differentiated && varies) {
            return Ok(());
        }
        let end = self.tokens[self.pos.saturating_sub(1)].end.max(start);
        let text = &self.text[start..end];
        let mut e = err(
            start,
            end,
            format!("the exponent `{text}` varies in time, and a varying exponent cannot be differentiated"),
        );
        e.help = Some(
            "point heights, element ends and the arguments of rate()/accel() are differentiated: make the exponent constant (parameters only), or write `b^x` as `exp(x*ln(b))`"
                .into(),
        );
        Err(e)
    }

    fn primary(&mut self) -> Result<ExprNode, ExprError> {
        let t = self.bump();
        match t.tok {
            Tok::Num(v) => Ok(ExprNode::Num(v)),
            Tok::LParen => {
                let inner = self.nested(t, Self::sum)?;
                let close = self.peek();
                if close.tok != Tok::RParen {
                    return Err(self.unexpected(close, "`)`"));
                }
                self.bump();
                Ok(inner)
            }
            Tok::Name(dot) if self.peek().tok == Tok::LParen => self.call(t, dot),
            Tok::Name(dot) => {
                let (base, field) = match dot {
                    Some(d) => (&self.text[t.start..d], Some(&self.text[d + 1..t.end])),
                    None => (&self.text[t.start..t.end], None),
                };
                let name = Name {
                    base,
                    field,
                    start: t.start,
                    end: t.end,
                };
                match (self.resolve)(&name) {
                    Ok(r) => Ok(ExprNode::Ref(r)),
                    Err(ne) => {
                        self.errors.push(ExprError {
                            start: t.start,
                            end: t.end,
                            message: ne.message,
                            help: ne.help,
                        });
                        Ok(ExprNode::Num(f64::NAN))
                    }
                }
            }
            _ => {
                self.pos -= usize::from(t.tok != Tok::End);
                Err(self.unexpected(t, "a number, a name or `(`"))
            }
        }
    }

    fn call(&mut self, name_tok: Token, dot: Option<usize>) -> Result<ExprNode, ExprError> {
        let name = &self.text[name_tok.start..name_tok.end];
        let func = match (dot, Func::from_name(name)) {
            (None, Some(f)) => f,
            _ => {
                let mut e = err(
                    name_tok.start,
                    name_tok.end,
                    format!("unknown function `{name}`"),
                );
                e.help =
                    crate::diag::did_you_mean(name, Func::all().map(Func::name)).or_else(|| {
                        Some(format!(
                            "the functions are {}",
                            Func::all().map(Func::name).collect::<Vec<_>>().join(", ")
                        ))
                    });
                return Err(e);
            }
        };
        if func.is_derivative() && !self.rules.derivatives {
            let mut e = err(
                name_tok.start,
                name_tok.end,
                format!("`{name}()` is only allowed in outputs"),
            );
            e.help = Some("time derivatives are computed by the generator for outputs".into());
            return Err(e);
        }
        self.operator(name_tok)?;
        self.bump(); // `(`
        let derivative = usize::from(func.is_derivative());
        self.in_derivative += derivative;
        let args = self.nested(name_tok, |p| {
            let mut args = vec![p.sum()?];
            while p.peek().tok == Tok::Comma {
                p.bump();
                args.push(p.sum()?);
            }
            Ok(args)
        });
        self.in_derivative -= derivative;
        let args = args?;
        let close = self.peek();
        if close.tok != Tok::RParen {
            return Err(self.unexpected(close, "`,` or `)`"));
        }
        self.bump();
        if args.len() != func.arity() {
            let s = if func.arity() == 1 { "" } else { "s" };
            return Err(err(
                name_tok.start,
                close.end,
                format!(
                    "`{name}` takes {} argument{s}, got {}",
                    func.arity(),
                    args.len()
                ),
            ));
        }
        Ok(ExprNode::Call(func, args))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Resolves `a`..`e` to params 0..4, `body.pitch` to a pose, and nothing else.
    fn p(text: &str) -> Result<ExprNode, Vec<ExprError>> {
        parse(
            text,
            Rules::default(),
            &mut |n: &Name| match (n.base, n.field) {
                (b, None) if b.len() == 1 && ("a"..="e").contains(&b) => {
                    Ok(Ref::Param((b.as_bytes()[0] - b'a') as usize))
                }
                ("body", Some("pitch")) => Ok(Ref::Pose(0, crate::ast::Pose::Pitch)),
                _ => Err(NameError {
                    message: format!("unknown name `{}`", n.base),
                    help: None,
                }),
            },
        )
    }

    /// Renders a tree fully parenthesised.
    fn show(n: &ExprNode) -> String {
        match n {
            ExprNode::Num(v) => format!("{v}"),
            ExprNode::Ref(Ref::Param(i)) => ((b'a' + *i as u8) as char).to_string(),
            ExprNode::Ref(r) => format!("{r:?}"),
            ExprNode::Neg(a) => format!("(-{})", show(a)),
            ExprNode::Bin(op, a, b) => {
                let o = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                    BinOp::Pow => "^",
                };
                format!("({}{o}{})", show(a), show(b))
            }
            ExprNode::Call(f, args) => {
                format!(
                    "{}({})",
                    f.name(),
                    args.iter().map(show).collect::<Vec<_>>().join(",")
                )
            }
        }
    }

    fn ok(text: &str) -> String {
        show(&p(text).unwrap_or_else(|e| panic!("{text}: {e:?}")))
    }

    fn fail(text: &str) -> (usize, usize, String) {
        let e = p(text).expect_err(text);
        (e[0].start, e[0].end, e[0].message.clone())
    }

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(ok("a + b * c"), "(a+(b*c))");
        assert_eq!(ok("a - b - c"), "((a-b)-c)");
        assert_eq!(ok("a / b / c"), "((a/b)/c)");
        assert_eq!(ok("a * b / c * d"), "(((a*b)/c)*d)");
        assert_eq!(ok("-a^2"), "(-(a^2))");
        assert_eq!(ok("a^b^c"), "(a^(b^c))");
        assert_eq!(ok("2^-1"), "(2^(-1))");
        assert_eq!(ok("2^-b^2"), "(2^(-(b^2)))");
        assert_eq!(ok("-a*b"), "((-a)*b)");
        assert_eq!(ok("a*-b"), "(a*(-b))");
        assert_eq!(ok("--a"), "(-(-a))");
        assert_eq!(ok("(a + b) * c"), "((a+b)*c)");
        assert_eq!(ok("a - -b"), "(a-(-b))");
        assert_eq!(ok("(-a)^2"), "((-a)^2)");
    }

    #[test]
    fn numbers_names_calls() {
        assert_eq!(ok("1"), "1");
        assert_eq!(ok("1.5"), "1.5");
        assert_eq!(ok("1e-3"), "0.001");
        assert_eq!(ok(".5"), "0.5");
        assert_eq!(ok("2.5E2"), "250");
        assert_eq!(ok("min(a, b*2)"), "min(a,(b*2))");
        assert_eq!(ok("sqrt(a)^2"), "(sqrt(a)^2)");
        assert_eq!(ok("sin(body.pitch)"), "sin(Pose(0, Pitch))");
        assert_eq!(ok(" a\t+ b "), "(a+b)");
    }

    #[test]
    fn syntax_errors_point_at_the_character() {
        assert_eq!(
            fail("a + * b"),
            (4, 5, "expected a number, a name or `(`, found `*`".into())
        );
        assert_eq!(
            fail("(a + b"),
            (6, 6, "expected `)`, found the end of the expression".into())
        );
        assert_eq!(
            fail("a b"),
            (2, 3, "expected an operator, found `b`".into())
        );
        assert_eq!(fail("a # b"), (2, 3, "unexpected character `#`".into()));
        assert_eq!(
            fail(""),
            (
                0,
                0,
                "expected a number, a name or `(`, found an empty expression".into()
            )
        );
        assert_eq!(
            fail("1e+"),
            (1, 3, "malformed exponent: expected digits after `e`".into())
        );
        assert_eq!(
            fail("a.b.c"),
            (3, 4, "a name may contain only one `.`".into())
        );
        assert_eq!(fail("a."), (1, 2, "expected a field name after `.`".into()));
        assert_eq!(fail("foo(a)"), (0, 3, "unknown function `foo`".into()));
        assert_eq!(
            fail("min(a)"),
            (0, 6, "`min` takes 2 arguments, got 1".into())
        );
        assert_eq!(
            fail("sin(a, b)"),
            (0, 9, "`sin` takes 1 argument, got 2".into())
        );
        assert_eq!(
            fail("2 * rate(a)"),
            (4, 8, "`rate()` is only allowed in outputs".into())
        );
        assert_eq!(
            fail("1e999"),
            (0, 5, "number `1e999` is out of range".into())
        );
        assert_eq!(fail("a)"), (1, 2, "expected an operator, found `)`".into()));
    }

    #[test]
    fn all_name_errors_are_collected() {
        let e = p("x + a * yy").unwrap_err();
        assert_eq!(e.len(), 2);
        assert_eq!((e[0].start, e[0].end), (0, 1));
        assert_eq!((e[1].start, e[1].end), (8, 10));
        assert_eq!(e[1].message, "unknown name `yy`");
    }

    #[test]
    fn derivatives_in_outputs() {
        let n = parse(
            "accel(t)",
            Rules {
                derivatives: true,
                differentiated: false,
            },
            &mut |_| Ok(Ref::Time),
        )
        .unwrap();
        assert!(n.uses_derivatives());
        assert_eq!(n.refs(), vec![Ref::Time]);
    }
}
