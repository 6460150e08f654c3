//! Reading `log.csv`: columns by name, one `Option<f64>` per cell.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use crate::error::PlotError;

/// Columns without which no figure can be drawn.
pub const REQUIRED_COLUMNS: [&str; 8] = ["t", "x", "y", "z", "qw", "qx", "qy", "qz"];

/// A run's log, held column by column.
///
/// Every column of the header is kept, known or not, so later columns
/// (`wind_x`, probes, ...) are available by name. An empty field is `None`.
/// Non-finite numbers (`NaN`, `inf`, as a diverged run may write) are kept
/// as read; the figures treat them as gaps.
#[derive(Debug, Clone)]
pub struct Log {
    path: PathBuf,
    names: Vec<String>,
    index: HashMap<String, usize>,
    columns: Vec<Vec<Option<f64>>>,
    time: Vec<f64>,
}

/// Reads `log.csv` (or any CSV with the same header conventions).
pub fn read_log(path: &Path) -> Result<Log, PlotError> {
    let file = File::open(path).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    Log::from_reader(BufReader::new(file), path)
}

impl Log {
    /// Parses CSV from `reader`; `path` is only used to name the source in errors.
    pub fn from_reader<R: Read>(reader: R, path: &Path) -> Result<Log, PlotError> {
        let csv_err = |e: csv::Error| {
            let line = e.position().map_or(0, |p| p.line());
            match e.into_kind() {
                csv::ErrorKind::Io(source) => PlotError::Io {
                    path: path.to_path_buf(),
                    source,
                },
                kind => PlotError::Csv {
                    path: path.to_path_buf(),
                    line,
                    message: csv_kind_message(&kind),
                },
            }
        };
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_reader(reader);
        let names: Vec<String> = rdr
            .headers()
            .map_err(csv_err)?
            .iter()
            .map(str::to_owned)
            .collect();
        let mut index = HashMap::with_capacity(names.len());
        for (i, n) in names.iter().enumerate() {
            // The first of duplicated names wins.
            index.entry(n.clone()).or_insert(i);
        }
        for req in REQUIRED_COLUMNS {
            if !index.contains_key(req) {
                return Err(PlotError::MissingColumn {
                    path: path.to_path_buf(),
                    column: req.to_owned(),
                });
            }
        }
        let t_col = index["t"];
        let mut columns: Vec<Vec<Option<f64>>> = vec![Vec::new(); names.len()];
        let mut time = Vec::new();
        let mut record = csv::StringRecord::new();
        while rdr.read_record(&mut record).map_err(csv_err)? {
            let line = record.position().map_or(0, |p| p.line());
            for (i, field) in record.iter().enumerate() {
                let value = if field.is_empty() {
                    None
                } else {
                    Some(field.parse::<f64>().map_err(|_| PlotError::BadNumber {
                        path: path.to_path_buf(),
                        line,
                        column: names[i].clone(),
                        value: field.to_owned(),
                    })?)
                };
                columns[i].push(value);
            }
            match columns[t_col].last().copied().flatten() {
                Some(t) if t.is_finite() => time.push(t),
                _ => {
                    return Err(PlotError::MissingValue {
                        path: path.to_path_buf(),
                        line,
                        column: "t".to_owned(),
                    });
                }
            }
        }
        if time.is_empty() {
            return Err(PlotError::NoRows {
                path: path.to_path_buf(),
            });
        }
        Ok(Log {
            path: path.to_path_buf(),
            names,
            index,
            columns,
            time,
        })
    }

    /// The file the log was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Number of rows (samples).
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are no rows (never true for a log [`read_log`] returns).
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The column names in header order.
    pub fn column_names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    /// Whether the header has this column.
    pub fn has(&self, name: &str) -> bool {
        self.index.contains_key(name)
    }

    /// The column's cells, `None` where the field was empty.
    pub fn column(&self, name: &str) -> Option<&[Option<f64>]> {
        self.index.get(name).map(|&i| self.columns[i].as_slice())
    }

    /// The `t` column (always present and finite).
    pub fn time(&self) -> &[f64] {
        &self.time
    }
}

fn csv_kind_message(kind: &csv::ErrorKind) -> String {
    match kind {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} fields where the header has {expected_len}"),
        csv::ErrorKind::Utf8 { err, .. } => format!("invalid UTF-8 in field {}", err.field() + 1),
        other => format!("{other:?}"),
    }
}
