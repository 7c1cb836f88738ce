//! Every shell command of the documents, run as written.
//!
//! The documents show commands in fenced blocks, and this test runs them:
//!
//! - In a `sh` (or `bash`, `shell`) block every line that is neither blank
//!   nor a comment is a command; a line ending in `\` goes on on the next.
//! - In a `console` block the lines that start with `$ ` are commands, and
//!   the lines after one, up to the next command or the end of the block,
//!   are what it prints on standard output. In them a line `...` stands for
//!   any number of lines and `[..]` for any text within a line.
//! - An HTML comment just before a block, `<!-- writes: FILE ... -->`,
//!   names the files (or folders) its commands write: each must exist, and
//!   a file must not be empty, once the block has run.
//!
//! Each document's commands run in order, by `bash -o pipefail -c` (globs,
//! pipes and redirections as a reader's shell has them), in one temporary
//! folder laid out like a clone of the repository: copies of `data/` and
//! `examples/` (the inputs the commands read) and an empty `docs/`.
//! `twotail` is the binary this test was built with, on the `PATH` and at
//! `target/release/twotail` (where the scripts of `examples/` look);
//! `cargo run --release --` is replaced by it. Any other `cargo` command
//! runs against the repository's own manifest. Every command must exit 0.
//!
//! Inline code in the prose that starts with `twotail `, `cargo `, `pip `
//! or `python` must also be a command of some block, so that no command of
//! the documents escapes this test. The few commands not run are the named
//! entries of [`SKIP`], each with its reason, and every entry must still
//! name a command of the documents.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The documents whose commands are run, relative to the repository.
const DOCS: &[&str] = &[
    "README.md",
    "docs/guide.md",
    "docs/cluster.md",
    "docs/explorer.md",
    "docs/verification.md",
    "python/README.md",
];

/// Commands of the documents that are not run, each with the reason. Only
/// installs, commands that never exit and runs over a minute belong here.
const SKIP: &[(&str, &str)] = &[
    (
        "twotail serve",
        "a server: runs until Ctrl-C (tests/suite/serve.rs runs it)",
    ),
    (
        "twotail serve --host 0.0.0.0 --allow-host lab-pc --allow-host 10.0.0.7",
        "a server on every interface: runs until Ctrl-C",
    ),
    (
        "cargo bench --bench serve",
        "a benchmark: minutes of timing runs",
    ),
    (
        "python tests/browser/bench_redraw.py",
        "a benchmark in a browser: needs Playwright and Chromium (CI runs the browser test)",
    ),
    (
        "cargo install --path .",
        "an install: puts the twotail binary into ~/.cargo/bin",
    ),
    (
        "pip install ./python",
        "an install: builds the Python module and installs it",
    ),
    (
        "pip install \"./python[test]\"",
        "an install: the Python module with its test dependencies",
    ),
    (
        "pip install ./python matplotlib",
        "an install: the Python module and matplotlib",
    ),
    (
        "python -m pytest python/tests",
        "needs the module that the install `pip install \"./python[test]\"` puts in place (CI runs the tests against the wheel, installed with the same extra)",
    ),
    (
        "(cd python && maturin build --release --out dist)",
        "a build of the wheel (minutes, and maturin): CI builds it",
    ),
    (
        "pip install python/dist/twotail-*.whl",
        "an install: the wheel the build before it writes",
    ),
    (
        "python examples/python/figure2a.py docs/figure2a_python.png",
        "needs the module and matplotlib that `pip install ./python matplotlib` installs",
    ),
    (
        "cargo test --release",
        "the whole test suite, this test included: several minutes",
    ),
    (
        "cargo test --release --test suite nonlocal",
        "a part of the test suite, which CI runs",
    ),
    (
        "cargo test --release --test suite nonlocal -- --ignored --nocapture",
        "the heavy verification cases: about five minutes",
    ),
    (
        "cargo doc --open",
        "documents every dependency (minutes) and opens a browser",
    ),
    (
        "cargo bench --bench steady",
        "a benchmark: minutes of timing runs",
    ),
    (
        "cargo bench --bench time_domain",
        "a benchmark: minutes of timing runs",
    ),
    (
        "cargo bench --bench field",
        "a benchmark: minutes of timing runs",
    ),
    (
        "twotail discriminate",
        "the full discrimination study, 249 variants x 5 fits with leave-one-out: 9.5 minutes on two cores",
    ),
    (
        "twotail discriminate --sets paper",
        "21 variants x 5 fits with leave-one-out: about 33 s on two cores",
    ),
    (
        "twotail discriminate --sets paper --out paper",
        "21 variants x 5 fits with leave-one-out: about 33 s on two cores",
    ),
    (
        "twotail discriminate --model nonlinear --sets paper --geometry fixed-long --no-loo",
        "the time-domain fits: tens of minutes",
    ),
    (
        "twotail discriminate --sets paper --geometry fixed-long --model nonlinear --segments 20 --no-loo --speed-sd-um-s 2",
        "21 time-domain fits: about 6 minutes on two cores",
    ),
    (
        "twotail sweep --model nonlinear --ratio 1:2:41 --freq 1:20:96 --plot docs/figure2a-nonlinear.png",
        "the time-domain Figure 2a map: about two minutes on two cores",
    ),
    (
        "/usr/bin/time -v twotail sweep --model nonlinear --ratio 1:2:41 --freq 1:20:96",
        "the time-domain Figure 2a map, timed: about two minutes on two cores",
    ),
    (
        "sbatch examples/slurm/sweep.sbatch",
        "submits the time-domain map to a SLURM cluster: an hour of a job array",
    ),
    (
        "sbatch --dependency=afterok:<array job id> examples/slurm/merge.sbatch",
        "submits the merge of that job array to a SLURM cluster",
    ),
    (
        "cd fuzz && cargo +nightly fuzz run robot_json -- -max_total_time=90",
        "fuzzing: 90 s, on a nightly toolchain with cargo-fuzz installed",
    ),
];

/// The longest a command may take before the test gives up on it.
const TIMEOUT: Duration = Duration::from_secs(180);

/// One command of a document and what it should do.
#[derive(Debug, Clone)]
struct Step {
    /// The command as the document writes it (continuations joined).
    command: String,
    /// The line of the document it starts on.
    line: usize,
    /// The output the document shows for it (`console` blocks).
    expected: Option<Vec<String>>,
}

/// A fenced block of commands.
#[derive(Debug, Default)]
struct Block {
    steps: Vec<Step>,
    /// Files the block's commands write (`<!-- writes: ... -->`).
    writes: Vec<String>,
}

/// A document's blocks and the inline code of its prose.
#[derive(Debug, Default)]
struct Doc {
    blocks: Vec<Block>,
    inline: Vec<(usize, String)>,
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Collapses runs of white space to one space.
fn squash(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The inline code spans of some prose, with the line each starts on.
fn inline_spans(prose: &[(usize, &str)], out: &mut Vec<(usize, String)>) {
    // Paragraph by paragraph, so that a stray backtick cannot pair with one
    // far away; a span may cross line breaks inside a paragraph.
    let mut paragraph: Vec<(usize, &str)> = Vec::new();
    let flush = |paragraph: &mut Vec<(usize, &str)>, out: &mut Vec<(usize, String)>| {
        let mut text = String::new();
        let mut starts = Vec::new();
        for (line, l) in paragraph.iter() {
            starts.push((text.len(), *line));
            text.push_str(l);
            text.push('\n');
        }
        let line_at = |pos: usize| {
            starts
                .iter()
                .rev()
                .find(|(s, _)| *s <= pos)
                .map_or(0, |(_, l)| *l)
        };
        let bytes = text.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            if bytes[i] == b'`' {
                let mut n = 0;
                while i + n < bytes.len() && bytes[i + n] == b'`' {
                    n += 1;
                }
                let fence = "`".repeat(n);
                if let Some(end) = text[i + n..].find(&fence) {
                    let span = &text[i + n..i + n + end];
                    out.push((line_at(i), squash(span)));
                    i += n + end + n;
                    continue;
                }
                i += n;
                continue;
            }
            i += 1;
        }
        paragraph.clear();
    };
    for &(line, l) in prose {
        if l.trim().is_empty() {
            flush(&mut paragraph, out);
        } else {
            paragraph.push((line, l));
        }
    }
    flush(&mut paragraph, out);
}

/// Reads a document's command blocks and the inline code of its prose.
fn parse(text: &str) -> Doc {
    let mut doc = Doc::default();
    let lines: Vec<&str> = text.lines().collect();
    let mut prose: Vec<(usize, &str)> = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let trimmed = line.trim_start();
        if let Some(info) = trimmed.strip_prefix("```") {
            let lang = info.split_whitespace().next().unwrap_or("");
            let start = i;
            let mut body = Vec::new();
            i += 1;
            while i < lines.len() && !lines[i].trim_start().starts_with("```") {
                body.push((i + 1, lines[i]));
                i += 1;
            }
            i += 1; // the closing fence
            prose.push((start + 1, "")); // a block ends a paragraph
            let steps = match lang {
                "sh" | "bash" | "shell" => shell_steps(&body),
                "console" => console_steps(&body),
                _ => continue,
            };
            // The annotation: the last non-blank line before the fence.
            let writes = lines[..start]
                .iter()
                .rev()
                .find(|l| !l.trim().is_empty())
                .and_then(|l| {
                    l.trim()
                        .strip_prefix("<!-- writes:")
                        .and_then(|r| r.strip_suffix("-->"))
                })
                .map(|r| r.split_whitespace().map(str::to_string).collect())
                .unwrap_or_default();
            doc.blocks.push(Block { steps, writes });
            continue;
        }
        prose.push((i + 1, line));
        i += 1;
    }
    inline_spans(&prose, &mut doc.inline);
    doc
}

/// The commands of a `sh` block.
fn shell_steps(body: &[(usize, &str)]) -> Vec<Step> {
    let mut steps = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for &(n, line) in body {
        let text = line.trim();
        if current.is_none() && (text.is_empty() || text.starts_with('#')) {
            continue;
        }
        let (start, mut command) = current.take().unwrap_or((n, String::new()));
        if let Some(head) = text.strip_suffix('\\') {
            command.push_str(head);
            command.push(' ');
            current = Some((start, command));
        } else {
            command.push_str(text);
            steps.push(Step {
                command: squash(&command),
                line: start,
                expected: None,
            });
        }
    }
    steps
}

/// The commands of a `console` block and the output each shows.
fn console_steps(body: &[(usize, &str)]) -> Vec<Step> {
    let mut steps: Vec<Step> = Vec::new();
    let mut continuing = false;
    for &(n, line) in body {
        if continuing {
            let step = steps.last_mut().unwrap();
            let text = line.trim();
            continuing = text.ends_with('\\');
            step.command = squash(&format!("{} {}", step.command, text.trim_end_matches('\\')));
            continue;
        }
        if let Some(command) = line.strip_prefix("$ ") {
            continuing = command.trim_end().ends_with('\\');
            steps.push(Step {
                command: squash(command.trim_end().trim_end_matches('\\')),
                line: n,
                expected: Some(Vec::new()),
            });
        } else if let Some(step) = steps.last_mut() {
            step.expected
                .as_mut()
                .unwrap()
                .push(line.trim_end().to_string());
        }
    }
    for step in &mut steps {
        let expected = step.expected.as_mut().unwrap();
        while expected.last().is_some_and(|l| l.is_empty()) {
            expected.pop();
        }
    }
    steps
}

/// Whether one line of output matches a line of the document, `[..]`
/// standing for any text.
fn line_matches(pattern: &str, actual: &str) -> bool {
    let parts: Vec<&str> = pattern.split("[..]").collect();
    if parts.len() == 1 {
        return pattern == actual;
    }
    let mut rest = actual;
    for (k, part) in parts.iter().enumerate() {
        if k == 0 {
            match rest.strip_prefix(part) {
                Some(r) => rest = r,
                None => return false,
            }
        } else if k == parts.len() - 1 {
            return rest.ends_with(part);
        } else {
            match rest.find(part) {
                Some(p) => rest = &rest[p + part.len()..],
                None => return false,
            }
        }
    }
    true
}

/// Whether the output matches the document's lines, `...` standing for any
/// number of lines.
fn output_matches(pattern: &[String], actual: &[&str]) -> bool {
    match pattern.split_first() {
        None => actual.is_empty(),
        Some((first, rest)) if first.trim() == "..." => {
            (0..=actual.len()).any(|k| output_matches(rest, &actual[k..]))
        }
        Some((first, rest)) => {
            !actual.is_empty()
                && line_matches(first, actual[0])
                && output_matches(rest, &actual[1..])
        }
    }
}

/// Copies a folder tree.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

/// A folder laid out like a clone of the repository for the commands.
fn workspace(bin: &Path) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    copy_tree(&repo().join("data"), &dir.path().join("data"));
    copy_tree(&repo().join("examples"), &dir.path().join("examples"));
    std::fs::create_dir(dir.path().join("docs")).unwrap();
    for place in ["bin", "target/release"] {
        let folder = dir.path().join(place);
        std::fs::create_dir_all(&folder).unwrap();
        std::os::unix::fs::symlink(bin, folder.join("twotail")).unwrap();
    }
    dir
}

/// The command as the shell runs it here.
fn rewrite(command: &str) -> String {
    let cargo = env!("CARGO");
    let manifest = repo().join("Cargo.toml");
    if let Some(rest) = command.strip_prefix("cargo run --release -- ") {
        format!("twotail {rest}")
    } else if let Some(rest) = command.strip_prefix("cargo ") {
        // `cargo SUBCOMMAND ARGS` against the repository's manifest.
        let (sub, args) = rest.split_once(' ').unwrap_or((rest, ""));
        format!(
            "'{cargo}' {sub} --manifest-path '{}' {args}",
            manifest.display()
        )
    } else {
        command.to_string()
    }
}

/// Runs one command in `dir`: its exit status, output and time.
fn run(dir: &Path, command: &str) -> (Option<i32>, String, String, Duration) {
    let path = format!(
        "{}:{}",
        dir.join("bin").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let started = Instant::now();
    let mut child = Command::new("bash")
        .args(["-o", "pipefail", "-c", command])
        .current_dir(dir)
        .env("PATH", path)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("bash runs");
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).ok();
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stderr, &mut s).ok();
        s
    });
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status.code();
        }
        if started.elapsed() > TIMEOUT {
            child.kill().ok();
            child.wait().ok();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    (
        status,
        out.join().unwrap(),
        err.join().unwrap(),
        started.elapsed(),
    )
}

fn reason_to_skip(command: &str) -> Option<&'static str> {
    SKIP.iter()
        .find(|(c, _)| *c == command)
        .map(|(_, reason)| *reason)
}

/// What running one document's commands found.
#[derive(Default)]
struct Outcome {
    log: Vec<String>,
    failures: Vec<String>,
    ran: usize,
    skipped: usize,
}

/// Runs a document's commands in order, in a folder of its own.
fn run_document(name: &str, doc: &Doc, bin: &Path) -> Outcome {
    let mut outcome = Outcome::default();
    let dir = workspace(bin);
    for block in &doc.blocks {
        for step in &block.steps {
            if let Some(reason) = reason_to_skip(&step.command) {
                outcome.log.push(format!(
                    "{name}:{}: skipped ({reason}): {}",
                    step.line, step.command
                ));
                outcome.skipped += 1;
                continue;
            }
            let (status, stdout, stderr, took) = run(dir.path(), &rewrite(&step.command));
            outcome.ran += 1;
            outcome.log.push(format!(
                "{name}:{}: {:.2} s: {}",
                step.line,
                took.as_secs_f64(),
                step.command
            ));
            if status != Some(0) {
                outcome.failures.push(format!(
                    "{name}:{}: `{}` exited with {status:?}\n--- stdout\n{stdout}--- stderr\n{stderr}",
                    step.line, step.command
                ));
                continue;
            }
            if let Some(expected) = &step.expected {
                let mut actual: Vec<&str> = stdout.lines().map(str::trim_end).collect();
                while actual.last().is_some_and(|l| l.is_empty()) {
                    actual.pop();
                }
                if !output_matches(expected, &actual) {
                    outcome.failures.push(format!(
                        "{name}:{}: `{}` printed\n{}\n--- where the document shows\n{}",
                        step.line,
                        step.command,
                        actual.join("\n"),
                        expected.join("\n")
                    ));
                }
            }
        }
        for file in &block.writes {
            let ok = match std::fs::metadata(dir.path().join(file)) {
                Ok(m) if m.is_dir() => true,
                Ok(m) => m.len() > 0,
                Err(_) => false,
            };
            if !ok {
                let first = block.steps.first().map_or(0, |s| s.line);
                outcome.failures.push(format!(
                    "{name}:{first}: the block says it writes `{file}`, which is missing or empty"
                ));
            }
        }
    }
    outcome
}

#[test]
fn every_command_of_the_documents_runs_as_written() {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_twotail"));
    let started = Instant::now();
    let docs: Vec<(&str, Doc)> = DOCS
        .iter()
        .map(|name| {
            let text = std::fs::read_to_string(repo().join(name))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            (*name, parse(&text))
        })
        .collect();
    let commands: BTreeSet<&str> = docs
        .iter()
        .flat_map(|(_, doc)| &doc.blocks)
        .flat_map(|block| &block.steps)
        .map(|step| step.command.as_str())
        .collect();
    // The documents run side by side, each in its own folder: the commands
    // of one document depend on each other, those of two never do.
    let outcomes: Vec<Outcome> = std::thread::scope(|scope| {
        let handles: Vec<_> = docs
            .iter()
            .map(|(name, doc)| scope.spawn(|| run_document(name, doc, &bin)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut failures = Vec::new();
    let (mut ran, mut skipped) = (0, 0);
    for outcome in outcomes {
        for line in &outcome.log {
            eprintln!("{line}");
        }
        failures.extend(outcome.failures);
        ran += outcome.ran;
        skipped += outcome.skipped;
    }
    // No command hides in the prose.
    for (name, doc) in &docs {
        for (line, span) in &doc.inline {
            let looks_like_command = ["twotail ", "cargo ", "pip ", "python "]
                .iter()
                .any(|p| span.starts_with(p));
            if looks_like_command && !commands.contains(span.as_str()) {
                failures.push(format!(
                    "{name}:{line}: `{span}` in the prose is not a command of any block, so it is never run"
                ));
            }
        }
    }
    // The skip list names only commands the documents have.
    for (command, _) in SKIP {
        if !commands.contains(command) {
            failures.push(format!(
                "the skip list names `{command}`, which no document has"
            ));
        }
    }
    eprintln!(
        "ran {ran} commands, skipped {skipped}, in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    assert!(ran > 0, "no command found");
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

#[test]
fn the_reader_understands_the_blocks() {
    let doc = parse(
        "Text with `twotail sweep --ratio\n1:2:3` in it.\n\n<!-- writes: a.csv -->\n```sh\n# a comment\ntwotail sweep \\\n  --no-plot\n\ncargo test --release\n```\n\n```console\n$ twotail reversal --ratio 1.5\nheader [..]\n...\n      1.5  4.375107\n```\n",
    );
    assert_eq!(
        doc.inline,
        vec![(1, "twotail sweep --ratio 1:2:3".to_string())]
    );
    assert_eq!(doc.blocks.len(), 2);
    let commands: Vec<&str> = doc.blocks[0]
        .steps
        .iter()
        .map(|s| s.command.as_str())
        .collect();
    assert_eq!(
        commands,
        ["twotail sweep --no-plot", "cargo test --release"]
    );
    assert_eq!(doc.blocks[0].writes, ["a.csv"]);
    let step = &doc.blocks[1].steps[0];
    assert_eq!(step.command, "twotail reversal --ratio 1.5");
    let expected = step.expected.as_ref().unwrap();
    assert!(output_matches(
        expected,
        &["header x y", "a", "b", "      1.5  4.375107"]
    ));
    assert!(output_matches(
        expected,
        &["header x", "      1.5  4.375107"]
    ));
    assert!(!output_matches(
        expected,
        &["header", "      1.5  4.375108"]
    ));
    assert!(!output_matches(expected, &["other", "      1.5  4.375107"]));
    assert_eq!(rewrite("cargo run --release -- sweep"), "twotail sweep");
}
