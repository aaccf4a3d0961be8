//! Size limits of the source (issue #25): no file over 500 lines and no function over 100
//! lines in `src/`, `cli/src/` and `python/src/`. The files and functions still over are
//! listed in `KNOWN_FILES` / `KNOWN_FNS`; the test fails on any other one over a limit and
//! also when a known one is back under it (so the lists only shrink, as `tests/layers.rs` does
//! for cycles). `RAILRIDE_SIZES=1 cargo test --test sizes -- --nocapture` prints every file
//! and function over the limits.
//!
//! A function's length is from its `fn` line to its closing brace, inclusive; braces in
//! comments, strings and character literals do not count.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Longest file, lines.
const MAX_FILE_LINES: usize = 500;
/// Longest function, lines.
const MAX_FN_LINES: usize = 100;

/// Files over [`MAX_FILE_LINES`] today (path from the repository root).
const KNOWN_FILES: &[&str] = &[
    "python/src/lib.rs",
    "src/io/record/mod.rs",
    "src/model/params/elements.rs",
    "src/model/params/mod.rs",
    "src/model/params/resolve.rs",
    "src/model/spec.rs",
    "src/signal/welch.rs",
    "src/sim/run.rs",
    "src/sim/stepping.rs",
    "src/sim/sweep.rs",
];

/// Functions over [`MAX_FN_LINES`] today, as `path::name`.
const KNOWN_FNS: &[&str] = &[
    "cli/src/cli/design_bars.rs::run",
    "cli/src/cli/design_search.rs::run",
    "cli/src/cli/model.rs::run",
    "cli/src/cli/simulate.rs::run_in_pool",
    "cli/src/cli/sweep.rs::report",
    "cli/src/cli/track.rs::run",
    "src/integrate/modal/mod.rs::modal_form",
    "src/integrate/newmark.rs::new",
    "src/integrate/nonlinear/form.rs::new",
    "src/io/record/mod.rs::prepare",
    "src/io/record/mod.rs::evaluate",
    "src/model/assembly/mod.rs::assemble",
    "src/model/beam.rs::assemble",
    "src/model/damping/apply.rs::apply",
    "src/model/fe/frd.rs::parse_lines",
    "src/model/fe/imported.rs::build",
    "src/model/params/bars.rs::bar_params",
    "src/model/params/carbody.rs::carbody_params",
    "src/model/params/elements.rs::change_templates",
    "src/model/params/equipment.rs::equipment",
    "src/model/params/resolve.rs::merge",
    "src/model/params/supports.rs::bogies",
    "src/model/structure.rs::free_free_modes",
    "src/sim/merge.rs::merge",
    "src/sim/run.rs::run_on",
    "src/track/model.rs::from_spec",
    "src/track/model.rs::synthesise_in",
    "src/track/stream/mod.rs::stream_impl",
    "src/track/validate.rs::psd_model",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Each line with comments, string and character literals blanked (braces in them gone).
fn code_lines(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let blank = |c: char| if c == '\n' { '\n' } else { ' ' };
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(chars[i]));
                    i += 1;
                }
            }
        } else if c == 'r'
            && (next == Some('"') || next == Some('#'))
            && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_'))
        {
            // A raw string r"…" or r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while chars.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if chars.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= chars.len() {
                    break;
                }
                if chars[j] == '"' && (0..hashes).all(|h| chars.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            for &ch in &chars[i..j.min(chars.len())] {
                out.push(blank(ch));
            }
            i = j;
        } else if c == '"' {
            out.push(' ');
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < chars.len() {
                    out.push(blank(chars[i]));
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c == '\'' {
            // A character literal ('x', '\n', '\u{..}') or a lifetime ('a).
            let end = if next == Some('\\') {
                (i + 2..chars.len().min(i + 12)).find(|&j| chars[j] == '\'')
            } else if chars.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            match end {
                Some(e) => {
                    for _ in i..=e {
                        out.push(' ');
                    }
                    i = e + 1;
                }
                None => {
                    out.push(c);
                    i += 1;
                }
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out.split('\n').map(str::to_string).collect()
}

/// The name of the function a line declares, if it does.
fn fn_name(line: &str) -> Option<String> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let at = words.iter().position(|w| *w == "fn")?;
    let prefix_ok = words[..at].iter().all(|w| {
        matches!(
            *w,
            "pub" | "const" | "async" | "unsafe" | "extern" | "default"
        ) || w.starts_with("pub(")
            || w.starts_with('"')
    });
    if !prefix_ok {
        return None;
    }
    let name: String = words
        .get(at + 1)?
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    (!name.is_empty()).then_some(name)
}

/// (path::name, lines) of every function in `lines` (the code of one file).
fn functions(path: &str, lines: &[String]) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for (start, line) in lines.iter().enumerate() {
        let Some(name) = fn_name(line) else { continue };
        // From the first `{` after the signature to its match; a `;` first: no body.
        let mut depth = 0i64;
        let mut opened = false;
        let mut end = None;
        'scan: for (k, l) in lines.iter().enumerate().skip(start) {
            for ch in l.chars() {
                match ch {
                    ';' if !opened => break 'scan,
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => {
                        depth -= 1;
                        if opened && depth == 0 {
                            end = Some(k);
                            break 'scan;
                        }
                    }
                    _ => {}
                }
            }
        }
        if let Some(end) = end {
            out.push((format!("{path}::{name}"), end - start + 1));
        }
    }
    out
}

/// Names with their sizes, lines.
type Sized = Vec<(String, usize)>;

/// (files over, functions over) in the tree at `root`, with their sizes.
fn over(root: &Path) -> (Sized, Sized) {
    let mut files = Vec::new();
    for dir in ["src", "cli/src", "python/src"] {
        rust_files(&root.join(dir), &mut files);
    }
    files.sort();
    let (mut big_files, mut big_fns) = (Vec::new(), Vec::new());
    for f in files {
        let rel = f
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let text = std::fs::read_to_string(&f).unwrap();
        let n = text.lines().count();
        if n > MAX_FILE_LINES {
            big_files.push((rel.clone(), n));
        }
        let code = code_lines(&text);
        big_fns.extend(
            functions(&rel, &code)
                .into_iter()
                .filter(|(_, len)| *len > MAX_FN_LINES),
        );
    }
    (big_files, big_fns)
}

/// Names in `found` not in `known` (new ones over the limit) and in `known` not found (back
/// under it: to be removed from the list).
fn compare(found: &[(String, usize)], known: &[&str]) -> (Vec<String>, Vec<String>) {
    let found_names: BTreeSet<&str> = found.iter().map(|(n, _)| n.as_str()).collect();
    let known: BTreeSet<&str> = known.iter().copied().collect();
    let new = found
        .iter()
        .filter(|(n, _)| !known.contains(n.as_str()))
        .map(|(n, len)| format!("{n} ({len} lines)"))
        .collect();
    let gone = known
        .iter()
        .filter(|k| !found_names.contains(*k))
        .map(|k| k.to_string())
        .collect();
    (new, gone)
}

/// No file over 500 lines and no function over 100 beyond the known lists, which only shrink.
#[test]
fn files_and_functions_keep_to_the_size_limits() {
    let (files, fns) = over(&root());
    if std::env::var_os("RAILRIDE_SIZES").is_some() {
        for (n, len) in files.iter().chain(&fns) {
            println!("{len:5}  {n}");
        }
    }
    let (new_files, gone_files) = compare(&files, KNOWN_FILES);
    let (new_fns, gone_fns) = compare(&fns, KNOWN_FNS);
    let mut problems = Vec::new();
    for f in new_files {
        problems.push(format!("file over {MAX_FILE_LINES} lines: {f}"));
    }
    for f in new_fns {
        problems.push(format!("function over {MAX_FN_LINES} lines: {f}"));
    }
    for f in gone_files.iter().chain(&gone_fns) {
        problems.push(format!(
            "{f} is within the limit now: remove it from the known list"
        ));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The scanner: a function's lines from `fn` to its closing brace, braces in comments,
/// strings, raw strings and character literals ignored, lifetimes kept apart from characters,
/// declarations without a body skipped.
#[test]
fn the_scanner_measures_functions_and_ignores_braces_in_literals() {
    let text = r##"
pub(crate) fn a<'x>(s: &'x str) -> &'x str {
    let c = '{';
    let t = "}}}";
    let r = r#"{ "}" "#;
    // }
    /* { */
    s
}
fn b();
impl X {
    pub fn c(&self) { if true { } }
}
"##;
    let code = code_lines(text);
    let fns = functions("f.rs", &code);
    assert_eq!(
        fns,
        vec![("f.rs::a".to_string(), 8), ("f.rs::c".to_string(), 1)]
    );
    let (new, gone) = compare(&[("f.rs::a".into(), 8)], &["f.rs::z"]);
    assert_eq!(new, vec!["f.rs::a (8 lines)".to_string()]);
    assert_eq!(gone, vec!["f.rs::z".to_string()]);
}
