//! Stage 1: TOML text to a generic tree that keeps the span of every key and value.
//!
//! `toml` reports spans through `serde_spanned`'s deserializer protocol; we speak that protocol
//! directly (instead of using `toml::Spanned`) so that items without a span (the implicit tables
//! of dotted keys, the map a datetime is encoded as) degrade gracefully instead of failing.

use std::fmt;
use std::ops::Range;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};

use crate::ast::{FileId, Span};
use crate::diag::Diagnostic;

/// A string value with the information needed to point inside it.
#[derive(Clone, Debug)]
pub(crate) struct SStr {
    /// The text (after template substitution, if any).
    pub text: String,
    /// Span of the value in the spec (including quotes).
    pub span: Span,
    /// Byte offset in the file where `text` starts verbatim, when the source spells the text
    /// exactly (no escapes, not changed by templates); lets errors point at a character.
    pub base: Option<usize>,
}

impl SStr {
    /// The span of the byte range `start..end` of `text`, or the whole string's span when the
    /// text does not map verbatim to the source.
    pub fn sub_span(&self, start: usize, end: usize) -> Span {
        match self.base {
            Some(b) => Span {
                file: self.span.file,
                start: b + start,
                end: b + end.max(start + 1).min(self.text.len().max(start + 1)),
            },
            None => self.span,
        }
    }
}

/// A key of a table.
#[derive(Clone, Debug)]
pub(crate) struct Key {
    /// The key.
    pub name: String,
    /// Its span.
    pub span: Span,
}

/// A value of the tree.
#[derive(Clone, Debug)]
pub(crate) enum Val {
    Str(SStr),
    /// An integer, with its text as an expression (for fields that take expressions).
    Int(i64, SStr),
    /// A float, with its text as an expression.
    Float(f64, SStr),
    Bool(bool),
    Datetime,
    Array(Vec<Node>),
    Table(Table),
}

/// A value with its span.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub val: Val,
    pub span: Span,
}

/// A table: keys in document order.
#[derive(Clone, Debug)]
pub(crate) struct Table {
    pub entries: Vec<(Key, Node)>,
    pub span: Span,
}

impl Val {
    /// What the value is, for "expected X, found Y" messages.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Val::Str(_) => "a string",
            Val::Int(..) => "an integer",
            Val::Float(..) => "a float",
            Val::Bool(_) => "a boolean",
            Val::Datetime => "a datetime",
            Val::Array(_) => "an array",
            Val::Table(_) => "a table",
        }
    }
}

/// Parses one file's text. On a syntax error returns the located diagnostic.
pub(crate) fn parse_toml(file: FileId, text: &str) -> Result<Table, Diagnostic> {
    match toml::from_str::<RawNode>(text) {
        Ok(raw) => {
            let whole = 0..0;
            let node = convert(file, text, raw, &whole);
            match node.val {
                Val::Table(t) => Ok(t),
                _ => unreachable!("a TOML document is a table"),
            }
        }
        Err(e) => {
            let span = e.span().map(|r| {
                let end = r.end.max(r.start + 1).min(text.len().max(r.start));
                Span {
                    file,
                    start: r.start,
                    end,
                }
            });
            let msg = e.message().trim().to_string();
            let msg = if msg.contains("$__toml_private_datetime") {
                "dates and times are not allowed in a spec file".to_string()
            } else {
                format!("TOML syntax error: {msg}")
            };
            Err(Diagnostic {
                span,
                ..Diagnostic::unlocated(msg)
            })
        }
    }
}

/// Converts the raw tree to [`Node`]s, filling missing spans from the parent.
fn convert(file: FileId, text: &str, raw: RawNode, parent: &Range<usize>) -> Node {
    let range = raw.span.unwrap_or_else(|| parent.clone());
    let span = Span {
        file,
        start: range.start,
        end: range.end,
    };
    let val = match raw.val {
        RawVal::Str(s) => {
            let base = verbatim_base(text, &range, &s);
            Val::Str(SStr {
                text: s,
                span,
                base,
            })
        }
        RawVal::Int(i) => Val::Int(i, number_text(text, &range, span, i.to_string())),
        RawVal::Float(f) => Val::Float(f, number_text(text, &range, span, format!("{f:?}"))),
        RawVal::Bool(b) => Val::Bool(b),
        RawVal::Array(items) => Val::Array(
            items
                .into_iter()
                .map(|n| convert(file, text, n, &range))
                .collect(),
        ),
        RawVal::Table(entries) => {
            if entries.len() == 1 && entries[0].0.name == DATETIME_KEY {
                Val::Datetime
            } else {
                let entries = entries
                    .into_iter()
                    .map(|(k, v)| {
                        let fallback = k.span.clone().unwrap_or_else(|| range.clone());
                        let value = convert(file, text, v, &fallback);
                        let kr = k.span.unwrap_or(value.span.start..value.span.end);
                        let key = Key {
                            name: k.name,
                            span: Span {
                                file,
                                start: kr.start,
                                end: kr.end,
                            },
                        };
                        (key, value)
                    })
                    .collect();
                Val::Table(Table { entries, span })
            }
        }
    };
    Node { val, span }
}

/// A number's text for use as an expression: as written when that is plain decimal notation
/// (so errors can point into it), else `fallback`.
fn number_text(text: &str, range: &Range<usize>, span: Span, fallback: String) -> SStr {
    let slice = text.get(range.clone()).unwrap_or("");
    let plain = !slice.is_empty()
        && slice
            .bytes()
            .all(|c| c.is_ascii_digit() || b".eE+-".contains(&c))
        && slice.parse::<f64>().is_ok();
    if plain {
        let t = slice.trim_start_matches('+');
        let base = Some(range.start + (slice.len() - t.len()));
        SStr {
            text: t.to_string(),
            span,
            base,
        }
    } else {
        SStr {
            text: fallback,
            span,
            base: None,
        }
    }
}

/// Where `s` starts verbatim in `text[range]`: the range is the string itself (a number written
/// as-is) or the string in one pair of quotes.
fn verbatim_base(text: &str, range: &Range<usize>, s: &str) -> Option<usize> {
    let slice = text.get(range.clone())?;
    if slice == s {
        return Some(range.start);
    }
    let bytes = slice.as_bytes();
    if bytes.len() == s.len() + 2
        && (bytes[0] == b'"' || bytes[0] == b'\'')
        && bytes[bytes.len() - 1] == bytes[0]
        && &slice[1..slice.len() - 1] == s
    {
        return Some(range.start + 1);
    }
    None
}

const DATETIME_KEY: &str = "$__toml_private_datetime";
const SPANNED_NAME: &str = "$__serde_spanned_private_Spanned";
const START_FIELD: &str = "$__serde_spanned_private_start";
const END_FIELD: &str = "$__serde_spanned_private_end";
const VALUE_FIELD: &str = "$__serde_spanned_private_value";
const SPANNED_FIELDS: &[&str] = &[START_FIELD, END_FIELD, VALUE_FIELD];

struct RawNode {
    val: RawVal,
    span: Option<Range<usize>>,
}

enum RawVal {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
    Array(Vec<RawNode>),
    Table(Vec<(RawKey, RawNode)>),
}

struct RawKey {
    name: String,
    span: Option<Range<usize>>,
}

impl<'de> Deserialize<'de> for RawKey {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawKey;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a key")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<RawKey, E> {
                Ok(RawKey {
                    name: s.to_string(),
                    span: None,
                })
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawKey, A::Error> {
                let (mut start, mut end, mut name) = (None, None, None);
                while let Some(k) = map.next_key::<String>()? {
                    match k.as_str() {
                        START_FIELD => start = Some(map.next_value::<usize>()?),
                        END_FIELD => end = Some(map.next_value::<usize>()?),
                        VALUE_FIELD => name = Some(map.next_value::<String>()?),
                        _ => return Err(de::Error::custom("unexpected field in a spanned key")),
                    }
                }
                match (start, end, name) {
                    (Some(s), Some(e), Some(name)) => Ok(RawKey {
                        name,
                        span: Some(s..e),
                    }),
                    _ => Err(de::Error::custom("incomplete spanned key")),
                }
            }
        }
        d.deserialize_struct(SPANNED_NAME, SPANNED_FIELDS, V)
    }
}

impl<'de> Deserialize<'de> for RawNode {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct(SPANNED_NAME, SPANNED_FIELDS, NodeVisitor)
    }
}

/// The visitor for a node: the spanned protocol's map wraps a [`RawVal`]; anything else is a
/// plain value without span (handled like [`ValVisitor`] does).
struct NodeVisitor;

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = RawNode;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a TOML value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<RawNode, E> {
        ValVisitor.visit_bool(v).map(plain)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawNode, E> {
        ValVisitor.visit_i64(v).map(plain)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawNode, E> {
        ValVisitor.visit_u64(v).map(plain)
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawNode, E> {
        ValVisitor.visit_f64(v).map(plain)
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<RawNode, E> {
        ValVisitor.visit_str(v).map(plain)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<RawNode, A::Error> {
        ValVisitor.visit_seq(seq).map(plain)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawNode, A::Error> {
        // Either the spanned protocol's map or a plain (span-less) table.
        let mut entries = Vec::new();
        let (mut start, mut end, mut value) = (None, None, None);
        while let Some(k) = map.next_key::<RawKey>()? {
            match k.name.as_str() {
                START_FIELD if k.span.is_none() => start = Some(map.next_value::<usize>()?),
                END_FIELD if k.span.is_none() => end = Some(map.next_value::<usize>()?),
                VALUE_FIELD if k.span.is_none() => value = Some(map.next_value::<RawVal>()?),
                _ => entries.push((k, map.next_value::<RawNode>()?)),
            }
        }
        match (start, end, value) {
            (Some(s), Some(e), Some(v)) if entries.is_empty() => Ok(RawNode {
                val: v,
                span: Some(s..e),
            }),
            _ => Ok(plain(RawVal::Table(entries))),
        }
    }
}

fn plain(val: RawVal) -> RawNode {
    RawNode { val, span: None }
}

struct ValVisitor;

impl<'de> Deserialize<'de> for RawVal {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ValVisitor)
    }
}

impl<'de> Visitor<'de> for ValVisitor {
    type Value = RawVal;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a TOML value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<RawVal, E> {
        Ok(RawVal::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawVal, E> {
        Ok(RawVal::Int(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawVal, E> {
        i64::try_from(v)
            .map(RawVal::Int)
            .map_err(|_| E::custom("integer out of range"))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawVal, E> {
        Ok(RawVal::Float(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<RawVal, E> {
        Ok(RawVal::Str(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<RawVal, E> {
        Ok(RawVal::Str(v))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RawVal, A::Error> {
        let mut items = Vec::new();
        while let Some(n) = seq.next_element::<RawNode>()? {
            items.push(n);
        }
        Ok(RawVal::Array(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawVal, A::Error> {
        let mut entries = Vec::new();
        while let Some(k) = map.next_key::<RawKey>()? {
            // A datetime arrives as a one-entry map; its value is a string.
            entries.push((k, map.next_value::<RawNode>()?));
        }
        Ok(RawVal::Table(entries))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry<'a>(t: &'a Table, key: &str) -> &'a Node {
        &t.entries.iter().find(|(k, _)| k.name == key).unwrap().1
    }

    #[test]
    fn spans_and_verbatim_bases() {
        let text =
            "a = \"x + y\"\nb = 'lit'\nc = \"esc\\t\"\nd = +1.5e3\ne.f = 6_491\nt = 2024-01-01\n";
        let root = parse_toml(FileId(0), text).unwrap();
        let keys: Vec<&str> = root.entries.iter().map(|(k, _)| k.name.as_str()).collect();
        assert_eq!(keys, ["a", "b", "c", "d", "e", "t"]);
        let Val::Str(a) = &entry(&root, "a").val else {
            panic!()
        };
        assert_eq!((a.span.start, a.span.end, a.base), (4, 11, Some(5)));
        assert_eq!(a.sub_span(4, 5).start, 9); // the `y`
        let Val::Str(b) = &entry(&root, "b").val else {
            panic!()
        };
        assert_eq!(b.base, Some(17));
        let Val::Str(c) = &entry(&root, "c").val else {
            panic!()
        };
        assert_eq!((c.text.as_str(), c.base), ("esc\t", None));
        assert_eq!(c.sub_span(1, 2), c.span);
        let Val::Float(v, d) = &entry(&root, "d").val else {
            panic!()
        };
        assert_eq!((*v, d.text.as_str(), d.base), (1500.0, "1.5e3", Some(39)));
        let Val::Table(e) = &entry(&root, "e").val else {
            panic!()
        };
        let Val::Int(i, f) = &entry(e, "f").val else {
            panic!()
        };
        assert_eq!((*i, f.text.as_str(), f.base), (6491, "6491", None));
        assert!(matches!(entry(&root, "t").val, Val::Datetime));
        let (k, _) = &root.entries[4];
        assert_eq!(&text[k.span.start..k.span.end], "e");
    }

    #[test]
    fn syntax_errors_have_spans() {
        let d = parse_toml(FileId(0), "a = 1\nb = = 2\n").unwrap_err();
        assert!(
            d.message.starts_with("TOML syntax error: "),
            "{}",
            d.message
        );
        assert_eq!(d.span.map(|s| s.start), Some(10));
    }
}
