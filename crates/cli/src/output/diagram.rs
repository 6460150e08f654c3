//! A scheme as text, as Graphviz DOT and as Mermaid (for Markdown).

use std::fmt::Write;

use quatcopter_core::scheme::{BlockView, Scheme};

/// The paper's equation a block kind implements, for labels.
fn equation(kind: &str) -> Option<&'static str> {
    Some(match kind {
        "position_control" => "eq. 9",
        "thrust_tilt" => "eqs. 10–12",
        "desired_attitude" => "eq. 7",
        "attitude_control" => "eq. 8",
        "mixer" => "eq. 3⁻¹",
        "actuator" => "eq. 13",
        _ => return None,
    })
}

fn label(b: &BlockView<'_>) -> String {
    let kind = b.block.kind_name();
    match equation(kind) {
        Some(eq) if b.name != kind => format!("{}\n{kind}, {eq}", b.name),
        Some(eq) => format!("{}\n{eq}", b.name),
        None if b.name == kind => b.name.to_owned(),
        None => format!("{}\n{kind}", b.name),
    }
}

/// The blocks worth drawing: all but the scheme inputs nothing reads.
fn drawn<'a>(blocks: &'a [BlockView<'a>]) -> Vec<&'a BlockView<'a>> {
    let read = |name: &str| {
        blocks.iter().any(|b| {
            b.inputs
                .iter()
                .any(|(_, s)| s.is_some_and(|(f, _)| f == name))
        })
    };
    blocks
        .iter()
        .filter(|b| !b.block.inputs().is_empty() || !b.outputs.is_empty() && read(b.name))
        .collect()
}

/// Every wire of the control path: `(from block, from port, to block, to
/// port)`. The output block's logged signals (all its inputs but
/// `voltages`) are left out of the drawings; [`text`] lists them.
fn wires<'a>(blocks: &'a [BlockView<'a>]) -> Vec<(&'a str, &'a str, &'a str, &'a str)> {
    blocks
        .iter()
        .flat_map(|b| {
            let output = b.block.kind_name() == "output";
            b.inputs
                .iter()
                .filter(move |(port, _)| !output || *port == "voltages")
                .filter_map(move |(port, s)| s.map(|(f, fp)| (f, fp, b.name, *port)))
        })
        .collect()
}

fn edge_label(from_port: &str, to_port: &str) -> String {
    if from_port == to_port {
        from_port.to_owned()
    } else {
        format!("{from_port} → {to_port}")
    }
}

/// The scheme as text: each block in evaluation order with its inputs
/// (and what feeds them) and its typed outputs.
#[must_use]
pub fn text(scheme: &Scheme) -> String {
    let blocks = scheme.blocks();
    let mut out = String::new();
    for (i, b) in blocks.iter().enumerate() {
        let kind = b.block.kind_name();
        let eq = equation(kind).map_or(String::new(), |e| format!(", {e}"));
        let _ = writeln!(out, "{:>2}. {} ({kind}{eq})", i + 1, b.name);
        for (port, s) in &b.inputs {
            match s {
                Some((f, fp)) => {
                    let _ = writeln!(out, "      in  {port:<16} ← {f}.{fp}");
                }
                None => {
                    let _ = writeln!(out, "      in  {port:<16} (not connected)");
                }
            }
        }
        for (port, ty) in &b.outputs {
            let _ = writeln!(out, "      out {port:<16} {ty}");
        }
    }
    out
}

fn dot_escape(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('"', "\\\"")
        .replace('\n', "\\n")
}

/// Graphviz DOT, left to right: `dot -Tsvg scheme.dot -o scheme.svg`.
#[must_use]
pub fn dot(scheme: &Scheme, title: &str) -> String {
    let blocks = scheme.blocks();
    let mut out = String::new();
    let _ = writeln!(out, "// {title}: drawn by `quatcopter scheme`");
    out.push_str("digraph scheme {\n  rankdir=LR;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=10];\n");
    for b in drawn(&blocks) {
        let shape = match b.block.kind_name() {
            "sensor" | "trajectory" | "clock" => ", shape=cds",
            "output" => ", shape=cds, style=\"\"",
            _ => "",
        };
        let _ = writeln!(
            out,
            "  \"{}\" [label=\"{}\"{shape}];",
            dot_escape(b.name),
            dot_escape(&label(b))
        );
    }
    for (f, fp, t, tp) in wires(&blocks) {
        let _ = writeln!(
            out,
            "  \"{}\" -> \"{}\" [label=\"{}\"];",
            dot_escape(f),
            dot_escape(t),
            dot_escape(&edge_label(fp, tp))
        );
    }
    out.push_str("}\n");
    out
}

/// A Mermaid node id: letters, digits and `_` only.
fn mermaid_id(name: &str) -> String {
    let id: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("b_{id}")
}

/// Mermaid `flowchart LR` source (without the Markdown fence).
#[must_use]
pub fn mermaid(scheme: &Scheme) -> String {
    let blocks = scheme.blocks();
    let mut out = String::from("flowchart LR\n");
    for b in drawn(&blocks) {
        let text = label(b).replace('\n', "<br/>").replace('"', "'");
        let (open, close) = match b.block.kind_name() {
            "sensor" | "trajectory" | "clock" | "output" => ("[/", "/]"),
            _ => ("[", "]"),
        };
        let _ = writeln!(out, "  {}{open}\"{text}\"{close}", mermaid_id(b.name));
    }
    for (f, fp, t, tp) in wires(&blocks) {
        let _ = writeln!(
            out,
            "  {} -->|\"{}\"| {}",
            mermaid_id(f),
            edge_label(fp, tp),
            mermaid_id(t)
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scheme() -> Scheme {
        let text = crate::builtin::get("paper-circle-scheme").unwrap();
        let s = quatcopter_scenario::parse(text, "paper-circle-scheme").unwrap();
        s.simulation().controller().scheme().unwrap().clone()
    }

    #[test]
    fn text_lists_blocks_in_order_with_their_wires() {
        let t = text(&scheme());
        let at = |s: &str| t.find(s).unwrap_or_else(|| panic!("{s} missing from\n{t}"));
        assert!(at("position (position_control, eq. 9)") < at("tilt (thrust_tilt, eqs. 10–12)"));
        assert!(at("tilt (thrust_tilt") < at("attitude (attitude_control, eq. 8)"));
        at("in  position_d       ← trajectory.position");
        at("out acceleration     vector3");
        at("out attitude         quaternion");
    }

    #[test]
    fn dot_and_mermaid_draw_every_wire_of_the_cascade() {
        let s = scheme();
        let d = dot(&s, "paper-circle-scheme");
        assert!(d.starts_with("// paper-circle-scheme"));
        assert!(
            d.contains("\"position\" -> \"tilt\" [label=\"acceleration\"];"),
            "{d}"
        );
        assert!(d.contains("\"mixer\" -> \"actuator\" [label=\"rotor_speeds → rotor_speeds_d\"];"));
        assert!(!d.contains("\"clock\""), "unused inputs are not drawn");
        let m = mermaid(&s);
        assert!(m.starts_with("flowchart LR\n"));
        assert!(m.contains("b_position -->|\"acceleration\"| b_tilt"), "{m}");
        assert!(m.contains("b_actuator -->|\"voltages\"| b_output"));
        let wires = m.lines().filter(|l| l.contains("-->")).count();
        let dot_wires = d.lines().filter(|l| l.contains("->")).count();
        assert_eq!(wires, dot_wires);
        // 4 + 2 + 3 + 4 + 2 + 2 inputs of the blocks and the voltages (the
        // output's 11 logged signals are not drawn).
        assert_eq!(wires, 18);
        assert!(!m.contains("thrust_d"));
    }
}
