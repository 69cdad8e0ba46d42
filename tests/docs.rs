//! Checks of the documentation (README.md, CHANGELOG.md, docs/*.md): the README stays a short
//! front page, every markdown table renders (contiguous, separator row, equal column counts,
//! short cells), README and docs/ describe the product without project history (no session
//! numbers, "this commit" or commit hashes), and every relative link points at a file.
//! Std only, no markdown parser: the rules are the ones GitHub's table extension applies.

use std::fs;
use std::path::{Path, PathBuf};

const README_MAX_LINES: usize = 200;
const README_MAX_LINE_CHARS: usize = 300;
const CELL_MAX_CHARS: usize = 300;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The markdown files under docs/, sorted.
fn docs_pages() -> Vec<PathBuf> {
    let mut pages: Vec<PathBuf> = fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.expect("docs/ entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.sort();
    pages
}

/// Lines outside fenced code blocks, with their 1-based numbers.
fn prose_lines(text: &str) -> Vec<(usize, &str)> {
    let mut fence = false;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if t.starts_with("```") || t.starts_with("~~~") {
            fence = !fence;
            continue;
        }
        if !fence {
            out.push((i + 1, line));
        }
    }
    out
}

/// The cells of a table row: split on `|` except an escaped `\|` and pipes inside backticks;
/// the leading and trailing pipes open and close the row.
fn cells(row: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cur = String::new();
    let mut in_code = false;
    let mut chars = row.trim().chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                cur.push('\\');
                cur.push(chars.next().unwrap());
            }
            '`' => {
                in_code = !in_code;
                cur.push(c);
            }
            '|' if !in_code => cells.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    cells.push(cur);
    if cells.first().is_some_and(|c| c.trim().is_empty()) {
        cells.remove(0);
    }
    if cells.last().is_some_and(|c| c.trim().is_empty()) {
        cells.pop();
    }
    cells.into_iter().map(|c| c.trim().to_string()).collect()
}

fn is_separator(row: &str) -> bool {
    let cs = cells(row);
    !cs.is_empty()
        && cs.iter().all(|c| {
            let inner = c.trim_start_matches(':').trim_end_matches(':');
            !inner.is_empty() && inner.chars().all(|ch| ch == '-')
        })
}

/// Every problem with the tables of one file: a table is a run of lines starting with `|`.
fn table_problems(name: &str, text: &str) -> Vec<String> {
    let mut problems = Vec::new();
    let lines = prose_lines(text);
    let mut i = 0;
    while i < lines.len() {
        if !lines[i].1.trim_start().starts_with('|') {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < lines.len()
            && lines[j].0 == lines[i].0 + (j - i)
            && lines[j].1.trim_start().starts_with('|')
        {
            j += 1;
        }
        let block = &lines[i..j];
        let start = block[0].0;
        if block.len() < 2 || !is_separator(block[1].1) {
            problems.push(format!(
                "{name}:{start}: table without a separator row as its second line"
            ));
        }
        let columns = cells(block[0].1).len();
        for (n, row) in block {
            let cs = cells(row);
            if cs.len() != columns {
                problems.push(format!(
                    "{name}:{n}: {} cells in a table of {columns} columns",
                    cs.len()
                ));
            }
            for c in &cs {
                let len = c.chars().count();
                if len > CELL_MAX_CHARS {
                    let head: String = c.chars().take(40).collect();
                    problems.push(format!(
                        "{name}:{n}: cell of {len} characters (\"{head}…\")"
                    ));
                }
            }
        }
        i = j;
    }
    problems
}

/// A word of 7–40 hexadecimal digits with at least one digit and one letter a–f: a commit
/// hash, not a number or an English word such as "defaced".
fn looks_like_hash(word: &str) -> bool {
    (7..=40).contains(&word.len())
        && word.chars().all(|c| c.is_ascii_hexdigit())
        && word.chars().any(|c| c.is_ascii_digit())
        && word.chars().any(|c| c.is_ascii_alphabetic())
}

fn history_problems(name: &str, text: &str) -> Vec<String> {
    let mut problems = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let n = n + 1;
        let lower = line.to_lowercase();
        if lower.contains("this commit") {
            problems.push(format!("{name}:{n}: \"this commit\""));
        }
        let mut rest = lower.as_str();
        while let Some(k) = rest.find("session") {
            let after = &rest[k + "session".len()..];
            let after = after.strip_prefix([' ', '-']).unwrap_or(after);
            if after.starts_with(|c: char| c.is_ascii_digit()) {
                problems.push(format!("{name}:{n}: a session number"));
                break;
            }
            rest = &rest[k + "session".len()..];
        }
        for word in line.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')) {
            if looks_like_hash(word) {
                problems.push(format!("{name}:{n}: \"{word}\" looks like a commit hash"));
            }
        }
    }
    problems
}

/// The targets of inline links and images, `[text](target)`, outside code blocks.
fn link_targets(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in prose_lines(text) {
        let mut rest = line;
        while let Some(k) = rest.find("](") {
            let after = &rest[k + 2..];
            let Some(end) = after.find(')') else { break };
            let target = after[..end].split_whitespace().next().unwrap_or("");
            out.push((n, target.trim_matches(['<', '>']).to_string()));
            rest = &after[end..];
        }
    }
    out
}

fn link_problems(path: &Path, name: &str, text: &str) -> Vec<String> {
    let dir = path.parent().expect("a file's folder");
    let mut problems = Vec::new();
    for (n, target) in link_targets(text) {
        let web = ["http://", "https://", "mailto:"]
            .iter()
            .any(|s| target.starts_with(s));
        let file = target.split('#').next().unwrap_or("");
        if web || file.is_empty() {
            continue;
        }
        if !dir.join(file).exists() {
            problems.push(format!("{name}:{n}: link to a missing file: {target}"));
        }
    }
    problems
}

fn name_of(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}

fn assert_none(problems: Vec<String>) {
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

#[test]
fn readme_is_a_short_front_page() {
    let text = read(&root().join("README.md"));
    let lines = text.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, at most {README_MAX_LINES} wanted: move detail to docs/"
    );
    let long: Vec<String> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.chars().count() > README_MAX_LINE_CHARS)
        .map(|(n, l)| format!("README.md:{}: {} characters", n + 1, l.chars().count()))
        .collect();
    assert_none(long);
}

#[test]
fn every_markdown_table_renders() {
    let mut files = vec![root().join("README.md"), root().join("CHANGELOG.md")];
    files.extend(docs_pages());
    let mut problems = Vec::new();
    for path in &files {
        problems.extend(table_problems(&name_of(path), &read(path)));
    }
    assert_none(problems);
}

#[test]
fn readme_and_docs_carry_no_project_history() {
    let mut files = vec![root().join("README.md")];
    files.extend(docs_pages());
    let mut problems = Vec::new();
    for path in &files {
        problems.extend(history_problems(&name_of(path), &read(path)));
    }
    assert_none(problems);
}

#[test]
fn relative_links_point_at_files() {
    let mut files = vec![root().join("README.md")];
    files.extend(docs_pages());
    let mut problems = Vec::new();
    for path in &files {
        problems.extend(link_problems(path, &name_of(path), &read(path)));
    }
    assert_none(problems);
}

#[test]
fn the_checkers_catch_what_they_are_for() {
    let broken = "| a | b |\n| c | d |\n";
    assert!(!table_problems("t", broken).is_empty(), "no separator row");
    let ragged = "| a | b |\n|---|---|\n| c | d | e |\n";
    assert!(
        !table_problems("t", ragged).is_empty(),
        "column counts differ"
    );
    let fine = "| a | b |\n|:--|--:|\n| `x | y` | p \\| q |\n";
    assert!(
        table_problems("t", fine).is_empty(),
        "escaped and code pipes"
    );
    let fenced = "```\n| not a table\n```\n";
    assert!(
        table_problems("t", fenced).is_empty(),
        "code blocks are not tables"
    );
    assert!(looks_like_hash("02fe60c") && looks_like_hash("70892b4"));
    for word in ["defaced", "1234567", "f32", "2026121", "accede"] {
        assert!(!looks_like_hash(word), "{word}");
    }
    assert!(!history_problems("t", "Session 4 measured it").is_empty());
    assert!(!history_problems("t", "the session-4 kernel").is_empty());
    assert!(!history_problems("t", "measured at This Commit").is_empty());
    assert!(history_problems("t", "one session of work, 4 runs").is_empty());
    let links = link_targets("[a](docs/x.md#y) [b](https://e.org) ![c](<p.svg>) [d](#z \"t\")");
    let targets: Vec<&str> = links.iter().map(|(_, t)| t.as_str()).collect();
    assert_eq!(targets, ["docs/x.md#y", "https://e.org", "p.svg", "#z"]);
}
