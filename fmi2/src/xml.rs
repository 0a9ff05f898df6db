//! A tiny element tree over quick-xml, used by the modelDescription reader and writer (and by the
//! master for SSP files). Reading keeps every element and attribute, so the data-model mapping can be
//! tolerant of vendor annotations and attributes it does not use.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::{Reader, Writer};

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
        Element { name: name.into(), ..Default::default() }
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

    /// Parse a document and return its root element.
    pub fn parse(text: &str) -> Result<Element, XmlError> {
        let mut reader = Reader::from_str(text);
        let mut stack: Vec<Element> = Vec::new();
        let mut root: Option<Element> = None;
        let err = |r: &Reader<&[u8]>, m: String| XmlError { position: r.buffer_position(), message: m };
        loop {
            let ev = reader.read_event().map_err(|e| err(&reader, e.to_string()))?;
            match ev {
                Event::Start(s) => stack.push(start_to_element(&reader, &s)?),
                Event::Empty(s) => {
                    let el = start_to_element(&reader, &s)?;
                    close(&mut stack, &mut root, el).map_err(|m| err(&reader, m))?;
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

/// A finished element goes to its parent, or becomes the root (only once).
fn close(stack: &mut [Element], root: &mut Option<Element>, el: Element) -> Result<(), String> {
    match stack.last_mut() {
        Some(p) => p.children.push(el),
        None if root.is_some() => return Err("more than one root element".into()),
        None => *root = Some(el),
    }
    Ok(())
}

fn start_to_element(reader: &Reader<&[u8]>, s: &BytesStart) -> Result<Element, XmlError> {
    let name = String::from_utf8_lossy(s.name().as_ref()).into_owned();
    let mut el = Element::new(name);
    for a in s.attributes() {
        let a = a.map_err(|e| XmlError { position: reader.buffer_position(), message: e.to_string() })?;
        let k = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let v = a
            .unescape_value()
            .map_err(|e| XmlError { position: reader.buffer_position(), message: e.to_string() })?
            .into_owned();
        el.attrs.push((k, v));
    }
    Ok(el)
}

fn write_element(w: &mut Writer<Vec<u8>>, el: &Element) {
    let mut start = BytesStart::new(el.name.as_str());
    for (k, v) in &el.attrs {
        start.push_attribute((k.as_str(), v.as_str()));
    }
    if el.children.is_empty() && el.text.is_empty() {
        w.write_event(Event::Empty(start)).expect("write to Vec");
        return;
    }
    w.write_event(Event::Start(start)).expect("write to Vec");
    if !el.text.is_empty() {
        w.write_event(Event::Text(BytesText::new(&el.text))).expect("write to Vec");
    }
    for c in &el.children {
        write_element(w, c);
    }
    w.write_event(Event::End(BytesEnd::new(el.name.as_str()))).expect("write to Vec");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_attributes_children_and_escapes() {
        let el = Element::new("a:root")
            .attr("x", "1 < 2 & \"q\"")
            .child(Element::new("b").attr("y", 2))
            .child(Element { text: "hi & bye".into(), ..Element::new("c") });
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
}
