//! Just enough of an SVG reader for the figures `plotters` writes: every element with its
//! attributes (and a `<text>`'s content), with the geometry the figure tests check.

use std::collections::HashMap;

/// One element of an SVG file.
#[derive(Clone, Debug)]
pub struct Element {
    /// Tag name (`polyline`, `circle`, `polygon`, `rect`, `text`, ...).
    pub name: String,
    /// Attributes, unescaped.
    pub attrs: HashMap<String, String>,
    /// The text of a `<text>` element, trimmed.
    pub text: String,
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// Every element of `svg`, in document order.
pub fn parse(svg: &str) -> Vec<Element> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        rest = &rest[start + 1..];
        let end = rest.find('>').expect("a closed tag");
        let tag = &rest[..end];
        rest = &rest[end + 1..];
        if tag.starts_with('/') || tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        let name_end = tag
            .find(|c: char| c.is_whitespace() || c == '/')
            .unwrap_or(tag.len());
        let name = tag[..name_end].to_string();
        let mut attrs = HashMap::new();
        let mut a = &tag[name_end..];
        while let Some(eq) = a.find("=\"") {
            let key = a[..eq].trim().trim_start_matches('/').trim().to_string();
            let after = &a[eq + 2..];
            let close = after.find('"').expect("a closed attribute");
            attrs.insert(key, unescape(&after[..close]));
            a = &after[close + 1..];
        }
        let text = if name == "text" {
            let close = rest.find("</text>").expect("a closed text");
            unescape(rest[..close].trim())
        } else {
            String::new()
        };
        out.push(Element { name, attrs, text });
    }
    out
}

impl Element {
    /// A numeric attribute.
    pub fn num(&self, key: &str) -> f64 {
        self.attrs
            .get(key)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{} has no numeric `{key}`: {:?}", self.name, self.attrs))
    }

    /// An attribute, or "".
    pub fn attr(&self, key: &str) -> &str {
        self.attrs.get(key).map_or("", String::as_str)
    }

    /// The vertices of a `polyline` or `polygon`.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.attr("points")
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').expect("x,y");
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    }

    /// The colour it is drawn in: a polyline's stroke, else its fill.
    pub fn color(&self) -> &str {
        if self.name == "polyline" || self.name == "line" {
            self.attr("stroke")
        } else {
            self.attr("fill")
        }
    }

    /// The centre of a marker (`circle`, `polygon`, `rect`) or the anchor of a `text`.
    pub fn centre(&self) -> (f64, f64) {
        match self.name.as_str() {
            "circle" => (self.num("cx"), self.num("cy")),
            "rect" => (
                self.num("x") + 0.5 * self.num("width"),
                self.num("y") + 0.5 * self.num("height"),
            ),
            "text" => (self.num("x"), self.num("y")),
            _ => {
                let p = self.points();
                let n = p.len() as f64;
                (
                    p.iter().map(|q| q.0).sum::<f64>() / n,
                    p.iter().map(|q| q.1).sum::<f64>() / n,
                )
            }
        }
    }
}

impl Element {
    /// A polyline's mean x at its first point's y; else [`Element::centre`].
    pub fn middle(&self) -> (f64, f64) {
        if self.name == "polyline" {
            let p = self.points();
            (p.iter().map(|q| q.0).sum::<f64>() / p.len() as f64, p[0].1)
        } else {
            self.centre()
        }
    }

    /// The leftmost x it covers.
    pub fn left(&self) -> f64 {
        match self.name.as_str() {
            "polyline" | "polygon" => self
                .points()
                .iter()
                .map(|p| p.0)
                .fold(f64::INFINITY, f64::min),
            "rect" => self.num("x"),
            "circle" => self.num("cx") - self.num("r"),
            _ => self.centre().0,
        }
    }
}

/// The parsed SVG file at `path`, with its width.
pub fn read(path: &std::path::Path) -> (Vec<Element>, f64) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let all = parse(&text);
    let width = all
        .iter()
        .find(|e| e.name == "svg")
        .map(|e| e.num("width"))
        .expect("an <svg> element");
    (all, width)
}

/// The `text` elements whose content is exactly `s`.
pub fn texts<'a>(all: &'a [Element], s: &str) -> Vec<&'a Element> {
    all.iter()
        .filter(|e| e.name == "text" && e.text == s)
        .collect()
}
