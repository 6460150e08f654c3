//! `docs/scenario.md` against the parser: the keys it documents are exactly
//! those the parser accepts (read off the raw structs by the schema walk),
//! its defaults are those the code fills in, its limits are the code's, and
//! every example on it parses.

use std::collections::BTreeSet;

use quatcopter_scenario::controller::scheme::{BLOCK_KEYS, KINDS, params_of};
use quatcopter_scenario::schema::{Shape, schema};
use quatcopter_scenario::{EXAMPLE, Limits, MAX_MAGNITUDE, parse};
use toml::Value;

fn page() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/scenario.md"
    ))
    .unwrap()
}

/// A documented key: the trajectory kind it belongs to, its path, its
/// default cell.
#[derive(Debug)]
struct Row {
    kind: Option<String>,
    key: String,
    default: String,
}

fn cells(line: &str) -> Vec<String> {
    line.trim()
        .trim_matches('|')
        .split('|')
        .map(|c| c.trim().to_owned())
        .collect()
}

/// The contents of the first `code` span of `cell`.
fn code(cell: &str) -> Option<&str> {
    let start = cell.find('`')? + 1;
    let end = start + cell[start..].find('`')?;
    Some(&cell[start..end])
}

/// Every code span of `cell` that is an identifier (`kp`, `error = ...`).
fn identifiers(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .filter_map(|c| {
            let name = c.split(" =").next().unwrap_or(c);
            (name
                .chars()
                .next()
                .is_some_and(|ch| ch.is_ascii_alphabetic())
                && name
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || ch == '_'))
            .then(|| name.to_owned())
        })
        .collect()
}

/// The key rows and the scheme kinds (with their parameters) of the page.
fn tables(page: &str) -> (Vec<Row>, Vec<(String, BTreeSet<String>)>) {
    let mut rows = Vec::new();
    let mut kinds = Vec::new();
    let mut kind: Option<String> = None;
    let mut header: Vec<String> = Vec::new();
    for line in page.lines() {
        if line.starts_with('#') {
            kind = line
                .split("kind = \"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .map(str::to_owned);
            header.clear();
            continue;
        }
        if !line.starts_with('|') {
            header.clear();
            continue;
        }
        let c = cells(line);
        if header.is_empty() {
            header = c;
            continue;
        }
        if c.iter().all(|x| x.chars().all(|ch| ch == '-')) {
            continue;
        }
        match header[0].as_str() {
            "key" => {
                let default = header
                    .iter()
                    .position(|h| h == "default")
                    .map_or_else(String::new, |i| c[i].clone());
                rows.push(Row {
                    kind: kind.clone(),
                    key: code(&c[0]).unwrap().to_owned(),
                    default,
                });
            }
            "kind" if header.last().map(String::as_str) == Some("parameters") => {
                let params: BTreeSet<String> = identifiers(c.last().unwrap()).into_iter().collect();
                for k in identifiers(&c[0]) {
                    kinds.push((k, params.clone()));
                }
            }
            _ => {}
        }
    }
    (rows, kinds)
}

/// The keys the parser accepts, each with its trajectory kind
/// (`trajectory.kind` itself belongs to none).
fn accepted() -> BTreeSet<(Option<String>, String)> {
    let mut keys = BTreeSet::new();
    for (kind, key) in schema().leaves() {
        let kind = kind.filter(|_| key != "trajectory.kind").map(str::to_owned);
        if key == "controller.scheme.block" {
            for k in BLOCK_KEYS {
                keys.insert((None, format!("{key}.{k}")));
            }
        }
        keys.insert((kind, key));
    }
    keys
}

#[test]
fn the_page_documents_exactly_the_keys_the_parser_accepts() {
    let (rows, _) = tables(&page());
    let documented: BTreeSet<(Option<String>, String)> = rows
        .iter()
        .map(|r| (r.kind.clone(), r.key.clone()))
        .collect();
    assert_eq!(documented.len(), rows.len(), "a key documented twice");
    let accepted = accepted();
    let undocumented: Vec<_> = accepted.difference(&documented).collect();
    assert!(
        undocumented.is_empty(),
        "accepted but not documented: {undocumented:?}"
    );
    // Beyond the leaves, the page may name a table or an array of tables.
    let unknown: Vec<_> = documented
        .difference(&accepted)
        .filter(|(kind, key)| {
            !schema()
                .find(key, kind.as_deref())
                .is_some_and(|n| matches!(n.shape, Shape::List(_) | Shape::Table(_)))
        })
        .collect();
    assert!(
        unknown.is_empty(),
        "documented but not accepted: {unknown:?}"
    );
}

#[test]
fn the_page_documents_every_block_kind_and_its_parameters() {
    let (_, kinds) = tables(&page());
    let documented: BTreeSet<&str> = kinds.iter().map(|(k, _)| k.as_str()).collect();
    let code: BTreeSet<&str> = KINDS.iter().copied().collect();
    assert_eq!(documented, code);
    for (kind, params) in &kinds {
        let code: BTreeSet<String> = params_of(kind).iter().map(|p| (*p).to_owned()).collect();
        assert_eq!(params, &code, "parameters of a {kind} block");
    }
}

/// A scenario of `kind` with every optional table on, to read defaults from.
fn with_every_table(kind: Option<&str>) -> quatcopter_scenario::Scenario {
    let trajectory = match kind {
        None | Some("hover") => "kind = \"hover\"\nposition = [0.0, 0.0, 2.0]",
        Some("circle") => "kind = \"circle\"\nradius = 3.0\naltitude = 2.0\nperiod = 60.0",
        Some("loop") => {
            "kind = \"loop\"\napproach_time = 1.0\nturn_end = 2.0\nrecovery = [0.0, 1.0, 3.0]"
        }
        Some("waypoints") => {
            "kind = \"waypoints\"\npoints = [{ time = 0.0, position = [0.0, 0.0, 2.0] }]"
        }
        Some(other) => panic!("{other}"),
    };
    let mut text = EXAMPLE.replace("kind = \"hover\"\nposition = [0.0, 0.0, 2.0]", trajectory);
    text.push_str(
        "\n[sensors]\n[sensors.position]\n[sensors.barometer]\n[sensors.magnetometer]\n\
         [wind]\n[wind.dryden]\nwind_speed_6m = 1.0\n\
         [[wind.gust]]\nstart = 0.0\nduration = 1.0\namplitude = [1.0, 0.0, 0.0]\n\
         [aero]\n[ground]\n[controller.limits]\n\
         [[disturbance]]\nkind = \"force\"\nstart = 0.0\nvalue = [0.0, 0.0, 0.0]\n\
         [contact]\n[downwash]\n[ranger]\n\
         [[obstacles]]\nshape = \"sphere\"\nradius = 1.0\nposition = [50.0, 50.0, 50.0]\n\
         [betaflight]\n\
         [vehicle.battery]\ncells = 1\ncapacity_mah = 250.0\ncell_resistance = 0.1\nmotor_efficiency = 0.5\n\
         [[fault]]\nkind = \"motor_stop\"\nmotor = 1\nat = 0.5\n",
    );
    if kind != Some("loop") {
        text.push_str("[mission]\n");
    }
    parse(&text, "defaults.toml").unwrap()
}

/// `a.b.c` with `[0]` after every array of tables on the way.
fn first_elements(key: &str, kind: Option<&str>) -> String {
    let mut path = String::new();
    let mut plain = String::new();
    for part in key.split('.') {
        if !path.is_empty() {
            path.push('.');
            plain.push('.');
        }
        path.push_str(part);
        plain.push_str(part);
        if schema().find(&plain, kind).is_some_and(
            |n| matches!(&n.shape, Shape::List(e) if matches!(e.shape, Shape::Table(_))),
        ) {
            path.push_str("[0]");
        }
    }
    path
}

fn same(doc: &Value, code: &Value) -> bool {
    let num = |v: &Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    match (doc, code) {
        (Value::Array(a), Value::Array(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same(x, y))
        }
        // A number for three axes is the same on each.
        (x, Value::Array(b)) if num(x).is_some() => b.iter().all(|y| same(x, y)),
        _ => match (num(doc), num(code)) {
            // Datasheet figures are written to 3 or more digits.
            (Some(x), Some(y)) => (x - y).abs() <= 1e-3 * x.abs().max(y.abs()),
            _ => doc == code,
        },
    }
}

#[test]
fn every_default_written_as_a_value_is_the_codes() {
    let (rows, _) = tables(&page());
    let mut checked = 0;
    for r in &rows {
        let Some(literal) = code(&r.default) else {
            continue;
        };
        let Ok(table) = toml::from_str::<toml::Table>(&format!("v = {literal}")) else {
            continue;
        };
        let doc = &table["v"];
        let s = with_every_table(r.kind.as_deref());
        let key = first_elements(&r.key, r.kind.as_deref());
        let value = s
            .get(&key)
            .unwrap_or_else(|e| panic!("{}: default `{literal}` not resolved: {e}", r.key));
        assert!(
            same(doc, &value),
            "{}: the page says {literal}, the code {value}",
            r.key
        );
        checked += 1;
    }
    assert!(checked >= 50, "only {checked} defaults checked");
}

#[test]
fn every_example_on_the_page_parses_and_the_minimal_one_is_the_crates() {
    let page = page();
    let mut blocks: Vec<(String, String)> = Vec::new();
    let mut open: Option<(String, String)> = None;
    for line in page.lines() {
        match (&mut open, line.strip_prefix("```")) {
            (None, Some(info)) => open = Some((info.trim().to_owned(), String::new())),
            (Some(_), Some(_)) => blocks.push(open.take().unwrap()),
            (Some((_, body)), None) => {
                body.push_str(line);
                body.push('\n');
            }
            (None, None) => {}
        }
    }
    let toml: Vec<&(String, String)> = blocks
        .iter()
        .filter(|(i, _)| i.starts_with("toml"))
        .collect();
    assert_eq!(
        toml[0].1, EXAMPLE,
        "the page's minimal scenario is quatcopter_scenario::EXAMPLE"
    );
    let (mut whole, mut sections) = (0, 0);
    for (info, body) in toml {
        let text = if info == "toml section" {
            sections += 1;
            format!("{EXAMPLE}\n{body}")
        } else {
            assert_eq!(info, "toml", "unknown block kind {info}");
            whole += 1;
            body.clone()
        };
        parse(&text, "example.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
    }
    // The minimal one, one per trajectory kind and the mission.
    assert!(
        whole >= 6 && sections >= 4,
        "{whole} examples, {sections} sections"
    );
    for kind in ["hover", "circle", "loop", "waypoints"] {
        assert!(
            page.contains(&format!("kind = \"{kind}\"\n")),
            "no {kind} example"
        );
    }
}

#[test]
fn the_limits_on_the_page_are_the_codes() {
    let page = page();
    let table: Vec<Vec<String>> = page
        .lines()
        .skip_while(|l| !l.starts_with("| what | default limit"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(cells)
        .collect();
    let number = |cell: &str| -> u64 {
        cell.chars()
            .take_while(|c| c.is_ascii_digit() || *c == ' ')
            .filter(char::is_ascii_digit)
            .collect::<String>()
            .parse()
            .unwrap()
    };
    let documented: Vec<u64> = table.iter().take(5).map(|r| number(&r[1])).collect();
    assert_eq!(
        documented,
        [
            Limits::TEXT_BYTES as u64,
            Limits::STEPS,
            Limits::LOG_ROWS,
            Limits::SCHEME_BLOCKS as u64,
            Limits::WAYPOINTS as u64,
        ]
    );
    assert!(page.contains(&format!(
        "within ±{}",
        quatcopter_scenario::number::short(MAX_MAGNITUDE)
    )));
}
