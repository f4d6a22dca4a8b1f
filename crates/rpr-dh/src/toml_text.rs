//! The plumbing of [`crate::toml_reader`]: the pre-parse scan that bounds what reading a
//! file costs, positions as line and column, and the TOML reader's messages in the file's
//! words. Crate-internal; other crates read files through [`crate::toml_reader`].

/// A number in a robot or scenario file: a TOML number, or a string expression for
/// [`crate::parse_angle`] / [`crate::parse_number`]. (Its serde name appears in the TOML
/// reader's messages; [`crate::toml_reader::parse`] turns that into the user's words.)
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(untagged)]
pub enum RawNum {
    /// A TOML integer or float.
    Num(f64),
    /// A string expression such as `"pi/2"`.
    Text(String),
}

/// 1-based (line, column) of a byte offset in `text`; the column counts characters
/// ([`crate::text::starts_char`]).
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text.as_bytes()[..offset];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    let column = before[line_start..].iter().filter(|&&b| crate::text::starts_char(b)).count() + 1;
    (line, column)
}

/// The TOML reader's message in the file's words: each (serde's name, the user's words) pair
/// of `words` is replaced, and the key whose value is at `offset`
/// (`key = value` on that line, or inside an inline table) is named when the message does not.
pub(crate) fn plain_message<'w>(
    text: &str,
    offset: usize,
    message: &str,
    words: impl IntoIterator<Item = (&'w str, &'w str)>,
) -> String {
    let mut m = message.trim().to_string();
    for (from, to) in words {
        m = m.replace(from, to);
    }
    let before = text.get(..offset.min(text.len())).unwrap_or("");
    let line = before.rsplit('\n').next().unwrap_or("");
    let key = line
        .trim_end()
        .strip_suffix('=')
        .map(|k| {
            let k = k.trim_end();
            // The char after the last one that cannot be in a bare key (a byte index on a char boundary).
            let start = k
                .char_indices()
                .rev()
                .find(|&(_, c)| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'))
                .map_or(0, |(p, c)| p + c.len_utf8());
            &k[start..]
        })
        .filter(|k| !k.is_empty());
    match key {
        Some(k) if !m.contains(&format!("`{k}`")) => format!("field `{k}`: {m}"),
        _ => m,
    }
}

/// The most keys and values a robot or scenario file may hold (counted before the TOML
/// document is built: [`crate::toml_reader::parse`]).
pub const MAX_TOML_ITEMS: usize = 1_000_000;

/// What [`scan`] counted in a TOML text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Scan {
    /// Entries of the root-level array of tables asked about.
    pub entries: usize,
    /// The byte offset of entry `entry_limit + 1`, when there are more.
    pub entry_beyond: Option<usize>,
    /// The byte offset of item `item_limit + 1`, when there are more (counting stops there).
    pub item_beyond: Option<usize>,
}

/// Counts, in one pass over a TOML text before it is parsed and allocating nothing, the
/// entries of the root-level array of tables `key` and the items of the whole text. The
/// TOML reader builds the whole document before any of it is deserialised (at 150 to 400
/// bytes per item), so these counts bound what reading a file can cost: a file with a
/// million `[[joint]]` tables is refused in milliseconds, not after gigabytes.
///
/// **Entries.** Both forms of the array are counted: `[[key]]` headers (the key bare or
/// quoted, spaces allowed: `[[ "key" ]]`), and the inline tables of a root-level
/// `key = [{...}, {...}]`. Strings (basic, literal, multi-line), comments and nested arrays
/// and inline tables are lexed as TOML does, so that text inside them is never counted: the
/// count never exceeds the document's own, and a valid file with at most `entry_limit`
/// entries is never refused. (A key written with escapes, such as `"\u006Aoint"`, is not
/// recognised; those entries are left to the check after parsing.)
///
/// **Items.** A key/value pair (an `=`), an array element or inline-table entry after the
/// first (a `,`), or a table header, outside strings and comments. [`MAX_TOML_ITEMS`] items
/// are a few hundred MB at most while read; a 64-joint robot has a few thousand, a scenario
/// about five per waypoint. Counting stops at item `item_limit + 1`, and so does the scan.
///
/// (Examples: the unit test `scan_examples`.)
pub fn scan(text: &str, key: &str, entry_limit: usize, item_limit: usize) -> Scan {
    let mut s = Scanner {
        text,
        b: text.as_bytes(),
        key,
        entry_limit,
        item_limit,
        items: 0,
        out: Scan { entries: 0, entry_beyond: None, item_beyond: None },
        depth: 0,
        inline_key: false,
        in_table: false,
        line_start: true,
    };
    let mut i = 0;
    while i < s.b.len() {
        match s.step(i) {
            Some(next) => i = next,
            None => break,
        }
    }
    s.out
}

/// The state of [`scan`]: its counts so far and where the lexer stands.
struct Scanner<'t> {
    text: &'t str,
    b: &'t [u8],
    key: &'t str,
    entry_limit: usize,
    item_limit: usize,
    items: usize,
    out: Scan,
    /// Bracket depth inside a value (arrays and inline tables).
    depth: usize,
    /// Whether the value being read is the root-level `key = [...]`.
    inline_key: bool,
    /// Whether a table header has been seen (after one, `key = ...` is not at the root).
    in_table: bool,
    /// At the start of a line, before anything but whitespace.
    line_start: bool,
}

impl Scanner<'_> {
    /// Counts an item at `at`; true once the count is past the cap.
    fn item(&mut self, at: usize) -> bool {
        self.items += 1;
        if self.items == self.item_limit.saturating_add(1) {
            self.out.item_beyond = Some(at);
        }
        self.out.item_beyond.is_some()
    }

    /// Counts an entry of the array of tables at `at`.
    fn entry(&mut self, at: usize) {
        self.out.entries += 1;
        if self.out.entries == self.entry_limit.saturating_add(1) {
            self.out.entry_beyond = Some(at);
        }
    }

    /// Reads from byte `i`: the index to go on from, or `None` when the item cap stops the scan.
    fn step(&mut self, i: usize) -> Option<usize> {
        let (b, c) = (self.b, self.b[i]);
        match c {
            b'\n' => {
                self.line_start = true;
                return Some(i + 1);
            }
            b' ' | b'\t' | b'\r' => return Some(i + 1),
            b'#' => return Some(skip_line(b, i)),
            b'"' | b'\'' => return Some(self.quoted(i)),
            b'[' if self.line_start && self.depth == 0 => return self.header(i),
            // Counted once, in the guard; past the cap the scan stops.
            b'=' | b',' if self.item(i) => return None,
            b'=' | b',' => {}
            b'[' | b'{' => {
                if c == b'{' && self.inline_key && self.depth == 1 {
                    self.entry(i);
                }
                self.depth += 1;
            }
            b']' | b'}' => {
                self.depth = self.depth.saturating_sub(1);
                if self.depth == 0 {
                    self.inline_key = false;
                }
            }
            _ if self.line_start && self.depth == 0 && !self.in_table => return Some(self.bare_key(i)),
            _ => {}
        }
        self.line_start = false;
        Some(i + 1)
    }

    /// A string at `i` (a quoted key at the start of a root-level key/value line, or a
    /// value): the index after it.
    fn quoted(&mut self, i: usize) -> usize {
        let end = skip_string(self.b, i);
        if self.line_start && self.depth == 0 && !self.in_table {
            self.inline_key = is_key(&self.text[i..end], self.key) && next_is_eq(self.b, end);
        }
        self.line_start = false;
        end
    }

    /// A table header at `i`, `[name]` or `[[name]]`: the index of its line's end (only a
    /// comment may follow a header), or `None` past the item cap.
    fn header(&mut self, i: usize) -> Option<usize> {
        if self.item(i) {
            return None;
        }
        let double = self.b.get(i + 1) == Some(&b'[');
        let start = i + if double { 2 } else { 1 };
        let end = header_end(self.b, start);
        if double && one_segment_is(&self.text[start..end], self.key) {
            self.entry(i);
        }
        self.in_table = true;
        self.inline_key = false;
        self.line_start = false;
        Some(skip_line(self.b, end))
    }

    /// A bare key at the start of a root-level line at `i`: the index after it.
    fn bare_key(&mut self, i: usize) -> usize {
        let end = self.b[i..]
            .iter()
            .position(|&x| !(x.is_ascii_alphanumeric() || x == b'_' || x == b'-'))
            .map_or(self.b.len(), |p| i + p);
        self.inline_key = end > i && &self.text[i..end] == self.key && next_is_eq(self.b, end);
        self.line_start = false;
        end.max(i + 1)
    }
}

/// The message for a text with more than [`MAX_TOML_ITEMS`] items (the readers report it
/// as a syntax error at the position [`scan`] gives).
pub fn too_many_items_message() -> String {
    format!(
        "the file has more than {MAX_TOML_ITEMS} keys and values, the most rpr reads from a robot or scenario file (a cap on the memory of reading it)"
    )
}

/// The index of the newline ending the line at `i` (or the text's end).
fn skip_line(b: &[u8], i: usize) -> usize {
    b[i..].iter().position(|&x| x == b'\n').map_or(b.len(), |p| i + p)
}

/// The end (exclusive) of the string starting at `i` (`"`, `'`, `"""` or `'''`).
fn skip_string(b: &[u8], i: usize) -> usize {
    let q = b[i];
    let n = b.len();
    let multi = i + 2 < n && b[i + 1] == q && b[i + 2] == q;
    if multi {
        let mut j = i + 3;
        while j < n {
            if q == b'"' && b[j] == b'\\' {
                j += 2;
                continue;
            }
            if b[j] == q && j + 2 < n && b[j + 1] == q && b[j + 2] == q {
                // Up to two more quotes belong to the content: `"""a""""` is `a"`.
                let mut end = j + 3;
                let mut extra = 0;
                while extra < 2 && end < n && b[end] == q {
                    end += 1;
                    extra += 1;
                }
                return end;
            }
            j += 1;
        }
        return n;
    }
    if i + 1 < n && b[i + 1] == q {
        // The empty string "" or ''.
        return i + 2;
    }
    let mut j = i + 1;
    while j < n {
        match b[j] {
            b'\\' if q == b'"' => j += 2,
            b'\n' => return j,
            x if x == q => return j + 1,
            _ => j += 1,
        }
    }
    n
}

/// The end of a header's key (the index of its first unquoted `]`), from `start`.
fn header_end(b: &[u8], start: usize) -> usize {
    let mut j = start;
    while j < b.len() {
        match b[j] {
            b'"' | b'\'' => j = skip_string(b, j),
            b']' | b'\n' => return j,
            _ => j += 1,
        }
    }
    b.len()
}

/// Whether `header` (a header's key, between the brackets) is the one key `key`.
fn one_segment_is(header: &str, key: &str) -> bool {
    let h = header.trim_matches([' ', '\t']);
    is_key(h, key) && !h.is_empty()
}

/// Whether `k` is `key`, bare or in quotes (no escapes).
fn is_key(k: &str, key: &str) -> bool {
    k == key
        || (k.len() == key.len() + 2 && (k.starts_with('"') || k.starts_with('\'')) && {
            let q = &k[..1];
            k.ends_with(q) && &k[1..k.len() - 1] == key
        })
}

/// Whether, after spaces, `=` follows at `i` (a key/value line).
fn next_is_eq(b: &[u8], i: usize) -> bool {
    b[i.min(b.len())..].iter().find(|&&x| x != b' ' && x != b'\t') == Some(&b'=')
}

#[cfg(test)]
mod tests {
    use super::scan;

    #[test]
    fn scan_examples() {
        let text = "[[joint]]\nkind = \"r\" # [[joint]]\nname = \'\'\'\n[[joint]]\n\'\'\'\n[[ \"joint\" ]]\n";
        assert_eq!(scan(text, "joint", 2, 100).entries, 2);
        assert_eq!(scan(text, "joint", 1, 100).entry_beyond, Some(text.rfind("[[").unwrap()));
        assert_eq!(scan("joint = [{a = [{}]}, {b = 1}]", "joint", 1, 100).entry_beyond, Some(21));
        // Items: a =, two commas, b =, the header [t].
        let text = "a = [1, 2, 3] # , , ,\nb = \"x, y = z\"\n[t]\n";
        assert_eq!(scan(text, "joint", 64, 5).item_beyond, None);
        assert_eq!(scan(text, "joint", 64, 4).item_beyond, Some(text.find("[t]").unwrap()));
    }

    fn items_beyond(text: &str, limit: usize) -> Option<usize> {
        scan(text, "joint", usize::MAX, limit).item_beyond
    }

    #[test]
    fn items_are_counted_outside_strings_and_comments() {
        let text = "[[joint]]\nkind = \"a = [1, 2]\" # x = 1, 2\nv = \'\'\'\n=,=\n\'\'\' \nw = [1, [2, 3], {a = 1, b = 2}]\n";
        // The header, kind =, v =, and w's =, four commas and two = inside.
        let n = (0..20).find(|&l| items_beyond(text, l).is_none()).unwrap();
        assert_eq!(n, 10);
        assert_eq!(items_beyond(&"x = 1\n".repeat(10), 9), Some(56));
    }

    fn count(text: &str) -> usize {
        let all = scan(text, "joint", 100, usize::MAX);
        let n = all.entries;
        assert_eq!(all.entry_beyond, None);
        for limit in 0..n {
            assert!(scan(text, "joint", limit, usize::MAX).entry_beyond.is_some());
        }
        assert_eq!(scan(text, "joint", n, usize::MAX).entry_beyond, None);
        n
    }

    #[test]
    fn the_joint_scan_counts_what_toml_counts() {
        let cases = [
            ("[[joint]]\n[[joint]]\n", 2),
            ("  [[ joint ]] # c\n[[\"joint\"]]\n[['joint']]\n", 3),
            ("[[joint.link]]\n[[joints]]\n[joint]\n[[jo]]\n", 0),
            ("name = \"\"\"\n[[joint]]\n\"\"\"\n[[joint]]\n", 1),
            ("name = \"\"\"a\"\"\"\"\n[[joint]]\n", 1),
            ("name = \"x\\\"[[joint]]\"\n[[joint]]\n", 1),
            ("name = '''\n[[joint]]\n'''''\n", 0),
            ("# [[joint]]\n", 0),
            ("joint = [ {kind = \"r\", limits = {lower = 0}}, { kind = \"p\" },\n  {kind = \"r\"} ]\n", 3),
            ("joint = [\n  {a = [1, {b = 2}]},\n  {},\n]\n", 2),
            ("\"joint\" = [{}, {}]\n", 2),
            ("[tool]\njoint = [{}, {}]\n", 0),
            ("x = [\n[1],\n[2]]\n[[joint]]\n", 1),
            ("name = \"{\"\njoint = [{}]\n", 1),
            ("jointx = [{}]\njoint_ = [{}]\n", 0),
        ];
        for (text, want) in cases {
            assert_eq!(count(text), want, "{text:?}");
            // The TOML reader agrees (for the documents it accepts).
            if let Ok(t) = toml::from_str::<toml::Table>(text) {
                let got = t.get("joint").and_then(|v| v.as_array()).map_or(0, Vec::len);
                assert_eq!(got, want, "toml: {text:?}");
            }
        }
    }
}
