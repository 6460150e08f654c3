//! STATUSTEXT: a text of any length as MAVLink's 50-byte chunks.
//!
//! A text that fits is one message with `id` 0; a longer one is cut
//! between characters into chunks that share a nonzero `id` and count up
//! in `chunk_seq`, and a text of whole chunks ends with an empty one (so a
//! reader knows it ended), as the message's definition says.

use mavlink::dialects::common::{MavSeverity, STATUSTEXT_DATA};

/// The STATUSTEXTs that say `text`; `id` marks a text of several chunks
/// (nonzero).
pub(crate) fn chunks(severity: MavSeverity, text: &str, id: u16) -> Vec<STATUSTEXT_DATA> {
    let mut parts: Vec<&[u8]> = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        let mut cut = rest.len().min(50);
        while !rest.is_char_boundary(cut) {
            cut -= 1;
        }
        let (c, r) = rest.split_at(cut);
        parts.push(c.as_bytes());
        rest = r;
    }
    if parts.is_empty() {
        parts.push(&[]);
    }
    let single = parts.len() == 1;
    let whole = !single && parts.last().is_some_and(|c| c.len() == 50);
    if whole {
        parts.push(&[]);
    }
    parts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mut t = [0u8; 50];
            t[..c.len()].copy_from_slice(c);
            STATUSTEXT_DATA {
                severity,
                text: t.into(),
                id: if single { 0 } else { id },
                chunk_seq: i as u8,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(c: &STATUSTEXT_DATA) -> String {
        let b: &[u8] = &c.text[..];
        let end = b.iter().position(|&x| x == 0).unwrap_or(b.len());
        String::from_utf8(b[..end].to_vec()).unwrap()
    }

    #[test]
    fn long_texts_are_cut_between_characters_and_end_with_an_empty_chunk() {
        let sev = MavSeverity::MAV_SEVERITY_INFO;
        let one = chunks(sev, "short", 7);
        assert_eq!(
            (one.len(), one[0].id, text(&one[0])),
            (1, 0, "short".into())
        );
        // 49 ASCII then a 2-byte character: the cut falls before it.
        let s = format!("{}é{}", "a".repeat(49), "b".repeat(10));
        let c = chunks(sev, &s, 3);
        assert_eq!(c.len(), 2);
        assert!(c.iter().all(|x| x.id == 3));
        assert_eq!(c.iter().map(text).collect::<String>(), s);
        // Exactly 100 bytes: two whole chunks, then an empty one.
        let c = chunks(sev, &"x".repeat(100), 9);
        assert_eq!(c.len(), 3);
        assert_eq!(text(&c[2]), "");
        assert_eq!(c[2].chunk_seq, 2);
    }
}
