//! `log.csv` written to a writer and kept in memory hold the same values.

use quatcopter_core::sim::Sample;
use quatcopter_files::log::{LogColumns, LogWriter, columns};

/// The loop has empty fields (no desired position while the attitude
/// schedule flies); a second of it covers the approach and the turn.
#[test]
fn columns_in_memory_equal_the_csv_bit_for_bit() {
    let text = quatcopter_files::builtin::get("paper-loop")
        .unwrap()
        .replace("duration = 30.0", "duration = 2.5");
    let s = quatcopter_scenario::parse(&text, "paper-loop").unwrap();
    let names = columns(s.simulation());
    let mut kept = LogColumns::new(names.clone());
    let mut csv = LogWriter::new(Vec::new(), &names).unwrap();
    s.simulation().run(s.initial(), &mut |x: &Sample<'_>| {
        kept.push(x);
        csv.write(x);
    });
    let (bytes, rows) = csv.finish().unwrap();
    let text = String::from_utf8(bytes).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, kept.names());
    assert_eq!(rows, 251);
    assert_eq!(kept.rows(), 251);
    let mut empty = 0;
    for (i, line) in lines.enumerate() {
        for (name, field) in header.iter().zip(line.split(',')) {
            let v = kept.column(name).unwrap()[i];
            if field.is_empty() {
                assert!(v.is_nan(), "row {i} {name}: empty field kept as {v}");
                empty += 1;
            } else {
                let f: f64 = field.parse().unwrap();
                assert_eq!(f.to_bits(), v.to_bits(), "row {i} {name}: {field} vs {v}");
            }
        }
    }
    // x_d, y_d, z_d, vx_d, vy_d, vz_d empty over the approach and the turn.
    assert!(empty > 6 * 190, "{empty} empty fields");
}
