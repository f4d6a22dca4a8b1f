//! `rpr report [SCENARIO...] [--out DIR]`: the ME-452 case study.
//!
//! With no scenario it runs the report's three motions (fk-sweep, ik-circle,
//! pick-place; built into the binary) on the robot and writes, into DIR
//! (default `rpr-report/`):
//!
//! - every figure of the seed report, corrected, as SVG (`fig01-...svg` to `fig26-...svg`),
//!   plus the workspace and an energy plot of a simulation when the libraries provide them;
//! - an animation of the arm along each motion (`anim-*.svg`, SMIL: plays in a browser);
//! - `index.html` (every table, then every figure numbered in page order with each animation
//!   after the figure of its path; see `html`) and `summary.md` (the key numbers and where
//!   the ME-452 report's printed values are wrong, by how much);
//! - `.rpr-manifest`, the files rpr wrote with a hash of each, and `.rpr-lock`, the lock
//!   of the directory (see [`dir`]): a re-run replaces those files and removes the ones it
//!   no longer writes, only while their content is still what rpr wrote, and never touches
//!   any other file in DIR.
//!
//! DIR must be new, empty, or hold only rpr's files: a directory with other files is
//! refused (exit 2, naming one of them) unless `--force` is given (`dir::check_with`), so
//! `rpr report --out ~` cannot litter a home directory. A run interrupted at any point
//! (SIGKILL, a full disk) leaves a directory the next run accepts and tidies; a concurrent
//! run waits for the directory's lock. Figure file names are unique within a run, even when
//! two scenarios have the same file stem (`unique_names`, `unique_files`).
//!
//! Every file is written atomically (temporary file, then rename; `crate::atomic`).

pub(crate) mod data;
pub mod dir;
pub(crate) mod equations;
pub mod errata;
pub(crate) mod figures;
pub(crate) mod html;
pub mod motions;
pub(crate) mod page;
pub(crate) mod retime;
pub(crate) mod typeset;

use std::path::Path;

use crate::Ctx;
use crate::cli::ReportArgs;
use crate::error::{CliError, Result};
use data::MotionData;
use figures::Figure;

pub use dir::{LOCK, MANIFEST};

/// Everything the report computed, for the pages.
#[derive(Debug, Default)]
pub(crate) struct Report {
    /// The figures (and animations), in page order.
    pub figures: Vec<Figure>,
    /// The motions.
    pub motions: Vec<MotionData>,
    /// The summary (Markdown).
    pub summary_md: String,
    /// The page (HTML).
    pub index_html: String,
    /// The warnings of the robot files the scenarios named (`rpr: warning: ...` lines).
    pub warnings: String,
}

struct Progress(Option<indicatif::ProgressBar>);

impl Progress {
    fn new(show: bool, len: u64) -> Progress {
        if !show {
            return Progress(None);
        }
        let pb = indicatif::ProgressBar::new(len);
        pb.set_style(
            indicatif::ProgressStyle::with_template("{spinner} rpr report [{bar:30}] {pos}/{len} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        Progress(Some(pb))
    }

    fn step(&self, msg: &str) {
        if let Some(pb) = &self.0 {
            pb.set_message(msg.to_string());
            pb.inc(1);
        }
    }

    fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match &self.0 {
            Some(pb) => pb.suspend(f),
            None => f(),
        }
    }

    fn done(&self) {
        if let Some(pb) = &self.0 {
            pb.finish_and_clear();
        }
    }
}

/// Builds the whole report in memory (no file is written).
pub(crate) fn build(ctx: &Ctx<'_>, args: &ReportArgs, progress: &dyn Fn(&str)) -> Result<Report> {
    let default_run = args.scenarios.is_empty();
    let mut loaded = Vec::new();
    let mut warnings = Vec::new();
    if default_run {
        for (name, text) in motions::BUILTIN {
            let file = format!("configs/scenarios/{name}.toml (built in)");
            let mut l = motions::load_str(text, &file, Path::new(""), &ctx.robot, true)?;
            l.name = name.to_string();
            loaded.push(l);
        }
    } else {
        for p in &args.scenarios {
            loaded.push(motions::load_file(p, &ctx.robot, ctx.robot_given, &mut warnings)?);
        }
        let mut names: Vec<String> = loaded.iter().map(|l| l.name.clone()).collect();
        unique_names(&mut names);
        for (l, n) in loaded.iter_mut().zip(names) {
            l.name = n;
        }
    }
    let mut data = Vec::new();
    for (k, l) in loaded.iter().enumerate() {
        progress(&format!("sampling {}", l.name));
        let file = match args.scenarios.get(k) {
            Some(p) => p.display().to_string(),
            None => format!("configs/scenarios/{}.toml (built in)", l.name),
        };
        data.push(motions::collect(l).map_err(|e| e.in_file(&file))?);
    }
    let robot = &ctx.robot;
    let mut figs = Vec::new();
    if default_run {
        progress("arm figures");
        figs.extend(page::default_figures(robot, &data)?);
    } else {
        for (l, d) in loaded.iter().zip(&data) {
            progress(&format!("figures of {}", l.name));
            figs.extend(page::scenario_figures(&l.robot, d)?);
        }
    }
    progress("summary");
    let pick = data.iter().find(|d| d.name == "pick-place");
    let errata = if default_run || ctx.robot_given { errata::errata(robot, pick)? } else { Vec::new() };
    let mut blocks = page::summary_blocks(robot, &loaded, &data, &errata)?;
    // The time-optimal motion along the pick-and-place path (TOPP-RA).
    if let Some(l) = loaded.iter().find(|l| l.name == "pick-place") {
        let (f, b) = retime::section(l)?;
        figs.extend(f);
        retime::insert(&mut blocks, b);
    }
    // The closed-form equations of motion (rpr derive), just before the errata.
    if let Some(eq) = equations::blocks(robot)? {
        let errs = |b: &page::Block| matches!(b, page::Block::Heading(2, t) if t.starts_with("Where the ME-452 report errs"));
        let at = blocks.iter().position(errs).unwrap_or(blocks.len());
        blocks.splice(at..at, eq);
    }
    unique_files(&mut figs);
    page::number_figures(&mut figs);
    let summary_md = page::blocks_md(&blocks);
    let index_html = html::index_html(robot, &figs, &blocks);
    Ok(Report {
        figures: figs,
        motions: data,
        summary_md,
        index_html,
        warnings: String::from_utf8_lossy(&warnings).into_owned(),
    })
}

/// Makes the scenarios' short names (file stems) unique, keeping their order: a name
/// already taken by an earlier scenario gets `-2`, `-3`, ... (the first suffix no scenario
/// has), so two `pick-place.toml` from different directories each get their own figures
/// and section.
pub(crate) fn unique_names(names: &mut [String]) {
    let mut taken: std::collections::BTreeSet<String> = std::collections::BTreeSet::new();
    let all: std::collections::BTreeSet<String> = names.iter().cloned().collect();
    for n in names.iter_mut() {
        if taken.contains(n.as_str()) {
            let base = n.clone();
            *n = (2..)
                .map(|k| format!("{base}-{k}"))
                .find(|c| !taken.contains(c) && !all.contains(c))
                .unwrap_or(base);
        }
        taken.insert(n.clone());
    }
}

/// The longest figure file name stem kept (bytes; file systems allow 255 for the whole name).
const MAX_STEM: usize = 200;

/// A figure file name made safe and plain: characters other than letters, digits and
/// `-_.+` (path separators, spaces, control characters from joint or scenario names) become
/// `_`, a leading `.` becomes `_`, and the stem is cut to `MAX_STEM` (200) bytes.
pub(crate) fn safe_file_name(file: &str) -> String {
    let (stem, ext) = match file.rfind('.') {
        Some(i) if i > 0 => file.split_at(i),
        _ => (file, ""),
    };
    let mut s: String =
        stem.chars().map(|c| if c.is_alphanumeric() || "-_.+".contains(c) { c } else { '_' }).collect();
    if s.starts_with('.') || s.is_empty() {
        s.replace_range(0..s.chars().next().map_or(0, char::len_utf8), "_");
    }
    if s.len() > MAX_STEM {
        let mut cut = MAX_STEM;
        while !s.is_char_boundary(cut) {
            cut -= 1;
        }
        s.truncate(cut);
    }
    let ext: String = ext.chars().filter(|c| c.is_ascii_alphanumeric() || *c == '.').collect();
    s + &ext
}

/// Makes every figure's file name safe ([`safe_file_name`]) and unique (a clash gets `-2`,
/// `-3`, ... before the extension), and never `summary.md` or `index.html`, so no figure
/// overwrites another's file.
pub(crate) fn unique_files(figs: &mut [Figure]) {
    let mut taken: std::collections::BTreeSet<String> =
        ["summary.md", "index.html"].iter().map(|s| s.to_string()).collect();
    for f in figs.iter_mut() {
        let safe = safe_file_name(&f.file);
        let (stem, ext) = safe.rfind('.').map_or((safe.as_str(), ""), |i| safe.split_at(i));
        let name = std::iter::once(safe.clone())
            .chain((2..).map(|k| format!("{stem}-{k}{ext}")))
            .find(|c| !taken.contains(c))
            .unwrap_or(safe.clone());
        taken.insert(name.clone());
        f.file = name;
    }
}

/// Writes the report's files into `dir` under its lock (see [`dir`]): the figures, then
/// `summary.md` and `index.html`; files of an earlier run that this run does not write are
/// removed (while their content is still what rpr wrote); other files are left alone.
/// Without `force`, a directory holding foreign files is refused (exit 2). `on_wait` is
/// called if another run is writing the directory (this one then waits for it).
pub(crate) fn write(
    dir: &Path,
    report: &Report,
    force: bool,
    on_wait: &mut dyn FnMut(),
) -> Result<Vec<String>> {
    let mut files: Vec<(String, &[u8])> =
        report.figures.iter().map(|f| (f.file.clone(), f.svg.as_bytes())).collect();
    files.push(("summary.md".into(), report.summary_md.as_bytes()));
    files.push(("index.html".into(), report.index_html.as_bytes()));
    dir::write_files(dir, &files, force, on_wait)?;
    Ok(files.into_iter().map(|(n, _)| n).collect())
}

/// Runs `rpr report`.
pub(crate) fn run(ctx: &mut Ctx<'_>, args: &ReportArgs) -> Result<()> {
    let waiting = |dir: &Path| {
        format!("rpr report: {} is in use by another rpr report; waiting for it to finish\n", dir.display())
    };
    if !args.force {
        let note = waiting(&args.out);
        dir::check_with(&args.out, &mut || {
            let _ = ctx.err.write_all(note.as_bytes());
        })?;
    }
    // Sampling and figures of each motion (the default run draws its figures in one step),
    // the summary and the writing.
    let n = args.scenarios.len() as u64;
    let steps = if n == 0 { 3 + 3 } else { 2 * n + 2 };
    let bar = Progress::new(ctx.err_is_terminal, steps);
    let report = build(ctx, args, &|m| bar.step(m))?;
    ctx.err.write_all(report.warnings.as_bytes()).map_err(CliError::output)?;
    bar.step("writing");
    let note = waiting(&args.out);
    let written = write(&args.out, &report, args.force, &mut || {
        bar.suspend(|| ctx.err.write_all(note.as_bytes()).ok());
    })?;
    bar.done();
    let mut msg = format!(
        "rpr report: wrote {} files to {} (open {})\n",
        written.len(),
        args.out.display(),
        args.out.join("index.html").display()
    );
    for d in &report.motions {
        msg.push_str(&format!("  {}: {} samples, t = {} .. {} s\n", d.name, d.len(), d.span().0, d.span().1));
    }
    ctx.err.write_all(msg.as_bytes()).map_err(CliError::output)
}

#[cfg(test)]
mod out_dir_tests {
    #[test]
    fn a_foreign_file_is_refused_naming_it_and_force() {
        let dir = tempfile::tempdir().unwrap();
        super::dir::check_with(dir.path(), &mut || {}).unwrap(); // empty: fine
        std::fs::write(dir.path().join("thesis.tex"), "mine").unwrap();
        let e = super::dir::check_with(dir.path(), &mut || {}).unwrap_err();
        assert!(e.to_string().contains("thesis.tex") && e.to_string().contains("--force"), "{e}");
        assert_eq!(e.exit_code(), 2);
    }
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn unique_names() {
        let mut n: Vec<String> = ["a", "pick", "a", "a-2", "a"].map(String::from).to_vec();
        crate::report::unique_names(&mut n);
        assert_eq!(n, ["a", "pick", "a-3", "a-2", "a-4"]);
    }

    #[test]
    fn safe_file_name() {
        use crate::report::safe_file_name;
        assert_eq!(safe_file_name("fig09-q1-position.svg"), "fig09-q1-position.svg");
        assert_eq!(safe_file_name("x-../../etc/j-position.svg"), "x-.._.._etc_j-position.svg");
        assert_eq!(safe_file_name(".hidden\n.svg"), "_hidden_.svg");
    }

    #[test]
    fn unique_files() {
        use crate::report::{figures::Figure, unique_files};
        let fig = |file: &str| Figure {
            file: file.into(),
            number: None,
            title: String::new(),
            caption: String::new(),
            svg: String::new(),
        };
        let mut figs = vec![
            fig("a-q1.svg"),
            fig("a-q1.svg"),
            fig("index.html"),
            fig("x/../../y.svg"),
            fig("a-q1-2.svg"),
        ];
        unique_files(&mut figs);
        let names: Vec<&str> = figs.iter().map(|f| f.file.as_str()).collect();
        assert_eq!(names, ["a-q1.svg", "a-q1-2.svg", "index-2.html", "x_.._.._y.svg", "a-q1-2-2.svg"]);
    }
}
