//! The ULog encoder: PX4's log format, file format version 1, as PX4's
//! logger writes it (`docs/en/dev_log/ulog_file_format.md` of PX4-Autopilot).
//!
//! A file is a 16-byte header (`ULog` and the magic `0x01 0x12 0x35`, the
//! version byte `1`, the start time in µs), then messages, each a
//! little-endian `u16` size (of what follows the 3-byte message header), a
//! type byte and the payload:
//!
//! - definitions: `B` flag bits (first, 40 bytes: no flags set), `F` formats
//!   (`name:type field;type field;…`), `I` information (`key` as
//!   `type name`, then the value), `M` multi-part information, `P`
//!   parameters (`float` or `int32_t`);
//! - data: `A` subscriptions (a topic instance `multi_id` under a `msg_id`),
//!   then `D` data (`msg_id`, the fields packed as the format lays them out).
//!
//! A [`Layout`] lays out a message as PX4's uORB generator does
//! (`Tools/msg/px_generate_uorb_topic_helper.py`): the fields sorted by the
//! size of their element type, largest first (a stable sort, so `timestamp`
//! stays first), then `uint8_t[N] _padding0` to a multiple of 8 bytes. Like
//! PX4's logger, data messages leave that trailing padding out (the format
//! allows it).
//!
//! (Over 500 lines: the encoder is about 400, its byte-level tests the rest.)

use std::io::{self, Write};

/// The first 7 bytes of every ULog file.
pub const MAGIC: [u8; 7] = [b'U', b'L', b'o', b'g', 0x01, 0x12, 0x35];
/// The file format version PX4 writes.
pub const VERSION: u8 = 1;

/// A basic type of a ULog field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scalar {
    /// `int8_t`.
    I8,
    /// `uint8_t`.
    U8,
    /// `int16_t`.
    I16,
    /// `uint16_t`.
    U16,
    /// `int32_t`.
    I32,
    /// `uint32_t`.
    U32,
    /// `int64_t`.
    I64,
    /// `uint64_t`.
    U64,
    /// `float`.
    F32,
    /// `double`.
    F64,
    /// `bool`.
    Bool,
    /// `char`.
    Char,
}

impl Scalar {
    /// A type of PX4's `.msg` files (`float32`, `uint8`, …).
    #[must_use]
    pub fn from_msg(name: &str) -> Option<Self> {
        Some(match name {
            "int8" => Self::I8,
            "uint8" => Self::U8,
            "int16" => Self::I16,
            "uint16" => Self::U16,
            "int32" => Self::I32,
            "uint32" => Self::U32,
            "int64" => Self::I64,
            "uint64" => Self::U64,
            "float32" => Self::F32,
            "float64" => Self::F64,
            "bool" => Self::Bool,
            "char" => Self::Char,
            _ => return None,
        })
    }

    /// The C name ULog formats use.
    #[must_use]
    pub fn c_name(self) -> &'static str {
        match self {
            Self::I8 => "int8_t",
            Self::U8 => "uint8_t",
            Self::I16 => "int16_t",
            Self::U16 => "uint16_t",
            Self::I32 => "int32_t",
            Self::U32 => "uint32_t",
            Self::I64 => "int64_t",
            Self::U64 => "uint64_t",
            Self::F32 => "float",
            Self::F64 => "double",
            Self::Bool => "bool",
            Self::Char => "char",
        }
    }

    /// Bytes.
    #[must_use]
    pub fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 | Self::Bool | Self::Char => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::I64 | Self::U64 | Self::F64 => 8,
        }
    }
}

/// One field of a laid-out message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    /// Its name.
    pub name: String,
    /// Its element type.
    pub scalar: Scalar,
    /// Elements (`None`: a plain value, not an array).
    pub len: Option<usize>,
    /// Bytes from the start of the message's data.
    pub offset: usize,
}

impl Field {
    fn bytes(&self) -> usize {
        self.scalar.size() * self.len.unwrap_or(1)
    }
}

/// A field's place in a message, to write its value ([`Record`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Slot {
    offset: usize,
    scalar: Scalar,
    len: usize,
}

/// A message laid out as PX4 lays it out: its fields in order, with their
/// offsets, and the trailing padding.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    name: String,
    fields: Vec<Field>,
    padding: usize,
}

/// Why a message definition cannot be laid out.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("message `{message}`: field `{field}` has type `{ty}`, not one of ULog's basic types")]
pub struct DefinitionError {
    message: String,
    field: String,
    ty: String,
}

impl Layout {
    /// Lays out the message `name` from its fields as a `.msg` file lists
    /// them, `(type, name)` with the `.msg` types (`float32[4]`, `uint64`).
    ///
    /// # Errors
    /// A type that is not a basic one (nested messages are not needed here).
    ///
    /// ```
    /// use quatcopter_files::formats::ulog::Layout;
    /// let l = Layout::new("vehicle_attitude", &[
    ///     ("uint64", "timestamp"), ("uint64", "timestamp_sample"),
    ///     ("float32[4]", "q"), ("float32[4]", "delta_q_reset"),
    ///     ("uint8", "quat_reset_counter"),
    /// ]).unwrap();
    /// assert_eq!(
    ///     l.format(),
    ///     "vehicle_attitude:uint64_t timestamp;uint64_t timestamp_sample;float[4] q;\
    ///      float[4] delta_q_reset;uint8_t quat_reset_counter;uint8_t[7] _padding0;"
    /// );
    /// assert_eq!(l.logged_size(), 49); // 56 with the padding PX4 leaves out
    /// ```
    pub fn new(name: &str, fields: &[(&str, &str)]) -> Result<Self, DefinitionError> {
        let mut parsed = Vec::with_capacity(fields.len());
        for (ty, field) in fields {
            let fail = || DefinitionError {
                message: name.to_owned(),
                field: (*field).to_owned(),
                ty: (*ty).to_owned(),
            };
            let (base, len) = match ty.split_once('[') {
                Some((base, rest)) => {
                    let n = rest
                        .strip_suffix(']')
                        .and_then(|n| n.parse::<usize>().ok())
                        .ok_or_else(fail)?;
                    (base, Some(n))
                }
                None => (*ty, None),
            };
            let scalar = Scalar::from_msg(base).ok_or_else(fail)?;
            parsed.push(Field {
                name: (*field).to_owned(),
                scalar,
                len,
                offset: 0,
            });
        }
        // Stable: fields of one size keep the .msg order.
        parsed.sort_by_key(|f| std::cmp::Reverse(f.scalar.size()));
        let mut offset = 0;
        for f in &mut parsed {
            f.offset = offset;
            offset += f.bytes();
        }
        let padding = (8 - offset % 8) % 8;
        Ok(Self {
            name: name.to_owned(),
            fields: parsed,
            padding,
        })
    }

    /// The topic's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The fields in their order in the data.
    #[must_use]
    pub fn fields(&self) -> &[Field] {
        &self.fields
    }

    /// The `F` message's text: `name:type field;…;` with the padding.
    #[must_use]
    pub fn format(&self) -> String {
        let mut s = format!("{}:", self.name);
        for f in &self.fields {
            match f.len {
                Some(n) => s.push_str(&format!("{}[{n}] {};", f.scalar.c_name(), f.name)),
                None => s.push_str(&format!("{} {};", f.scalar.c_name(), f.name)),
            }
        }
        if self.padding > 0 {
            s.push_str(&format!("uint8_t[{}] _padding0;", self.padding));
        }
        s
    }

    /// Bytes of a data message's payload after its `msg_id`: the fields
    /// without the trailing padding.
    #[must_use]
    pub fn logged_size(&self) -> usize {
        self.fields.last().map_or(0, |f| f.offset + f.bytes())
    }

    /// Where field `name` is, or `None` if the message has no such field.
    #[must_use]
    pub fn slot(&self, name: &str) -> Option<Slot> {
        self.fields.iter().find(|f| f.name == name).map(|f| Slot {
            offset: f.offset,
            scalar: f.scalar,
            len: f.len.unwrap_or(1),
        })
    }

    /// A message of this layout with every field zero.
    #[must_use]
    pub fn record(&self) -> Record {
        Record {
            bytes: vec![0; self.logged_size()],
        }
    }
}

/// A value for a field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldValue {
    /// Any float or integer field: converted to the field's type (floats
    /// rounded to the nearest `float`, a NaN written as the quiet NaN, integers
    /// rounded and saturated; a bool is `x != 0`).
    Number(f64),
    /// A `uint64_t` or `int64_t` field exactly (timestamps).
    U64(u64),
}

/// One data message's payload, filled field by field.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Record {
    bytes: Vec<u8>,
}

impl Record {
    /// Sets element `index` of the field at `slot` (0 for a plain field);
    /// an index past the array is ignored.
    pub fn set_at(&mut self, slot: Slot, index: usize, value: FieldValue) {
        if index >= slot.len {
            return;
        }
        let at = slot.offset + index * slot.scalar.size();
        let out = &mut self.bytes[at..at + slot.scalar.size()];
        let x = match value {
            FieldValue::U64(v) => {
                match slot.scalar {
                    Scalar::U64 | Scalar::I64 => out.copy_from_slice(&v.to_le_bytes()),
                    _ => self.set_at(slot, index, FieldValue::Number(v as f64)),
                }
                return;
            }
            FieldValue::Number(x) => x,
        };
        // `as` saturates and sends NaN to 0 for the integer types.
        let r = x.round();
        match slot.scalar {
            Scalar::F32 => {
                let f = if x.is_nan() { f32::NAN } else { x as f32 };
                out.copy_from_slice(&f.to_le_bytes());
            }
            Scalar::F64 => {
                let f = if x.is_nan() { f64::NAN } else { x };
                out.copy_from_slice(&f.to_le_bytes());
            }
            Scalar::I8 => out.copy_from_slice(&(r as i8).to_le_bytes()),
            Scalar::U8 | Scalar::Char => out.copy_from_slice(&(r as u8).to_le_bytes()),
            Scalar::I16 => out.copy_from_slice(&(r as i16).to_le_bytes()),
            Scalar::U16 => out.copy_from_slice(&(r as u16).to_le_bytes()),
            Scalar::I32 => out.copy_from_slice(&(r as i32).to_le_bytes()),
            Scalar::U32 => out.copy_from_slice(&(r as u32).to_le_bytes()),
            Scalar::I64 => out.copy_from_slice(&(r as i64).to_le_bytes()),
            Scalar::U64 => out.copy_from_slice(&(r as u64).to_le_bytes()),
            Scalar::Bool => out[0] = u8::from(x != 0.0 && !x.is_nan()),
        }
    }

    /// Sets the field at `slot` (its first element for an array).
    pub fn set(&mut self, slot: Slot, value: FieldValue) {
        self.set_at(slot, 0, value);
    }

    /// Sets the elements of the array at `slot` from `values`.
    pub fn set_all(&mut self, slot: Slot, values: &[f64]) {
        for (i, v) in values.iter().enumerate() {
            self.set_at(slot, i, FieldValue::Number(*v));
        }
    }

    /// The payload.
    #[must_use]
    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }
}

/// A message too long for ULog's 16-bit size.
fn too_long(what: &str, len: usize) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!(
            "a ULog {what} message of {len} bytes is longer than the format's {} bytes",
            u16::MAX
        ),
    )
}

/// Writes ULog messages, in order, into any writer.
///
/// ```
/// use quatcopter_files::formats::ulog::{Layout, UlogWriter, FieldValue};
/// let layout = Layout::new("t", &[("uint64", "timestamp"), ("float32", "x")]).unwrap();
/// let mut w = UlogWriter::new(Vec::new(), 0).unwrap();
/// w.info("sys_name", "quatcopter").unwrap();
/// w.format(&layout).unwrap();
/// w.add_logged(0, 0, "t").unwrap();
/// let mut r = layout.record();
/// r.set(layout.slot("timestamp").unwrap(), FieldValue::U64(10));
/// r.set(layout.slot("x").unwrap(), FieldValue::Number(1.5));
/// w.data(0, &r).unwrap();
/// let bytes = w.finish().unwrap();
/// assert_eq!(&bytes[..8], b"ULog\x01\x12\x35\x01");
/// // The last message: size 2 + 12, type 'D', msg_id 0, the fields.
/// let tail = &bytes[bytes.len() - 17..];
/// assert_eq!(&tail[..5], &[14, 0, b'D', 0, 0]);
/// assert_eq!(&tail[13..], &1.5f32.to_le_bytes());
/// ```
pub struct UlogWriter<W: Write> {
    out: W,
    message: Vec<u8>,
}

impl<W: Write> UlogWriter<W> {
    /// Writes the header (logging started at `start_us`, µs) and the flag
    /// bits (none set: no appended data, no default parameters).
    ///
    /// # Errors
    /// The writer's.
    pub fn new(mut out: W, start_us: u64) -> io::Result<Self> {
        out.write_all(&MAGIC)?;
        out.write_all(&[VERSION])?;
        out.write_all(&start_us.to_le_bytes())?;
        let mut w = Self {
            out,
            message: Vec::with_capacity(512),
        };
        w.message.clear();
        w.message.extend_from_slice(&[0; 16]); // compat, incompat flags
        w.message.extend_from_slice(&[0; 24]); // appended offsets
        w.emit(b'B', "flag bits")?;
        Ok(w)
    }

    fn emit(&mut self, kind: u8, what: &str) -> io::Result<()> {
        let len =
            u16::try_from(self.message.len()).map_err(|_| too_long(what, self.message.len()))?;
        self.out.write_all(&len.to_le_bytes())?;
        self.out.write_all(&[kind])?;
        self.out.write_all(&self.message)
    }

    /// A key `type name` and its value bytes (`I`, `P`; `M` after its flag).
    fn key_value(&mut self, kind: u8, prefix: &[u8], key: &str, value: &[u8]) -> io::Result<()> {
        let key_len = u8::try_from(key.len()).map_err(|_| too_long("key", key.len()))?;
        self.message.clear();
        self.message.extend_from_slice(prefix);
        self.message.push(key_len);
        self.message.extend_from_slice(key.as_bytes());
        self.message.extend_from_slice(value);
        self.emit(kind, "information")
    }

    /// An `I` information message with a text value (`char[len] key`).
    ///
    /// # Errors
    /// The writer's; a key over 255 bytes or a message over 65 535.
    pub fn info(&mut self, key: &str, value: &str) -> io::Result<()> {
        let key = format!("char[{}] {key}", value.len());
        self.key_value(b'I', &[], &key, value.as_bytes())
    }

    /// An `I` information message with a `uint32_t` value.
    ///
    /// # Errors
    /// As [`UlogWriter::info`].
    pub fn info_u32(&mut self, key: &str, value: u32) -> io::Result<()> {
        self.key_value(b'I', &[], &format!("uint32_t {key}"), &value.to_le_bytes())
    }

    /// An `I` information message with a `uint64_t` value.
    ///
    /// # Errors
    /// As [`UlogWriter::info`].
    pub fn info_u64(&mut self, key: &str, value: u64) -> io::Result<()> {
        self.key_value(b'I', &[], &format!("uint64_t {key}"), &value.to_le_bytes())
    }

    /// A text of any length as `M` multi-information messages: parts of at
    /// most 60 000 bytes (split at character boundaries), all but the first
    /// marked as continued.
    ///
    /// # Errors
    /// As [`UlogWriter::info`].
    pub fn info_multiple(&mut self, key: &str, value: &str) -> io::Result<()> {
        let mut rest = value;
        let mut first = true;
        loop {
            let mut cut = rest.len().min(60_000);
            while !rest.is_char_boundary(cut) {
                cut -= 1;
            }
            let (part, tail) = rest.split_at(cut);
            let k = format!("char[{}] {key}", part.len());
            self.key_value(b'M', &[u8::from(!first)], &k, part.as_bytes())?;
            first = false;
            rest = tail;
            if rest.is_empty() {
                return Ok(());
            }
        }
    }

    /// A `float` parameter.
    ///
    /// # Errors
    /// As [`UlogWriter::info`].
    pub fn parameter_f32(&mut self, name: &str, value: f32) -> io::Result<()> {
        self.key_value(b'P', &[], &format!("float {name}"), &value.to_le_bytes())
    }

    /// An `int32_t` parameter.
    ///
    /// # Errors
    /// As [`UlogWriter::info`].
    pub fn parameter_i32(&mut self, name: &str, value: i32) -> io::Result<()> {
        self.key_value(b'P', &[], &format!("int32_t {name}"), &value.to_le_bytes())
    }

    /// The `F` format message of `layout`.
    ///
    /// # Errors
    /// The writer's; a format over 65 535 bytes.
    pub fn format(&mut self, layout: &Layout) -> io::Result<()> {
        self.message.clear();
        self.message.extend_from_slice(layout.format().as_bytes());
        self.emit(b'F', "format")
    }

    /// An `A` subscription: instance `multi_id` of topic `name` is logged as
    /// `msg_id`.
    ///
    /// # Errors
    /// The writer's.
    pub fn add_logged(&mut self, multi_id: u8, msg_id: u16, name: &str) -> io::Result<()> {
        self.message.clear();
        self.message.push(multi_id);
        self.message.extend_from_slice(&msg_id.to_le_bytes());
        self.message.extend_from_slice(name.as_bytes());
        self.emit(b'A', "subscription")
    }

    /// A `D` data message of subscription `msg_id`.
    ///
    /// # Errors
    /// The writer's.
    pub fn data(&mut self, msg_id: u16, record: &Record) -> io::Result<()> {
        self.message.clear();
        self.message.extend_from_slice(&msg_id.to_le_bytes());
        self.message.extend_from_slice(record.bytes());
        self.emit(b'D', "data")
    }

    /// The writer, flushed.
    ///
    /// # Errors
    /// The writer's.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_sort_by_element_size_and_keep_their_order() {
        let l = Layout::new(
            "m",
            &[
                ("uint64", "timestamp"),
                ("bool", "a"),
                ("float32[2]", "b"),
                ("uint16", "c"),
                ("float64", "d"),
                ("float32", "e"),
            ],
        )
        .unwrap();
        let names: Vec<&str> = l.fields().iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["timestamp", "d", "b", "e", "c", "a"]);
        let offsets: Vec<usize> = l.fields().iter().map(|f| f.offset).collect();
        assert_eq!(offsets, [0, 8, 16, 24, 28, 30]);
        assert_eq!(l.logged_size(), 31);
        assert!(l.format().ends_with("bool a;uint8_t[1] _padding0;"));
    }

    #[test]
    fn no_padding_on_a_multiple_of_eight() {
        let l = Layout::new("m", &[("uint64", "timestamp"), ("float32[2]", "x")]).unwrap();
        assert_eq!(l.format(), "m:uint64_t timestamp;float[2] x;");
        assert_eq!(l.logged_size(), 16);
    }

    #[test]
    fn an_unknown_type_is_named() {
        let e = Layout::new("m", &[("Vector3", "v")]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "message `m`: field `v` has type `Vector3`, not one of ULog's basic types"
        );
        assert!(Layout::new("m", &[("float32[x]", "v")]).is_err());
    }

    #[test]
    fn values_convert_to_the_field_type() {
        let l = Layout::new(
            "m",
            &[
                ("uint64", "timestamp"),
                ("float32", "f"),
                ("uint8", "u"),
                ("bool", "b"),
                ("int32", "i"),
                ("float32[3]", "v"),
            ],
        )
        .unwrap();
        let mut r = l.record();
        r.set(l.slot("timestamp").unwrap(), FieldValue::U64(u64::MAX));
        r.set(l.slot("f").unwrap(), FieldValue::Number(f64::from(-0.0f32)));
        r.set(l.slot("u").unwrap(), FieldValue::Number(300.0));
        r.set(l.slot("b").unwrap(), FieldValue::Number(2.0));
        r.set(l.slot("i").unwrap(), FieldValue::Number(-7.6));
        r.set_all(l.slot("v").unwrap(), &[1.0, f64::NAN, 3.0, 4.0]);
        let b = r.bytes();
        assert_eq!(&b[0..8], &u64::MAX.to_le_bytes());
        let f = |at: usize| f32::from_le_bytes(b[at..at + 4].try_into().unwrap());
        assert_eq!(f(8).to_bits(), (-0.0f32).to_bits());
        assert_eq!(i32::from_le_bytes(b[12..16].try_into().unwrap()), -8);
        assert_eq!(f(16), 1.0);
        assert_eq!(f(20).to_bits(), f32::NAN.to_bits());
        assert_eq!(f(24), 3.0);
        assert_eq!(b[28], 255, "saturated");
        assert_eq!(b[29], 1);
        assert_eq!(b.len(), 30);
    }

    #[test]
    fn messages_are_framed_with_their_size_and_type() {
        let mut w = UlogWriter::new(Vec::new(), 7).unwrap();
        w.info("sys_name", "quatcopter").unwrap();
        w.parameter_f32("vehicle/mass", 1.5).unwrap();
        let bytes = w.finish().unwrap();
        assert_eq!(&bytes[8..16], &7u64.to_le_bytes());
        // Flag bits: 40 bytes.
        assert_eq!(&bytes[16..19], &[40, 0, b'B']);
        let info = &bytes[59..];
        let key = b"char[10] sys_name";
        assert_eq!(info[2], b'I');
        assert_eq!(
            usize::from(u16::from_le_bytes([info[0], info[1]])),
            1 + key.len() + 10
        );
        assert_eq!(usize::from(info[3]), key.len());
        assert_eq!(&info[4..4 + key.len()], key);
        assert_eq!(&info[4 + key.len()..4 + key.len() + 10], b"quatcopter");
    }

    #[test]
    fn long_text_is_split_into_continued_parts() {
        let text = "é".repeat(40_000); // 80 000 bytes
        let mut w = UlogWriter::new(Vec::new(), 0).unwrap();
        w.info_multiple("scenario_toml", &text).unwrap();
        let bytes = w.finish().unwrap();
        let mut at = 16 + 43;
        let mut parts = Vec::new();
        while at < bytes.len() {
            let size = usize::from(u16::from_le_bytes([bytes[at], bytes[at + 1]]));
            assert_eq!(bytes[at + 2], b'M');
            let body = &bytes[at + 3..at + 3 + size];
            let key_len = usize::from(body[1]);
            parts.push((body[0], body[2 + key_len..].to_vec()));
            at += 3 + size;
        }
        assert_eq!(parts.len(), 2);
        assert_eq!((parts[0].0, parts[1].0), (0, 1));
        let joined: Vec<u8> = parts.into_iter().flat_map(|p| p.1).collect();
        assert_eq!(String::from_utf8(joined).unwrap(), text);
    }

    #[test]
    fn an_overlong_key_is_an_error_not_a_panic() {
        let mut w = UlogWriter::new(Vec::new(), 0).unwrap();
        let e = w.parameter_i32(&"k".repeat(300), 1).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
    }
}
