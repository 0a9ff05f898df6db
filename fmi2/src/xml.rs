//! A tiny element tree over quick-xml, used by the modelDescription reader and writer (and by the
//! master for SSP files). Reading keeps every element and attribute, so the data-model mapping can be
//! tolerant of vendor annotations and attributes it does not use.
//!
//! The reader takes untrusted input (FMUs and SSP files from anywhere), so it enforces limits: at
//! most [`MAX_DEPTH`] levels of nesting and [`MAX_ATTRIBUTES`] attributes per element, and the
//! duplicate-attribute check is linear. Everything else it does is linear in the input size.
//!
//! Recursion: dropping an [`Element`] and writing one ([`Element::to_document`]) are iterative, so
//! any tree, however deep, is safe for them. The derived `Clone`, `Debug` and `PartialEq` recurse once
//! per level of nesting; for parsed trees that is bounded by [`MAX_DEPTH`] (tested), for trees built
//! in code it is the caller's depth.

use std::collections::HashSet;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::{Reader, Writer};

/// The parser refuses elements nested deeper than this (the root is level 1). Real
/// modelDescription and SSD files need fewer than 20 levels.
pub const MAX_DEPTH: usize = 256;

/// The parser refuses an element with more attributes than this. FMI and SSP elements have a few
/// dozen at most.
pub const MAX_ATTRIBUTES: usize = 10_000;

/// An XML element: name (with any prefix as written), attributes in document order, children.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// Concatenated text content directly inside this element (trimmed).
    pub text: String,
}

/// A problem reading XML: position and cause.
#[derive(Debug, thiserror::Error)]
#[error("XML error at byte {position}: {message}")]
pub struct XmlError {
    pub position: u64,
    pub message: String,
}

impl Element {
    pub fn new(name: impl Into<String>) -> Self {
        Element { name: name.into(), attrs: Vec::new(), children: Vec::new(), text: String::new() }
    }
    /// Builder: add an attribute.
    pub fn attr(mut self, k: &str, v: impl ToString) -> Self {
        self.attrs.push((k.to_string(), v.to_string()));
        self
    }
    /// Builder: add an attribute when the value is present.
    pub fn attr_opt<T: ToString>(self, k: &str, v: Option<T>) -> Self {
        match v {
            Some(v) => self.attr(k, v),
            None => self,
        }
    }
    /// Builder: add a child.
    pub fn child(mut self, c: Element) -> Self {
        self.children.push(c);
        self
    }
    /// Local name (prefix stripped).
    pub fn local_name(&self) -> &str {
        self.name.rsplit(':').next().unwrap_or(&self.name)
    }
    /// Attribute by name (exact, then by local name).
    pub fn get(&self, k: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == k)
            .or_else(|| self.attrs.iter().find(|(n, _)| n.rsplit(':').next() == Some(k)))
            .map(|(_, v)| v.as_str())
    }
    /// Children with the given local name.
    pub fn children_named<'a>(&'a self, local: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.local_name() == local)
    }
    /// First child with the given local name.
    pub fn first(&self, local: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.local_name() == local)
    }

    /// Parse a document and return its root element. Refuses nesting deeper than [`MAX_DEPTH`],
    /// more than [`MAX_ATTRIBUTES`] attributes on one element, and duplicate attributes.
    pub fn parse(text: &str) -> Result<Element, XmlError> {
        parse_with(text, Limits { depth: MAX_DEPTH, attributes: MAX_ATTRIBUTES })
    }

    /// Serialise as a UTF-8 document with an XML declaration, indented by two spaces.
    pub fn to_document(&self) -> String {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).expect("write to Vec");
        write_element(&mut w, self);
        let mut s = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
        s.push('\n');
        s
    }
}

/// Dropping is iterative: the descendants are moved onto an explicit stack, so each element is
/// dropped with no children left and a tree of any depth cannot overflow the call stack.
impl Drop for Element {
    fn drop(&mut self) {
        if self.children.iter().all(|c| c.children.is_empty()) {
            return; // leaves only: the ordinary drop recurses a single level
        }
        let mut pending = std::mem::take(&mut self.children);
        while let Some(mut el) = pending.pop() {
            pending.append(&mut el.children);
        }
    }
}

#[derive(Clone, Copy)]
struct Limits {
    depth: usize,
    attributes: usize,
}

/// 1-based line of a byte offset, for error messages.
fn line_of(text: &str, pos: u64) -> usize {
    let end = usize::try_from(pos).unwrap_or(usize::MAX).min(text.len());
    text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

fn parse_with(text: &str, limits: Limits) -> Result<Element, XmlError> {
    let mut reader = Reader::from_str(text);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let err = |r: &Reader<&[u8]>, m: String| XmlError { position: r.buffer_position(), message: m };
    loop {
        // Where the event starts: our own errors point at the start of the offending tag.
        let at = reader.buffer_position();
        let ev = reader.read_event().map_err(|e| err(&reader, e.to_string()))?;
        match ev {
            Event::Start(ref s) | Event::Empty(ref s) => {
                if stack.len() >= limits.depth {
                    return Err(XmlError {
                        position: at,
                        message: format!(
                            "nesting deeper than {} levels at line {} (element <{}>)",
                            limits.depth,
                            line_of(text, at),
                            String::from_utf8_lossy(s.name().as_ref())
                        ),
                    });
                }
                let el = start_to_element(text, at, s, limits)?;
                if matches!(ev, Event::Start(_)) {
                    stack.push(el);
                } else {
                    close(&mut stack, &mut root, el).map_err(|m| err(&reader, m))?;
                }
            }
            Event::End(_) => {
                let el = stack.pop().ok_or_else(|| err(&reader, "unbalanced end tag".into()))?;
                close(&mut stack, &mut root, el).map_err(|m| err(&reader, m))?;
            }
            Event::Text(t) => {
                if let Some(p) = stack.last_mut() {
                    let s = t.unescape().map_err(|e| err(&reader, e.to_string()))?;
                    let s = s.trim();
                    if !s.is_empty() {
                        p.text.push_str(s);
                    }
                }
            }
            Event::CData(t) => {
                if let Some(p) = stack.last_mut() {
                    p.text.push_str(&String::from_utf8_lossy(&t));
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !stack.is_empty() {
        return Err(err(&reader, format!("unclosed element <{}>", stack.last().map(|e| e.name.as_str()).unwrap_or(""))));
    }
    root.ok_or_else(|| err(&reader, "the document has no root element".into()))
}

/// A finished element goes to its parent, or becomes the root (only once).
fn close(stack: &mut [Element], root: &mut Option<Element>, el: Element) -> Result<(), String> {
    match stack.last_mut() {
        Some(p) => p.children.push(el),
        None if root.is_some() => return Err("more than one root element".into()),
        None => *root = Some(el),
    }
    Ok(())
}

/// Below this many attributes the duplicate check scans the keys seen so far; from there on it
/// uses a hash set, so the check is linear for any count.
const SMALL_ATTRIBUTE_COUNT: usize = 16;

/// `at` is the byte offset where the tag starts (for error messages).
fn start_to_element(text: &str, at: u64, s: &BytesStart, limits: Limits) -> Result<Element, XmlError> {
    let name = String::from_utf8_lossy(s.name().as_ref()).into_owned();
    let fail = |m: String| XmlError { position: at, message: format!("{m} at line {}", line_of(text, at)) };
    let mut el = Element::new(name);
    // quick-xml's own duplicate check compares each key with all previous ones (quadratic), so it
    // is off and the keys are checked here.
    let mut attributes = s.attributes();
    attributes.with_checks(false);
    let mut few: Vec<&[u8]> = Vec::new();
    let mut many: HashSet<&[u8]> = HashSet::new();
    for a in attributes {
        let a = a.map_err(|e| fail(format!("in the attributes of <{}>: {e}", el.name)))?;
        if el.attrs.len() >= limits.attributes {
            return Err(fail(format!("more than {} attributes on <{}>", limits.attributes, el.name)));
        }
        let key: &[u8] = a.key.0;
        let duplicate = if many.is_empty() && few.len() < SMALL_ATTRIBUTE_COUNT {
            let d = few.contains(&key);
            few.push(key);
            d
        } else {
            many.extend(few.drain(..));
            !many.insert(key)
        };
        let k = String::from_utf8_lossy(key).into_owned();
        if duplicate {
            return Err(fail(format!("duplicate attribute '{k}' on <{}>", el.name)));
        }
        let v = a.unescape_value().map_err(|e| fail(format!("attribute '{k}' of <{}>: {e}", el.name)))?.into_owned();
        el.attrs.push((k, v));
    }
    Ok(el)
}

/// Iterative (explicit stack), so writing cannot overflow the call stack whatever the depth.
fn write_element(w: &mut Writer<Vec<u8>>, root: &Element) {
    enum Step<'a> {
        Open(&'a Element),
        Close(&'a Element),
    }
    let mut todo = vec![Step::Open(root)];
    while let Some(step) = todo.pop() {
        let el = match step {
            Step::Open(el) => el,
            Step::Close(el) => {
                w.write_event(Event::End(BytesEnd::new(el.name.as_str()))).expect("write to Vec");
                continue;
            }
        };
        let mut start = BytesStart::new(el.name.as_str());
        for (k, v) in &el.attrs {
            start.push_attribute((k.as_str(), v.as_str()));
        }
        if el.children.is_empty() && el.text.is_empty() {
            w.write_event(Event::Empty(start)).expect("write to Vec");
            continue;
        }
        w.write_event(Event::Start(start)).expect("write to Vec");
        if !el.text.is_empty() {
            w.write_event(Event::Text(BytesText::new(&el.text))).expect("write to Vec");
        }
        todo.push(Step::Close(el));
        todo.extend(el.children.iter().rev().map(Step::Open));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_attributes_children_and_escapes() {
        let el = Element::new("a:root")
            .attr("x", "1 < 2 & \"q\"")
            .child(Element::new("b").attr("y", 2))
            .child({
                let mut c = Element::new("c");
                c.text = "hi & bye".into();
                c
            });
        let doc = el.to_document();
        let back = Element::parse(&doc).unwrap();
        assert_eq!(back, el);
        assert_eq!(back.local_name(), "root");
        assert_eq!(back.first("b").unwrap().get("y"), Some("2"));
    }

    #[test]
    fn malformed_documents_are_errors() {
        assert!(Element::parse("<a><b></a>").is_err());
        assert!(Element::parse("").is_err());
        assert!(Element::parse("<a>").is_err());
    }

    fn nested(depth: usize) -> String {
        format!("{}{}", "<a>".repeat(depth), "</a>".repeat(depth))
    }

    /// Fuzzing finding: 1M nested elements (300k in an .ssd annotation) made the recursive drop of
    /// the parsed tree overflow the stack (SIGABRT). The parser refuses such nesting with an error.
    #[test]
    fn deeply_nested_xml_is_rejected_not_stack_overflow() {
        let e = Element::parse(&nested(1_000_000)).unwrap_err();
        assert!(e.message.contains(&format!("nesting deeper than {MAX_DEPTH} levels at line 1")), "{e}");
        assert_eq!(e.position, 3 * MAX_DEPTH as u64, "points at the first tag too deep");

        let n = 300_000;
        let ssd = format!(
            "<ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n \
             xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" version=\"1.0\" name=\"s\">\n\
             <ssd:System name=\"sys\"><ssc:Annotations>\n<ssc:Annotation type=\"x\">{}{}</ssc:Annotation>\
             </ssc:Annotations></ssd:System></ssd:SystemStructureDescription>",
            "<v>".repeat(n),
            "</v>".repeat(n)
        );
        let e = Element::parse(&ssd).unwrap_err();
        assert!(e.message.contains("nesting deeper than") && e.message.contains("at line 4 (element <v>)"), "{e}");
        // An empty element one level too deep counts as well.
        let at_limit = format!("{}<b/>{}", "<a>".repeat(MAX_DEPTH), "</a>".repeat(MAX_DEPTH));
        assert!(Element::parse(&at_limit).unwrap_err().message.contains("nesting deeper"));
    }

    /// The deepest accepted tree is safe for everything that still recurses per level (derived
    /// Clone, PartialEq, Debug) and for the writer, with the default 2 MiB test-thread stack.
    #[test]
    fn nesting_at_the_depth_limit_is_accepted_and_usable() {
        let root = Element::parse(&nested(MAX_DEPTH)).unwrap();
        let copy = root.clone();
        assert!(copy == root);
        assert!(format!("{root:#?}").len() > MAX_DEPTH);
        let back = Element::parse(&root.to_document()).unwrap();
        assert!(back == root);
        let mut depth = 1;
        let mut el = &back;
        while let Some(c) = el.children.first() {
            depth += 1;
            el = c;
        }
        assert_eq!(depth, MAX_DEPTH);
    }

    /// A deep tree built in code (no parser limit applies) drops without recursion.
    #[test]
    fn deep_element_tree_drops_without_stack_overflow() {
        let mut el = Element::new("leaf");
        for _ in 0..1_000_000 {
            el = Element::new("a").attr("k", "v").child(el).child(Element::new("sibling"));
        }
        drop(el);
    }

    /// The writer does not recurse either: a 2000-level tree (which a recursive writer could not
    /// write within this stack) is written and dropped on a thread with a 64 KiB stack.
    #[test]
    fn deep_element_tree_writes_without_recursion() {
        let depth = 2000;
        let text = std::thread::Builder::new()
            .stack_size(64 * 1024)
            .spawn(move || {
                let mut el = Element::new("leaf");
                for _ in 1..depth {
                    el = Element::new("a").child(el);
                }
                el.to_document()
            })
            .unwrap()
            .join()
            .expect("writing and dropping a deep tree on a small stack");
        assert_eq!(text.matches("<a>").count(), depth - 1);
        assert_eq!(text.matches("</a>").count(), depth - 1);
    }

    fn with_attributes(n: usize) -> String {
        let mut doc = String::from("<a");
        for i in 0..n {
            doc.push_str(&format!(" a{i}=\"{i}\""));
        }
        doc.push_str("/>");
        doc
    }

    /// Fuzzing finding: 40k attributes on one element took 10 s and 200k did not finish in 160 s
    /// (quick-xml's duplicate-attribute check compares each key with all before it). The check is
    /// now linear: 200k attributes parse, duplicates still detected, within a generous bound; and
    /// the default parser rejects more than MAX_ATTRIBUTES right away.
    #[test]
    fn many_attributes_parse_in_linear_time() {
        use std::time::{Duration, Instant};
        let n = 200_000;
        let unlimited = Limits { depth: MAX_DEPTH, attributes: usize::MAX };
        let doc = with_attributes(n);
        let t = Instant::now();
        let el = parse_with(&doc, unlimited).unwrap();
        let dt = t.elapsed();
        eprintln!("200k attributes, no attribute limit: {dt:?}");
        assert_eq!(el.attrs.len(), n);
        assert_eq!(el.get("a199999"), Some("199999"));
        assert!(dt < Duration::from_secs(5), "200k attributes took {dt:?}");

        let dup = format!("{} a0=\"again\"/>", doc.trim_end_matches("/>"));
        let t = Instant::now();
        let e = parse_with(&dup, unlimited).unwrap_err();
        let dt = t.elapsed();
        assert!(e.message.contains("duplicate attribute 'a0' on <a>"), "{e}");
        assert!(dt < Duration::from_secs(5), "200k attributes with a duplicate took {dt:?}");

        let t = Instant::now();
        let e = Element::parse(&doc).unwrap_err();
        let dt = t.elapsed();
        eprintln!("200k attributes, default parser (rejected): {dt:?}");
        assert!(e.message.contains(&format!("more than {MAX_ATTRIBUTES} attributes on <a>")), "{e}");
        assert!(dt < Duration::from_secs(5));
        assert_eq!(Element::parse(&with_attributes(MAX_ATTRIBUTES)).unwrap().attrs.len(), MAX_ATTRIBUTES);
    }

    /// Duplicate attributes stay an error, on both sides of the switch to the hash set.
    #[test]
    fn duplicate_attributes_are_rejected() {
        let e = Element::parse(r#"<a x="1" y="2" x="3"/>"#).unwrap_err();
        assert!(e.message.contains("duplicate attribute 'x' on <a> at line 1"), "{e}");
        for n in [1, SMALL_ATTRIBUTE_COUNT - 1, SMALL_ATTRIBUTE_COUNT, SMALL_ATTRIBUTE_COUNT + 1, 100] {
            let ok = with_attributes(n);
            assert_eq!(Element::parse(&ok).unwrap().attrs.len(), n);
            for d in [0, n - 1] {
                let doc = format!("{} a{d}=\"x\"/>", ok.trim_end_matches("/>"));
                let e = Element::parse(&doc).unwrap_err();
                assert!(e.message.contains(&format!("duplicate attribute 'a{d}'")), "n={n}: {e}");
            }
        }
        // Same local name under different prefixes is not a duplicate.
        assert!(Element::parse(r#"<a p:x="1" q:x="2" x="3"/>"#).is_ok());
    }
}
