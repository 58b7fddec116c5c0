//! Lenient XML loading (TinyXML accepts what the shipped DualSPHysics examples rely on,
//! formats.md §4.2) and typed attribute access with `#` expressions.

use super::expr::{Vars, eval};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// Rewrites the TinyXML leniencies into well-formed XML without moving any line break, so that
/// line numbers in messages stay those of the user's file:
/// * the `<?xml …?>` declaration is blanked wherever it stands (a comment may precede it);
/// * `<` and `>` inside quoted attribute values become entities;
/// * a bare `&` that starts no entity becomes `&amp;`;
/// * `--` inside a comment (a command line with options, a `---` rule) becomes `- `, and a
///   comment body ending in `-` ends in a space instead (XML 1.0 §2.5 forbids both).
pub fn make_well_formed(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = String::with_capacity(src.len() + 64);
    let mut i = 0;
    while i < b.len() {
        if src[i..].starts_with("<!--") {
            let close = src[i + 4..].find("-->").map(|e| i + 4 + e);
            let body_end = close.unwrap_or(b.len());
            out.push_str("<!--");
            out.push_str(&comment_body(&src[i + 4..body_end]));
            if close.is_some() {
                out.push_str("-->");
            }
            i = close.map(|c| c + 3).unwrap_or(b.len());
        } else if src[i..].starts_with("<?") {
            let end = src[i..].find("?>").map(|e| i + e + 2).unwrap_or(b.len());
            out.extend(
                src[i..end]
                    .chars()
                    .map(|c| if c == '\n' { '\n' } else { ' ' }),
            );
            i = end;
        } else if src[i..].starts_with("<![CDATA[") {
            let end = src[i..].find("]]>").map(|e| i + e + 3).unwrap_or(b.len());
            out.push_str(&src[i..end]);
            i = end;
        } else if b[i] == b'<' {
            // Inside a tag: copy until the closing '>' that is outside quotes.
            let mut quote: Option<u8> = None;
            out.push('<');
            i += 1;
            while i < b.len() {
                let c = b[i];
                match quote {
                    Some(q) if c == q => quote = None,
                    Some(_) if c == b'<' => {
                        out.push_str("&lt;");
                        i += 1;
                        continue;
                    }
                    Some(_) if c == b'>' => {
                        out.push_str("&gt;");
                        i += 1;
                        continue;
                    }
                    Some(_) if c == b'&' && !starts_entity(&src[i..]) => {
                        out.push_str("&amp;");
                        i += 1;
                        continue;
                    }
                    None if c == b'"' || c == b'\'' => quote = Some(c),
                    None if c == b'>' => {
                        out.push('>');
                        i += 1;
                        break;
                    }
                    _ => {}
                }
                let ch = src[i..].chars().next().unwrap();
                out.push(ch);
                i += ch.len_utf8();
            }
        } else {
            if b[i] == b'&' && !starts_entity(&src[i..]) {
                out.push_str("&amp;");
                i += 1;
                continue;
            }
            if b[i] == b'>' {
                out.push_str("&gt;");
                i += 1;
                continue;
            }
            let ch = src[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

/// A comment body made legal: every `-` that follows a `-` becomes a space, and so does a
/// final `-` (it would touch the closing `-->`). Same length, same line breaks.
fn comment_body(body: &str) -> String {
    let mut out = String::with_capacity(body.len());
    let mut prev_dash = false;
    for c in body.chars() {
        let dash = c == '-' && !prev_dash;
        out.push(if c == '-' && prev_dash { ' ' } else { c });
        prev_dash = dash;
    }
    if out.ends_with('-') {
        out.pop();
        out.push(' ');
    }
    out
}

fn starts_entity(s: &str) -> bool {
    let end = s.find(';').unwrap_or(0);
    end > 1
        && end < 10
        && s[1..end]
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '#')
}

/// A parsed document with its path, for error messages with line numbers.
pub struct XmlDoc {
    pub path: PathBuf,
    /// The text as parsed (`make_well_formed`).
    pub text: String,
    /// The text as the file has it (Latin-1 bytes read as such).
    pub source: String,
}

impl XmlDoc {
    pub fn load(path: &Path) -> Result<Self> {
        let raw = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        // Some shipped files carry Windows-1252 bytes: read them as Latin-1 (formats.md §8).
        let text = match String::from_utf8(raw) {
            Ok(s) => s,
            Err(e) => e.into_bytes().iter().map(|&c| c as char).collect(),
        };
        Ok(XmlDoc {
            path: path.to_path_buf(),
            text: make_well_formed(&text),
            source: text,
        })
    }
    pub fn parse(&self) -> Result<roxmltree::Document<'_>> {
        roxmltree::Document::parse(&self.text).map_err(|e| Error::Xml {
            path: self.path.clone(),
            msg: e.to_string(),
        })
    }
}

/// Attribute access for one document: resolves `#` expressions against the case variables
/// and reports faults with the file, the line and the element.
pub struct Ctx<'a> {
    pub path: &'a Path,
    pub doc: &'a roxmltree::Document<'a>,
    pub vars: Vars,
}

pub type Node<'a, 'i> = roxmltree::Node<'a, 'i>;

impl<'a> Ctx<'a> {
    pub fn line(&self, n: Node) -> u32 {
        self.doc.text_pos_at(n.range().start).row
    }
    pub fn err(&self, n: Node, msg: impl std::fmt::Display) -> Error {
        Error::case(
            self.path,
            format!("line {}: <{}>: {}", self.line(n), n.tag_name().name(), msg),
        )
    }
    pub fn attr_str<'n>(&self, n: Node<'n, '_>, name: &str) -> Option<&'n str> {
        n.attribute(name)
    }
    /// A numeric attribute; `#expr` values are evaluated.
    pub fn num_opt(&self, n: Node, name: &str) -> Result<Option<f64>> {
        let Some(s) = n.attribute(name) else {
            return Ok(None);
        };
        self.eval_str(n, name, s).map(Some)
    }
    pub fn eval_str(&self, n: Node, name: &str, s: &str) -> Result<f64> {
        let s = s.trim();
        let e = s.strip_prefix('#').unwrap_or(s);
        // A long value is quoted by its start.
        let shown: String = if s.chars().count() > 80 {
            s.chars().take(80).chain("...".chars()).collect()
        } else {
            s.to_string()
        };
        let v = eval(e, &self.vars)
            .map_err(|m| self.err(n, format!("attribute {name}=\"{shown}\": {m}")))?;
        if !v.is_finite() {
            return Err(self.err(
                n,
                format!("attribute {name}=\"{shown}\" is {v}, not a finite number"),
            ));
        }
        Ok(v)
    }
    pub fn num(&self, n: Node, name: &str) -> Result<f64> {
        self.num_opt(n, name)?
            .ok_or_else(|| self.err(n, format!("missing attribute '{name}'")))
    }
    pub fn num_or(&self, n: Node, name: &str, def: f64) -> Result<f64> {
        Ok(self.num_opt(n, name)?.unwrap_or(def))
    }
    /// `x y z` attributes of a point-like element (missing components are 0).
    pub fn xyz(&self, n: Node) -> Result<[f64; 3]> {
        Ok([
            self.num_or(n, "x", 0.0)?,
            self.num_or(n, "y", 0.0)?,
            self.num_or(n, "z", 0.0)?,
        ])
    }
    pub fn bool_attr(&self, n: Node, name: &str) -> Result<Option<bool>> {
        match n.attribute(name).map(|s| s.trim().to_ascii_lowercase()) {
            None => Ok(None),
            Some(s) if s == "true" || s == "1" => Ok(Some(true)),
            Some(s) if s == "false" || s == "0" => Ok(Some(false)),
            Some(s) => Err(self.err(n, format!("attribute {name}=\"{s}\" is not a boolean"))),
        }
    }
}

/// Element children, skipping the `_`-prefixed ones (ignored everywhere, formats.md §4.2) and
/// those with `active="false"`.
pub fn elements<'a, 'i>(n: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children().filter(|c| {
        c.is_element()
            && !c.tag_name().name().starts_with('_')
            && !matches!(c.attribute("active").map(|s| s.trim().to_ascii_lowercase()), Some(ref s) if s == "false" || s == "0")
    })
}

pub fn child<'a, 'i>(n: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    elements(n).find(|c| c.tag_name().name().eq_ignore_ascii_case(name))
}

/// An mk list such as `0`, `0,2`, `1-3` or `1,3-5` as its values; None when malformed (an
/// empty list is empty).
pub fn parse_mk_list(s: &str) -> Option<Vec<u32>> {
    let mut v = Vec::new();
    for part in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b): (u32, u32) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
                if b < a {
                    return None;
                }
                v.extend(a..=b);
            }
            None => v.push(part.parse().ok()?),
        }
    }
    Some(v)
}

/// Runs the variable commands (`newvarcte`, `newvar`, `setvar`) under `node` in the order
/// GenCase runs them: document order, a `<list>`'s body only where a `<runlist>` runs it (as
/// many `times` as it says, with the values of that moment), so that `ctx.vars` ends as the
/// geometry leaves them (the values the sections after it read). Returns the `<exportvar
/// vars="a,b*">` exports (their values where the export runs; sorted by name, each once),
/// which GenCase writes into `Name.xml`'s `<uservars>`.
pub fn collect_vars(ctx: &mut Ctx, node: Node) -> Result<Vec<(String, f64)>> {
    let lists = child(node, "geometry")
        .and_then(|g| child(g, "commands"))
        .map(named_lists)
        .unwrap_or_default();
    let mut exported: std::collections::BTreeMap<String, f64> = Default::default();
    walk_vars(ctx, node, &lists, &mut exported, 0)?;
    Ok(exported.into_iter().collect())
}

fn walk_vars(
    ctx: &mut Ctx,
    node: Node,
    lists: &Lists,
    exported: &mut std::collections::BTreeMap<String, f64>,
    depth: usize,
) -> Result<()> {
    for n in elements(node) {
        match n.tag_name().name() {
            "list" => {}
            "runlist" => {
                let (l, times) = runlist_target(ctx, n, lists, depth)?;
                for _ in 0..times {
                    walk_vars(ctx, l, lists, exported, depth + 1)?;
                }
            }
            "exportvar" => {
                let list = n
                    .attribute("vars")
                    .ok_or_else(|| ctx.err(n, "missing attribute vars"))?;
                for pat in list.split(',').map(str::trim).filter(|p| !p.is_empty()) {
                    let found = ctx.vars.matching(pat);
                    if found.is_empty() {
                        return Err(
                            ctx.err(n, format!("exportvar: no numeric variable matches '{pat}'"))
                        );
                    }
                    exported.extend(found);
                }
            }
            "newvarcte" | "newvar" | "setvar" => set_vars(ctx, n)?,
            _ => walk_vars(ctx, n, lists, exported, depth)?,
        }
    }
    Ok(())
}

/// The named `<list>`s of a `<commands>`, by name.
pub type Lists<'a, 'i> = std::collections::HashMap<&'a str, Node<'a, 'i>>;

/// The `<list name>`s of `commands` (the active ones, as the commands run them).
pub fn named_lists<'a, 'i>(commands: Node<'a, 'i>) -> Lists<'a, 'i> {
    elements(commands)
        .filter(|n| n.tag_name().name() == "list")
        .filter_map(|n| Some((n.attribute("name")?, n)))
        .collect()
}

/// The list a `<runlist>` at nesting `depth` runs and its `times` (1 by default, a whole
/// number from 0 to 1e6); an error for a list not defined, or nested more than 32 deep.
pub fn runlist_target<'a, 'i>(
    ctx: &Ctx,
    n: Node,
    lists: &Lists<'a, 'i>,
    depth: usize,
) -> Result<(Node<'a, 'i>, u32)> {
    let name = n.attribute("name").unwrap_or("");
    let l = *lists
        .get(name)
        .ok_or_else(|| ctx.err(n, format!("no <list name=\"{name}\">")))?;
    if depth > 32 {
        return Err(ctx.err(n, "runlist nested too deeply (recursive list?)"));
    }
    let times = ctx.num_or(n, "times", 1.0)?;
    if !(times >= 0.0 && times.fract() == 0.0 && times <= 1e6) {
        return Err(ctx.err(n, "runlist times must be a whole number (0 to 1e6)"));
    }
    Ok((l, times as u32))
}

/// One `newvarcte`, `newvar` or `setvar`: each attribute (but `comment` and `_`-prefixed
/// ones) a variable set to its value, evaluated with the variables set before it.
pub fn set_vars(ctx: &mut Ctx, n: Node) -> Result<()> {
    for a in n.attributes() {
        if a.name().starts_with('_') || a.name() == "comment" {
            continue;
        }
        let v = ctx.eval_str(n, a.name(), a.value())?;
        ctx.vars.set(a.name(), v);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{make_well_formed, parse_mk_list};

    #[test]
    fn mk_lists() {
        assert_eq!(parse_mk_list("50"), Some(vec![50]));
        assert_eq!(parse_mk_list("1,3-5"), Some(vec![1, 3, 4, 5]));
        assert_eq!(parse_mk_list(""), Some(vec![]));
        assert_eq!(parse_mk_list("5-3"), None);
        assert_eq!(parse_mk_list("a"), None);
    }

    fn parses(s: &str) -> bool {
        roxmltree::Document::parse(&make_well_formed(s)).is_ok()
    }

    #[test]
    fn double_dashes_in_comments_are_accepted_as_tinyxml_does() {
        let src = "<!--\n run: sphyrna x --tfit 3\n ---- rule ----\n--><case a=\"1\"><!-- end ---></case>";
        assert!(roxmltree::Document::parse(src).is_err());
        let fixed = make_well_formed(src);
        assert_eq!(fixed.len(), src.len());
        assert_eq!(fixed.lines().count(), src.lines().count());
        let doc = roxmltree::Document::parse(&fixed).unwrap();
        assert_eq!(doc.root_element().attribute("a"), Some("1"));
        // An unclosed comment stays an error.
        assert!(!parses("<case><!-- never closed </case>"));
    }

    #[test]
    fn quoted_brackets_and_bare_ampersands_are_escaped() {
        assert!(parses(
            "<?xml version=\"1.0\" ?><c v=\"a<b & c>d\">x & y</c>"
        ));
    }
}
