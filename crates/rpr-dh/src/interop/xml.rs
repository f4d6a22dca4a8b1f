//! A small element tree read with quick-xml, for the URDF import.

use quick_xml::Reader;
use quick_xml::XmlVersion;
use quick_xml::events::{BytesStart, Event};

/// One XML element: name, attributes, child elements and the line it starts on.
#[derive(Debug, Clone)]
pub(crate) struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// 1-based line of the element's start tag.
    pub line: usize,
}

impl Element {
    /// The value of attribute `name`.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }

    /// The first child element called `name`.
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Every child element called `name`.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Where an XML syntax error is: 1-based line and column, and the reader's message.
#[derive(Debug)]
pub(crate) struct SyntaxError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text.as_bytes()[..offset];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let col = offset - before.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1) + 1;
    (line, col)
}

fn element(
    reader: &Reader<&[u8]>,
    text: &str,
    e: &BytesStart<'_>,
    at: usize,
) -> Result<Element, SyntaxError> {
    let err = |message: String| {
        let (line, column) = line_col(text, at);
        SyntaxError { line, column, message }
    };
    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|x| err(x.to_string()))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .decoded_and_normalized_value(XmlVersion::Implicit1_0, reader.decoder())
            .map_err(|x| err(x.to_string()))?
            .into_owned();
        attrs.push((key, value));
    }
    Ok(Element { name, attrs, children: Vec::new(), line: line_col(text, at).0 })
}

/// Parses `text` into its root element (comments, text and processing instructions are dropped).
pub(crate) fn parse(text: &str) -> Result<Element, SyntaxError> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let at = reader.buffer_position() as usize;
        let ev = reader.read_event().map_err(|e| {
            let (line, column) = line_col(text, reader.error_position() as usize);
            SyntaxError { line, column, message: e.to_string() }
        })?;
        // Skip leading whitespace so the line is the tag's own.
        let at = at + text[at.min(text.len())..].len() - text[at.min(text.len())..].trim_start().len();
        match ev {
            Event::Start(e) => stack.push(element(&reader, text, &e, at)?),
            Event::Empty(e) => {
                let el = element(&reader, text, &e, at)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => return Err(second_root(text, at)),
                }
            }
            Event::End(_) => {
                // quick-xml checks that end names match their start tags.
                if let Some(el) = stack.pop() {
                    match stack.last_mut() {
                        Some(parent) => parent.children.push(el),
                        None if root.is_none() => root = Some(el),
                        None => return Err(second_root(text, at)),
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        let (line, column) = line_col(text, text.len());
        return Err(SyntaxError {
            line,
            column,
            message: format!("element <{}> is never closed", open.name),
        });
    }
    root.ok_or_else(|| {
        let (line, column) = line_col(text, text.len());
        SyntaxError { line, column, message: "the document has no element".to_string() }
    })
}

fn second_root(text: &str, at: usize) -> SyntaxError {
    let (line, column) = line_col(text, at);
    SyntaxError { line, column, message: "a second root element; an XML document has one".to_string() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_tree_with_lines() {
        let root = parse("<?xml version=\"1.0\"?>\n<robot name=\"r &amp; s\">\n  <link name=\"a\"/>\n  <joint name=\"j\"><axis xyz=\"0 0 1\"/></joint>\n</robot>\n").unwrap();
        assert_eq!(root.name, "robot");
        assert_eq!(root.attr("name"), Some("r & s"));
        assert_eq!(root.children.len(), 2);
        assert_eq!(root.child("link").unwrap().line, 3);
        assert_eq!(root.child("joint").unwrap().child("axis").unwrap().attr("xyz"), Some("0 0 1"));
    }

    #[test]
    fn syntax_errors_have_a_line() {
        let e = parse("<robot>\n<link>\n</robot>").unwrap_err();
        assert_eq!(e.line, 3, "{e:?}");
        assert!(parse("").is_err());
        assert!(parse("<a/><b/>").is_err());
    }
}
