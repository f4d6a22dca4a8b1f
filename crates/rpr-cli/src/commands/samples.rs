//! Joint samples from CSV: the columns `rpr traj` and `rpr simulate` write, read by name.
//!
//! The first line is the header; each later line one sample. Columns are found by their
//! names (`t`, `q1..qN`, `qd1..qdN`, `qdd1..qddN`, `tau1..tauN` for an N-joint robot);
//! any others (`x`, `y`, `phi`, `e1`, energies, ...) are ignored, in any order. So the output
//! of `rpr traj --format csv` and of `rpr simulate --format csv` can be read as written.
//!
//! The parser is written by hand rather than with the `csv` crate: rpr's files are plain
//! numbers without quoting, and by hand every error gives the file, line, column (the
//! character position of the field), the column's name and the value, while numbers are
//! read by std's exact `f64` parser. Fields may carry spaces around them; a UTF-8
//! byte-order mark, `\r\n` line ends and blank lines are accepted; a quoted field is not.
//! The file is streamed: memory does not grow with the number of samples (lines are cut
//! off at [`MAX_LINE`] bytes).

use std::io::{BufRead, Read};
use std::path::Path;

use crate::error::{CliError, Result};
use rpr_dh::text::{cut, escape, quote};

/// The longest line read, bytes (a longer one is an error, not a memory sink).
pub const MAX_LINE: usize = 1 << 20;

/// Where each quantity's columns are in the rows.
#[derive(Debug, Clone)]
pub struct Columns {
    /// `t`, if present.
    pub t: Option<usize>,
    /// `q1..qN`.
    pub q: Vec<usize>,
    /// `qd1..qdN`, if all present.
    pub qd: Option<Vec<usize>>,
    /// `qdd1..qddN`, if all present.
    pub qdd: Option<Vec<usize>>,
    /// `tau1..tauN`.
    pub tau: Vec<usize>,
}

/// One sample's values.
#[derive(Debug, Clone, Default)]
pub struct Row {
    /// Time (NaN when the file has no `t` column).
    pub t: f64,
    /// Positions.
    pub q: Vec<f64>,
    /// Velocities (empty when the file has none).
    pub qd: Vec<f64>,
    /// Accelerations (empty when the file has none).
    pub qdd: Vec<f64>,
    /// Torques or forces.
    pub tau: Vec<f64>,
}

/// A streaming reader of samples.
pub struct SampleReader {
    file: String,
    input: Box<dyn BufRead>,
    line: usize,
    names: Vec<String>,
    /// The columns found.
    pub columns: Columns,
    buf: Vec<u8>,
    /// Per header column: which quantity and joint it holds, if read.
    slots: Vec<Option<(Slot, usize)>>,
}

/// The quantity of a column.
#[derive(Debug, Clone, Copy)]
enum Slot {
    T,
    Q,
    Qd,
    Qdd,
    Tau,
}

impl SampleReader {
    /// Opens `path` and reads its header for an `n`-joint robot. `need_rates`: qd and qdd
    /// must be present (else only q and tau, and `t`).
    pub fn open(path: &Path, n: usize, need_rates: bool) -> Result<SampleReader> {
        let f = std::fs::File::open(path).map_err(|source| CliError::ReadFile {
            what: "data file",
            path: path.to_path_buf(),
            source,
        })?;
        if f.metadata().is_ok_and(|m| m.is_dir()) {
            return Err(CliError::BadArgument(format!(
                "{}: is a directory; give a CSV file of samples",
                escape(&path.display().to_string())
            )));
        }
        Self::from_reader(
            Box::new(std::io::BufReader::with_capacity(1 << 16, f)),
            &path.display().to_string(),
            n,
            need_rates,
        )
    }

    /// A reader over any input; `file` names it in errors.
    pub fn from_reader(
        input: Box<dyn BufRead>,
        file: &str,
        n: usize,
        need_rates: bool,
    ) -> Result<SampleReader> {
        let mut r = SampleReader {
            file: escape(file),
            input,
            line: 0,
            names: Vec::new(),
            columns: Columns { t: None, q: vec![], qd: None, qdd: None, tau: vec![] },
            buf: Vec::with_capacity(4096),
            slots: Vec::new(),
        };
        let header = r.header_line(n)?;
        let names = r.column_names(&header, n)?;
        r.columns = r.find_columns(&names, n, need_rates)?;
        r.slots = slots(&r.columns, names.len());
        r.names = names;
        Ok(r)
    }

    /// The first line that is not blank, without a byte-order mark.
    fn header_line(&mut self, n: usize) -> Result<String> {
        let header = loop {
            match self.next_line()? {
                None => {
                    return Err(CliError::BadArgument(format!(
                        "{}: the file is empty; expected a header line naming the columns {}",
                        self.file,
                        expected(n)
                    )));
                }
                Some(l) if l.trim().is_empty() => continue,
                Some(l) => break l,
            }
        };
        Ok(header.strip_prefix('\u{feff}').unwrap_or(&header).to_string())
    }

    /// The header's column names, trimmed; a quoted or repeated name is an error.
    fn column_names(&self, header: &str, n: usize) -> Result<Vec<String>> {
        let mut names = Vec::new();
        let mut col = 1;
        for raw in header.split(',') {
            let name = raw.trim();
            if name.starts_with('"') {
                return Err(CliError::BadArgument(format!(
                    "{}:{}:{col}: column name {} is quoted; rpr reads plain CSV headers such as {}",
                    self.file,
                    self.line,
                    quote(name),
                    expected(n)
                )));
            }
            if let Some(k) = names.iter().position(|x: &String| x == name)
                && !name.is_empty()
            {
                return Err(CliError::BadArgument(format!(
                    "{}:{}:{col}: column {} appears twice (also column {}); each column name must be unique",
                    self.file,
                    self.line,
                    quote(name),
                    k + 1
                )));
            }
            names.push(name.to_string());
            col += raw.chars().count() + 1;
        }
        Ok(names)
    }

    /// Where the quantities are among `names`; a missing `q` or `tau` column (or `qd`,
    /// `qdd` with `need_rates`) is an error that lists them all.
    fn find_columns(&self, names: &[String], n: usize, need_rates: bool) -> Result<Columns> {
        let find = |p: &str| -> Vec<Option<usize>> {
            (1..=n).map(|i| names.iter().position(|x| *x == format!("{p}{i}"))).collect()
        };
        let all = |v: Vec<Option<usize>>| v.into_iter().collect::<Option<Vec<usize>>>();
        let missing: Vec<String> = ["q", "qd", "qdd", "tau"]
            .iter()
            .filter(|p| need_rates || **p == "q" || **p == "tau")
            .flat_map(|p| {
                find(p)
                    .into_iter()
                    .enumerate()
                    .filter(|(_, c)| c.is_none())
                    .map(move |(i, _)| format!("{p}{}", i + 1))
            })
            .collect();
        if !missing.is_empty() {
            let hint = if need_rates {
                "; without qd and qdd columns, --filter derives them from q and t"
            } else {
                ""
            };
            return Err(CliError::BadArgument(format!(
                "{}:{}: the header lacks the column{} {} for the {n}-joint robot; it must name {}{hint} (found: {})",
                self.file,
                self.line,
                if missing.len() == 1 { "" } else { "s" },
                cut(&missing.join(", ")),
                expected(n),
                cut(&names.join(","))
            )));
        }
        Ok(Columns {
            t: names.iter().position(|x| x == "t"),
            q: all(find("q")).unwrap_or_default(),
            qd: if need_rates { all(find("qd")) } else { None },
            qdd: if need_rates { all(find("qdd")) } else { None },
            tau: all(find("tau")).unwrap_or_default(),
        })
    }

    /// The file as named in errors.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The line number of the last line read (1-based).
    pub fn line(&self) -> usize {
        self.line
    }

    /// The next line without its end, or None at the end of the input.
    fn next_line(&mut self) -> Result<Option<String>> {
        self.buf.clear();
        let got =
            (&mut self.input).take(MAX_LINE as u64 + 1).read_until(b'\n', &mut self.buf).map_err(|e| {
                CliError::BadArgument(format!("{}: cannot read line {}: {e}", self.file, self.line + 1))
            })?;
        if got == 0 {
            return Ok(None);
        }
        self.line += 1;
        if self.buf.len() > MAX_LINE && self.buf.last() != Some(&b'\n') {
            return Err(CliError::BadArgument(format!(
                "{}:{}: the line is longer than {MAX_LINE} bytes; a sample line holds a few hundred",
                self.file, self.line
            )));
        }
        while matches!(self.buf.last(), Some(b'\n' | b'\r')) {
            self.buf.pop();
        }
        match std::str::from_utf8(&self.buf) {
            Ok(s) => Ok(Some(s.to_string())),
            Err(e) => Err(CliError::BadArgument(format!(
                "{}:{}:{}: the line is not UTF-8 text (byte {} is invalid)",
                self.file,
                self.line,
                e.valid_up_to() + 1,
                e.valid_up_to() + 1
            ))),
        }
    }

    /// Reads the next sample into `row`; false at the end of the file. Every needed value
    /// must be a finite number.
    pub fn next_row(&mut self, row: &mut Row) -> Result<bool> {
        let line = loop {
            match self.next_line()? {
                None => return Ok(false),
                Some(l) if l.trim().is_empty() => continue,
                Some(l) => break l,
            }
        };
        let n = self.columns.q.len();
        let rates = self.columns.qd.is_some();
        row.q.resize(n, f64::NAN);
        row.tau.resize(n, f64::NAN);
        row.qd.resize(if rates { n } else { 0 }, f64::NAN);
        row.qdd.resize(if rates { n } else { 0 }, f64::NAN);
        row.t = f64::NAN;
        let mut count = 0;
        let mut col = 1;
        for raw in line.split(',') {
            let k = count;
            count += 1;
            if let Some(&(what, i)) = self.slots.get(k).and_then(|s| s.as_ref()) {
                let text = raw.trim();
                let v: f64 = text.parse().map_err(|_| {
                    CliError::BadArgument(format!(
                        "{}:{}:{col}: column `{}`: value {} is not a number",
                        self.file,
                        self.line,
                        escape(&self.names[k]),
                        quote(text)
                    ))
                })?;
                if !v.is_finite() {
                    return Err(CliError::BadArgument(format!(
                        "{}:{}:{col}: column `{}`: value {} is not finite; every sample value must be a finite number",
                        self.file,
                        self.line,
                        escape(&self.names[k]),
                        quote(text)
                    )));
                }
                match what {
                    Slot::T => row.t = v,
                    Slot::Q => row.q[i] = v,
                    Slot::Qd => row.qd[i] = v,
                    Slot::Qdd => row.qdd[i] = v,
                    Slot::Tau => row.tau[i] = v,
                }
            }
            col += raw.chars().count() + 1;
        }
        if count != self.names.len() {
            return Err(CliError::BadArgument(format!(
                "{}:{}: the row has {count} fields but the header has {}; every row needs one value per column",
                self.file,
                self.line,
                self.names.len()
            )));
        }
        Ok(true)
    }
}

/// Per header column (of `count`): which quantity and joint it holds, if read.
fn slots(c: &Columns, count: usize) -> Vec<Option<(Slot, usize)>> {
    let mut slots = vec![None; count];
    if let Some(k) = c.t {
        slots[k] = Some((Slot::T, 0));
    }
    for (what, cols) in [
        (Slot::Q, Some(&c.q)),
        (Slot::Qd, c.qd.as_ref()),
        (Slot::Qdd, c.qdd.as_ref()),
        (Slot::Tau, Some(&c.tau)),
    ] {
        for (i, &k) in cols.into_iter().flatten().enumerate() {
            slots[k] = Some((what, i));
        }
    }
    slots
}

/// The columns a robot's data need, for messages: `q1..q3, qd1..qd3, qdd1..qdd3, tau1..tau3`.
fn expected(n: usize) -> String {
    ["q", "qd", "qdd", "tau"].iter().map(|p| format!("{p}1..{p}{n}")).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reader(text: &str, need_rates: bool) -> Result<SampleReader> {
        SampleReader::from_reader(
            Box::new(std::io::Cursor::new(text.as_bytes().to_vec())),
            "d.csv",
            1,
            need_rates,
        )
    }

    #[test]
    fn reads_columns_by_name_in_any_order() {
        let mut r = reader("\u{feff}tau1, x ,qdd1,q1,t,qd1\r\n1.5,9,3,0.25,0.0,2\n\n4,9,6,0.5,0.1,5\n", true)
            .unwrap();
        let mut row = Row::default();
        assert!(r.next_row(&mut row).unwrap());
        assert_eq!((row.q[0], row.qd[0], row.qdd[0], row.tau[0], row.t), (0.25, 2.0, 3.0, 1.5, 0.0));
        assert!(r.next_row(&mut row).unwrap());
        assert_eq!(row.tau[0], 4.0);
        assert!(!r.next_row(&mut row).unwrap());
    }

    #[test]
    fn errors_name_file_line_column_and_value() {
        let e = reader("q1,qd1,qdd1,tau1\n1,2,3,4\n1,2,abc,4\n", true).map(|mut r| {
            let mut row = Row::default();
            r.next_row(&mut row).unwrap();
            r.next_row(&mut row).unwrap_err()
        });
        assert_eq!(e.unwrap().to_string(), "d.csv:3:5: column `qdd1`: value \"abc\" is not a number");
        let mut r = reader("q1,qd1,qdd1,tau1\n1,2,inf,4\n", true).unwrap();
        let e = r.next_row(&mut Row::default()).unwrap_err().to_string();
        assert!(e.starts_with("d.csv:2:5: column `qdd1`: value \"inf\" is not finite"), "{e}");
        let mut r = reader("q1,qd1,qdd1,tau1\n1,2,3\n", true).unwrap();
        let e = r.next_row(&mut Row::default()).unwrap_err().to_string();
        assert!(e.contains("d.csv:2: the row has 3 fields but the header has 4"), "{e}");
        let e = reader("q1,tau1\n", true).err().unwrap().to_string();
        assert!(e.contains("lacks the columns qd1, qdd1") && e.contains("--filter"), "{e}");
        assert!(reader("q1,tau1,t\n", false).is_ok());
        let e = reader("", true).err().unwrap().to_string();
        assert!(e.contains("d.csv: the file is empty"), "{e}");
        let e = reader("q1,q1,qd1,qdd1,tau1\n", true).err().unwrap().to_string();
        assert!(e.contains("d.csv:1:4: column \"q1\" appears twice"), "{e}");
    }
}
