//! A span index over RON text: maps dotted paths (`fluid.rho0`, `blocks[1].min`)
//! to byte ranges, so that semantic errors can name file:line:col and `--set`
//! overrides can splice values into the text before it is deserialised.

/// One value of the document with its byte range.
#[derive(Clone, Debug)]
pub struct Node {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
    /// What it is.
    pub kind: NodeKind,
}

/// Shape of a value.
#[derive(Clone, Debug)]
pub enum NodeKind {
    /// Number, string, identifier, unit variant.
    Atom,
    /// `Name(key: value, ...)` or `(key: value, ...)`; `close` is the byte of `)`.
    Struct {
        /// Named fields in order.
        fields: Vec<(String, Node)>,
        /// Position of the closing parenthesis.
        close: usize,
    },
    /// `[a, b]`, `(a, b)`, `Some(a)`, `Variant(a)`, `{k: v}` (values only).
    Seq(Vec<Node>),
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Open(char),
    Close(char),
    Colon,
    Comma,
    Word(String),
}

fn tokens(s: &str) -> Vec<(usize, usize, Tok)> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i] as char;
        if c.is_whitespace() {
            i += 1;
        } else if s[i..].starts_with("//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if s[i..].starts_with("/*") {
            i = s[i + 2..].find("*/").map_or(b.len(), |k| i + 2 + k + 2);
        } else if c == '"' || c == '\'' {
            let st = i;
            i += 1;
            while i < b.len() && b[i] as char != c {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i = (i + 1).min(b.len());
            out.push((st, i, Tok::Word(s[st..i].to_string())));
        } else if "([{".contains(c) {
            out.push((i, i + 1, Tok::Open(c)));
            i += 1;
        } else if ")]}".contains(c) {
            out.push((i, i + 1, Tok::Close(c)));
            i += 1;
        } else if c == ':' {
            out.push((i, i + 1, Tok::Colon));
            i += 1;
        } else if c == ',' {
            out.push((i, i + 1, Tok::Comma));
            i += 1;
        } else {
            let st = i;
            while i < b.len() {
                let d = b[i] as char;
                if d.is_whitespace() || "()[]{}:,\"'".contains(d) {
                    break;
                }
                i += 1;
            }
            if i == st {
                i += 1;
            }
            out.push((st, i, Tok::Word(s[st..i].to_string())));
        }
    }
    out
}

struct Parser {
    t: Vec<(usize, usize, Tok)>,
    k: usize,
}

impl Parser {
    fn peek(&self, o: usize) -> Option<&Tok> {
        self.t.get(self.k + o).map(|x| &x.2)
    }

    fn value(&mut self) -> Option<Node> {
        let (start, end0, tok) = self.t.get(self.k)?.clone();
        match tok {
            Tok::Word(_) => {
                self.k += 1;
                if let Some(Tok::Open('(')) = self.peek(0) {
                    let mut n = self.group()?;
                    n.start = start;
                    Some(n)
                } else {
                    Some(Node {
                        start,
                        end: end0,
                        kind: NodeKind::Atom,
                    })
                }
            }
            Tok::Open(_) => self.group(),
            _ => None,
        }
    }

    /// Parses `( ... )`, `[ ... ]` or `{ ... }` starting at the current token.
    fn group(&mut self) -> Option<Node> {
        let (start, _, tok) = self.t.get(self.k)?.clone();
        let Tok::Open(open) = tok else { return None };
        self.k += 1;
        let named = open == '('
            && matches!(self.peek(0), Some(Tok::Word(_)))
            && matches!(self.peek(1), Some(Tok::Colon));
        let mut fields = Vec::new();
        let mut items = Vec::new();
        loop {
            match self.peek(0)? {
                Tok::Close(_) => {
                    let (close, end, _) = self.t[self.k].clone();
                    self.k += 1;
                    let kind = if named {
                        NodeKind::Struct { fields, close }
                    } else {
                        NodeKind::Seq(items)
                    };
                    return Some(Node { start, end, kind });
                }
                Tok::Comma => self.k += 1,
                _ => {
                    if named {
                        let Some(Tok::Word(key)) = self.peek(0).cloned() else {
                            return None;
                        };
                        self.k += 2; // key and ':'
                        fields.push((key, self.value()?));
                    } else {
                        let v = self.value()?;
                        if open == '{' && matches!(self.peek(0), Some(Tok::Colon)) {
                            self.k += 1;
                            items.push(self.value()?);
                        } else {
                            items.push(v);
                        }
                    }
                }
            }
        }
    }
}

/// Parses RON text into a span tree (`None` when the text is not well formed;
/// the deserialiser then reports the syntax error itself).
pub fn index(s: &str) -> Option<Node> {
    let mut p = Parser { t: tokens(s), k: 0 };
    p.value()
}

#[derive(Clone, Debug, PartialEq)]
enum Seg {
    Field(String),
    Index(usize),
}

fn segments(path: &str) -> Option<Vec<Seg>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(k) => (&part[..k], &part[k..]),
            None => (part, ""),
        };
        if !name.is_empty() {
            out.push(Seg::Field(name.to_string()));
        }
        while let Some(r) = rest.strip_prefix('[') {
            let close = r.find(']')?;
            out.push(Seg::Index(r[..close].trim().parse().ok()?));
            rest = &r[close + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    Some(out)
}

impl Node {
    fn child(&self, s: &Seg) -> Option<&Node> {
        match (&self.kind, s) {
            (NodeKind::Struct { fields, .. }, Seg::Field(f)) => {
                fields.iter().find(|(k, _)| k == f).map(|(_, v)| v)
            }
            (NodeKind::Seq(items), Seg::Index(i)) => items.get(*i),
            // See through `Some(...)` and one-element wrappers.
            (NodeKind::Seq(items), Seg::Field(_)) if items.len() == 1 => items[0].child(s),
            _ => None,
        }
    }

    /// The node at a dotted path.
    pub fn find(&self, path: &str) -> Option<&Node> {
        let segs = segments(path)?;
        let mut n = self;
        for s in &segs {
            n = n.child(s)?;
        }
        Some(n)
    }

    /// The deepest node on the path that exists (for locating errors on missing fields).
    pub fn find_nearest(&self, path: &str) -> &Node {
        let mut n = self;
        if let Some(segs) = segments(path) {
            for s in &segs {
                match n.child(s) {
                    Some(c) => n = c,
                    None => break,
                }
            }
        }
        n
    }
}

/// 1-based line and column of a byte offset.
pub fn line_col(s: &str, offset: usize) -> (usize, usize) {
    let before = &s[..offset.min(s.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.len(), |k| before.len() - k - 1)
        + 1;
    (line, col)
}

/// Replaces (or inserts) the value at `path` with the RON text `value`.
pub fn set(text: &str, path: &str, value: &str) -> Result<String, String> {
    if value.trim().is_empty() {
        return Err(
            "the value is empty: expected a RON value such as `0.02`, `true`, `\"name\"` or `WendlandC2`"
                .into(),
        );
    }
    let out = splice(text, path, value)?;
    if index(&out).is_none() {
        return Err(format!(
            "`{value}` is not one RON value (give each setting its own `--set KEY=VALUE`)"
        ));
    }
    Ok(out)
}

/// [`set`] without the check of the value.
fn splice(text: &str, path: &str, value: &str) -> Result<String, String> {
    let root = index(text).ok_or_else(|| "the document does not parse".to_string())?;
    let segs = segments(path).ok_or_else(|| format!("`{path}` is not a dotted path"))?;
    if let Some(n) = root.find(path) {
        return Ok(format!("{}{}{}", &text[..n.start], value, &text[n.end..]));
    }
    // Missing: insert into the deepest existing struct, wrapping the value in
    // `(key: ...)` for each missing intermediate field.
    let mut parent = &root;
    let mut k = 0;
    while k < segs.len() {
        match parent.child(&segs[k]) {
            Some(c) => parent = c,
            None => break,
        }
        k += 1;
    }
    let mut keys = Vec::new();
    for s in &segs[k..] {
        match s {
            Seg::Field(f) => keys.push(f.clone()),
            Seg::Index(_) => return Err(format!("`{path}`: index out of range")),
        }
    }
    let mut nested = value.to_string();
    for key in keys[1..].iter().rev() {
        nested = format!("({key}: {nested})");
    }
    let key = &keys[0];
    let target = match &parent.kind {
        NodeKind::Seq(items) if items.len() == 1 => &items[0],
        _ => parent,
    };
    match &target.kind {
        NodeKind::Struct { fields, close } => {
            let between = fields.last().map_or("", |(_, v)| &text[v.end..*close]);
            let sep = if fields.is_empty() || between.contains(',') {
                ""
            } else {
                ", "
            };
            Ok(format!(
                "{}{sep}{key}: {nested}, {}",
                &text[..*close],
                &text[*close..]
            ))
        }
        _ => Err(format!("`{path}`: no such field")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "Scene(\n  name: \"a\", // c\n  dx: 0.1,\n  blocks: [Box(min: [0, 0], max: [1, 2])],\n  c: Some(3.0),\n)";

    #[test]
    fn finds_nested_paths() {
        let r = index(DOC).unwrap();
        let n = r.find("blocks[0].max").unwrap();
        assert_eq!(&DOC[n.start..n.end], "[1, 2]");
        assert_eq!(line_col(DOC, n.start), (4, 34));
        let n = r.find("blocks[0].max[1]").unwrap();
        assert_eq!(&DOC[n.start..n.end], "2");
        assert!(r.find("blocks[3]").is_none());
    }

    #[test]
    fn an_empty_or_joined_value_is_refused() {
        assert!(set(DOC, "dx", "").unwrap_err().contains("empty"));
        let e = set(DOC, "dx", "0.04,t_end=1").unwrap_err();
        assert!(e.contains("`0.04,t_end=1` is not one RON value"), "{e}");
        assert!(set(DOC, "dx", "0.04").is_ok());
    }

    #[test]
    fn sets_and_inserts() {
        let s = set(DOC, "dx", "0.05").unwrap();
        assert!(s.contains("dx: 0.05,"));
        let s = set(DOC, "t_end", "2.0").unwrap();
        assert!(index(&s).unwrap().find("t_end").is_some());
        let s = set(DOC, "blocks[0].min[0]", "-1").unwrap();
        assert!(s.contains("min: [-1, 0]"));
        assert!(set(DOC, "blocks[4].min", "1").is_err());
        let s = set(DOC, "time_step.fixed", "0.1").unwrap();
        assert!(s.contains("time_step: (fixed: 0.1)"), "{s}");
    }
}
