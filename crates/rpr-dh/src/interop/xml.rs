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
    /// 1-based column of the element's start tag.
    pub column: usize,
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

/// The most levels of nested elements read (a URDF has about five); deeper documents are
/// refused rather than risking the stack.
pub(crate) const MAX_DEPTH: usize = 256;

/// Line and column of byte offsets, found by scanning forward from the last offset asked
/// about, so that locating every element of a document costs one pass over it.
struct Lines<'t> {
    text: &'t [u8],
    offset: usize,
    line: usize,
    line_start: usize,
}

impl<'t> Lines<'t> {
    fn new(text: &'t str) -> Lines<'t> {
        Lines { text: text.as_bytes(), offset: 0, line: 1, line_start: 0 }
    }

    /// 1-based (line, column) of `offset` (bytes; clamped to the text).
    fn at(&mut self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        if offset < self.offset {
            (self.offset, self.line, self.line_start) = (0, 1, 0);
        }
        for (k, &b) in self.text[self.offset..offset].iter().enumerate() {
            if b == b'\n' {
                self.line += 1;
                self.line_start = self.offset + k + 1;
            }
        }
        self.offset = offset;
        (self.line, offset - self.line_start + 1)
    }
}

fn element(
    reader: &Reader<&[u8]>,
    lines: &mut Lines<'_>,
    e: &BytesStart<'_>,
    at: usize,
) -> Result<Element, SyntaxError> {
    let (line, column) = lines.at(at);
    let err = |message: String| SyntaxError { line, column, message };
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
    Ok(Element { name, attrs, children: Vec::new(), line, column })
}

/// Parses `text` into its root element (comments, text and processing instructions are dropped).
pub(crate) fn parse(text: &str) -> Result<Element, SyntaxError> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    let mut lines = Lines::new(text);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let at = reader.buffer_position() as usize;
        let ev = reader.read_event().map_err(|e| {
            let (line, column) = lines.at(reader.error_position() as usize);
            SyntaxError { line, column, message: e.to_string() }
        })?;
        // Skip leading whitespace so the line is the tag's own.
        let at = at + text[at.min(text.len())..].len() - text[at.min(text.len())..].trim_start().len();
        match ev {
            Event::Start(e) => {
                let el = element(&reader, &mut lines, &e, at)?;
                if stack.len() >= MAX_DEPTH {
                    return Err(SyntaxError {
                        line: el.line,
                        column: el.column,
                        message: format!(
                            "<{}> is nested more than {MAX_DEPTH} elements deep; rpr reads documents up to that depth",
                            el.name
                        ),
                    });
                }
                stack.push(el);
            }
            Event::Empty(e) => {
                let el = element(&reader, &mut lines, &e, at)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => return Err(second_root(&mut lines, at)),
                }
            }
            Event::End(_) => {
                // quick-xml checks that end names match their start tags.
                if let Some(el) = stack.pop() {
                    match stack.last_mut() {
                        Some(parent) => parent.children.push(el),
                        None if root.is_none() => root = Some(el),
                        None => return Err(second_root(&mut lines, at)),
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        let (line, column) = lines.at(text.len());
        return Err(SyntaxError {
            line,
            column,
            message: format!("element <{}> is never closed", open.name),
        });
    }
    root.ok_or_else(|| {
        let (line, column) = lines.at(text.len());
        SyntaxError { line, column, message: "the document has no element".to_string() }
    })
}

fn second_root(lines: &mut Lines<'_>, at: usize) -> SyntaxError {
    let (line, column) = lines.at(at);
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

    #[test]
    fn columns_and_lines_are_found_in_one_pass_and_depth_is_bounded() {
        let root = parse("<robot>\n  <link name=\"a\"/>\n\n     <joint name=\"j\"/></robot>").unwrap();
        let (l, j) = (&root.children[0], &root.children[1]);
        assert_eq!((l.line, l.column), (2, 3));
        assert_eq!((j.line, j.column), (4, 6));
        let mut lines = Lines::new("ab\ncd\ne");
        assert_eq!(lines.at(4), (2, 2));
        assert_eq!(lines.at(1), (1, 2));
        assert_eq!(lines.at(99), (3, 2));
        let deep = format!("{}{}", "<a>".repeat(MAX_DEPTH + 1), "</a>".repeat(MAX_DEPTH + 1));
        let e = parse(&deep).unwrap_err();
        assert!(e.message.contains("nested more than 256"), "{e:?}");
        let ok = format!("{}{}", "<a>".repeat(MAX_DEPTH), "</a>".repeat(MAX_DEPTH));
        assert!(parse(&ok).is_ok());
    }
}
