//! Every relative link of the README and of `docs/*.md` resolves: the file
//! (or folder) it names exists, and its `#anchor` is a heading of the
//! Markdown file it points into, named as GitHub names headings (or a line
//! `#L12` of another file that has that many lines).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

/// The repository's root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// GitHub's anchor of a heading whose text is `text`: lower case, every
/// character but letters, digits, `-` and `_` dropped, spaces as `-`.
fn slug(text: &str) -> String {
    text.chars()
        .flat_map(char::to_lowercase)
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// A Markdown file's links (target, line) and its headings' anchors
/// (GitHub's: a repeated heading's anchor gets `-1`, `-2`, ...).
fn read(text: &str) -> (Vec<(String, usize)>, Vec<String>) {
    let options = Options::ENABLE_TABLES
        | Options::ENABLE_FOOTNOTES
        | Options::ENABLE_STRIKETHROUGH
        | Options::ENABLE_TASKLISTS;
    let line = |offset: usize| text[..offset].matches('\n').count() + 1;
    let mut links = Vec::new();
    let mut anchors = Vec::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut heading: Option<String> = None;
    for (event, range) in Parser::new_ext(text, options).into_offset_iter() {
        match event {
            Event::Start(Tag::Link { dest_url, .. } | Tag::Image { dest_url, .. }) => {
                links.push((dest_url.to_string(), line(range.start)));
            }
            Event::Start(Tag::Heading { .. }) => heading = Some(String::new()),
            Event::Text(t) | Event::Code(t) => {
                if let Some(h) = &mut heading {
                    h.push_str(&t);
                }
            }
            Event::End(TagEnd::Heading(_)) => {
                let base = slug(&heading.take().unwrap_or_default());
                let n = seen.entry(base.clone()).or_insert(0);
                anchors.push(if *n == 0 { base } else { format!("{base}-{n}") });
                *n += 1;
            }
            _ => {}
        }
    }
    (links, anchors)
}

/// Why `target` (a link of the Markdown file `from`) does not resolve, if
/// it does not. Links with a scheme (`https:`, `mailto:`) are not checked.
fn broken(
    from: &Path,
    target: &str,
    anchors_of: &mut dyn FnMut(&Path) -> Vec<String>,
) -> Option<String> {
    if target.contains("://") || target.starts_with("mailto:") {
        return None;
    }
    let (path, anchor) = target.split_once('#').unwrap_or((target, ""));
    let file = if path.is_empty() {
        from.to_path_buf()
    } else {
        from.parent().unwrap_or(Path::new(".")).join(path)
    };
    if !file.exists() {
        return Some("no such file".to_owned());
    }
    if anchor.is_empty() {
        return None;
    }
    if file.extension().is_some_and(|e| e == "md") {
        let anchors = anchors_of(&file);
        return (!anchors.iter().any(|a| a == anchor)).then(|| {
            format!(
                "no heading #{anchor} there (its anchors: {})",
                anchors.join(", ")
            )
        });
    }
    // A line of a source file: `#L12` or `#L12-L20`.
    let lines = std::fs::read_to_string(&file).map_or(0, |t| t.lines().count());
    let last = anchor
        .rsplit('L')
        .next()
        .and_then(|n| n.parse::<usize>().ok())
        .filter(|_| anchor.starts_with('L'));
    match last {
        Some(n) if n >= 1 && n <= lines => None,
        _ => Some(format!("#{anchor} is no line there ({lines} lines)")),
    }
}

#[test]
fn anchors_are_named_as_github_names_them() {
    assert_eq!(slug("Model (eqs. 1–6)"), "model-eqs-16");
    assert_eq!(slug("The attitude error e"), "the-attitude-error-e");
    assert_eq!(slug("`log.csv` columns"), "logcsv-columns");
    assert_eq!(slug("Speed & memory"), "speed--memory");
    let (_, anchors) = read("# A\n\n## Notes\n\ntext\n\n## Notes\n\n## Notes\n");
    assert_eq!(anchors, ["a", "notes", "notes-1", "notes-2"]);
    let (links, _) = read("See [x](a.md#b), `[not](a link)` and ![p](p.png).\n");
    assert_eq!(links, [("a.md#b".to_owned(), 1), ("p.png".to_owned(), 1)]);
}

#[test]
fn every_relative_link_of_the_readme_and_the_docs_resolves() {
    let root = root();
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    let mut cache: BTreeMap<PathBuf, Vec<String>> = BTreeMap::new();
    let mut anchors_of = |p: &Path| {
        let key = p.canonicalize().unwrap_or_else(|_| p.to_path_buf());
        cache
            .entry(key)
            .or_insert_with(|| read(&std::fs::read_to_string(p).unwrap_or_default()).1)
            .clone()
    };
    let mut problems = Vec::new();
    let mut checked = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        for (target, line) in read(&text).0 {
            checked += 1;
            if let Some(why) = broken(file, &target, &mut anchors_of) {
                let shown = file.strip_prefix(&root).unwrap_or(file);
                problems.push(format!("{}:{line}: ({target}) {why}", shown.display()));
            }
        }
    }
    assert!(
        checked > 50,
        "only {checked} links read: is the parser reading the files?"
    );
    assert!(
        problems.is_empty(),
        "broken links:\n{}",
        problems.join("\n")
    );
}
