//! How a serde struct's keys are read off: [`trace`] walks a
//! `Deserialize` impl with a tracing deserializer that records each field's
//! name, whether it is required and what kind of value it takes ([`Node`],
//! [`Shape`]). The format's own schema, traced from its top-level tables,
//! is [`crate::schema::schema`].

use std::fmt;

use serde::de::{self, DeserializeSeed, IntoDeserializer, MapAccess, SeqAccess, Visitor};

/// One key: what it takes and whether a file must give it.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// What value the key takes.
    pub shape: Shape,
    /// `false` for keys with a default (and for optional tables).
    pub required: bool,
}

/// What value a key takes.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A number (integer or float).
    Number,
    /// A whole number.
    Integer,
    /// `true` or `false`.
    Bool,
    /// A string.
    Text,
    /// One of these strings.
    Choice(&'static [&'static str]),
    /// An array of exactly this many elements.
    Array(usize, Box<Node>),
    /// An array of any length (an array of tables, `[[...]]`, when its
    /// element is a table).
    List(Box<Node>),
    /// A table with these keys.
    Table(Vec<(&'static str, Node)>),
    /// A table of free keys (a scheme's `inputs`, `output`, a block).
    Map,
    /// A value of a custom form, documented with its key (a number or
    /// `[x, y, z]`; `"follow"` or an angle).
    Any,
    /// A table whose keys depend on its `kind` (`[trajectory]`).
    Kinds(Vec<(&'static str, Vec<(&'static str, Node)>)>),
}

impl Node {
    fn new() -> Self {
        Self {
            shape: Shape::Any,
            required: true,
        }
    }

    /// The key at `path` (`vehicle.motor.idle_speed`; list elements are
    /// walked through, `[i]` indices ignored), with `kind` choosing among
    /// the `[trajectory]` kinds.
    #[must_use]
    pub fn find(&self, path: &str, kind: Option<&str>) -> Option<&Node> {
        let mut node = self;
        for part in path.split('.') {
            let name = part.split('[').next().unwrap_or(part);
            if name.is_empty() {
                continue;
            }
            node = node.element().child(name, kind)?;
        }
        Some(node)
    }

    /// Through lists to their element.
    fn element(&self) -> &Node {
        match &self.shape {
            Shape::List(e) if matches!(e.shape, Shape::Table(_) | Shape::Map) => e.element(),
            _ => self,
        }
    }

    fn child(&self, name: &str, kind: Option<&str>) -> Option<&Node> {
        match &self.shape {
            Shape::Table(fields) => fields.iter().find(|(n, _)| *n == name).map(|(_, n)| n),
            Shape::Kinds(kinds) => {
                if name == "kind" {
                    return Some(&KIND);
                }
                let fields = &kinds.iter().find(|(k, _)| Some(*k) == kind)?.1;
                fields.iter().find(|(n, _)| *n == name).map(|(_, n)| n)
            }
            _ => None,
        }
    }

    /// The keys of this table (for a `[trajectory]`, those of `kind`).
    #[must_use]
    pub fn keys(&self, kind: Option<&str>) -> Vec<&'static str> {
        match &self.element().shape {
            Shape::Table(fields) => fields.iter().map(|(n, _)| *n).collect(),
            Shape::Kinds(kinds) => {
                let mut keys = vec!["kind"];
                if let Some((_, fields)) = kinds.iter().find(|(k, _)| Some(*k) == kind) {
                    keys.extend(fields.iter().map(|(n, _)| *n));
                }
                keys
            }
            _ => Vec::new(),
        }
    }

    /// Every key below this one as `a.b.c` paths (list elements walked
    /// through), each with the trajectory kind it belongs to: tables'
    /// leaves, and free tables (`Map`) as one key each.
    #[must_use]
    pub fn leaves(&self) -> Vec<(Option<&'static str>, String)> {
        let mut out = Vec::new();
        self.collect("", None, &mut out);
        out
    }

    fn collect(
        &self,
        prefix: &str,
        kind: Option<&'static str>,
        out: &mut Vec<(Option<&'static str>, String)>,
    ) {
        let join = |n: &str| {
            if prefix.is_empty() {
                n.to_owned()
            } else {
                format!("{prefix}.{n}")
            }
        };
        match &self.element().shape {
            Shape::Table(fields) => {
                for (n, node) in fields {
                    node.collect(&join(n), kind, out);
                }
            }
            Shape::Kinds(kinds) => {
                for (k, fields) in kinds {
                    out.push((Some(k), join("kind")));
                    for (n, node) in fields {
                        node.collect(&join(n), Some(k), out);
                    }
                }
            }
            _ => out.push((kind, prefix.to_owned())),
        }
    }
}

static KIND: Node = Node {
    shape: Shape::Text,
    required: true,
};

impl Shape {
    /// In words, for messages: "a number", "an array of 3 numbers", ...
    #[must_use]
    pub fn describe(&self) -> String {
        match self {
            Self::Number => "a number".into(),
            Self::Integer => "a whole number".into(),
            Self::Bool => "true or false".into(),
            Self::Text => "a string in quotes".into(),
            Self::Choice(c) if c.len() <= 2 => quoted(c),
            Self::Choice(c) => format!("one of {}", quoted(c)),
            Self::Array(n, e) => match e.shape {
                Shape::Number => format!("an array of {n} numbers"),
                _ => format!("an array of {n} values"),
            },
            Self::List(e) => match e.shape {
                Shape::Table(_) | Shape::Map => "an array of tables".into(),
                Shape::Text => "an array of strings in quotes".into(),
                _ => "an array".into(),
            },
            Self::Table(_) | Self::Map | Self::Kinds(_) => "a table".into(),
            Self::Any => "a value".into(),
        }
    }
}

/// `"a", "b" or "c"`.
pub(crate) fn quoted(choices: &[&str]) -> String {
    let q: Vec<String> = choices.iter().map(|c| format!("\"{c}\"")).collect();
    match q.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// The keys of `T`'s `Deserialize` impl.
pub(crate) fn trace<'de, T: de::Deserialize<'de>>() -> Node {
    let mut node = Node::new();
    // An error leaves what was traced until then; every raw struct traces
    // whole (the schema tests check the keys).
    let _ = T::deserialize(Tracer { node: &mut node });
    node
}

/// The shape of a table's fields, for [`Shape::Kinds`].
pub(crate) fn fields_of<'de, T: de::Deserialize<'de>>() -> Vec<(&'static str, Node)> {
    match trace::<T>().shape {
        Shape::Table(f) => f,
        _ => Vec::new(),
    }
}

#[derive(Debug)]
struct TraceError(String);

impl fmt::Display for TraceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for TraceError {}
impl de::Error for TraceError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Self(msg.to_string())
    }
}

/// A deserializer that answers every request with a placeholder and
/// records what was requested.
struct Tracer<'a> {
    node: &'a mut Node,
}

macro_rules! leaf {
    ($($method:ident => $shape:expr, $visit:ident($($value:expr)?);)*) => {
        $(fn $method<V: Visitor<'de>>(self, v: V) -> Result<V::Value, TraceError> {
            self.node.shape = $shape;
            v.$visit($($value)?)
        })*
    };
}

impl<'de> de::Deserializer<'de> for Tracer<'_> {
    type Error = TraceError;

    leaf! {
        deserialize_any => Shape::Any, visit_f64(0.0);
        deserialize_bool => Shape::Bool, visit_bool(false);
        deserialize_i8 => Shape::Integer, visit_i64(0);
        deserialize_i16 => Shape::Integer, visit_i64(0);
        deserialize_i32 => Shape::Integer, visit_i64(0);
        deserialize_i64 => Shape::Integer, visit_i64(0);
        deserialize_u8 => Shape::Integer, visit_u64(0);
        deserialize_u16 => Shape::Integer, visit_u64(0);
        deserialize_u32 => Shape::Integer, visit_u64(0);
        deserialize_u64 => Shape::Integer, visit_u64(0);
        deserialize_f32 => Shape::Number, visit_f64(0.0);
        deserialize_f64 => Shape::Number, visit_f64(0.0);
        deserialize_char => Shape::Text, visit_char('a');
        deserialize_str => Shape::Text, visit_str("");
        deserialize_string => Shape::Text, visit_str("");
        deserialize_bytes => Shape::Any, visit_bytes(&[]);
        deserialize_byte_buf => Shape::Any, visit_bytes(&[]);
        deserialize_unit => Shape::Any, visit_unit();
        deserialize_identifier => Shape::Text, visit_str("");
        deserialize_ignored_any => Shape::Any, visit_unit();
    }

    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, TraceError> {
        self.node.required = false;
        v.visit_some(self)
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        v: V,
    ) -> Result<V::Value, TraceError> {
        v.visit_unit()
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        v: V,
    ) -> Result<V::Value, TraceError> {
        v.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, v: V) -> Result<V::Value, TraceError> {
        self.node.shape = Shape::List(Box::new(Node::new()));
        let Shape::List(element) = &mut self.node.shape else {
            unreachable!()
        };
        v.visit_seq(Elements {
            first: Some(element),
            remaining: 1,
            lenient: true,
        })
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, v: V) -> Result<V::Value, TraceError> {
        self.node.shape = Shape::Array(len, Box::new(Node::new()));
        let Shape::Array(_, element) = &mut self.node.shape else {
            unreachable!()
        };
        v.visit_seq(Elements {
            first: Some(element),
            remaining: len,
            lenient: false,
        })
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        len: usize,
        v: V,
    ) -> Result<V::Value, TraceError> {
        self.deserialize_tuple(len, v)
    }

    fn deserialize_map<V: Visitor<'de>>(self, v: V) -> Result<V::Value, TraceError> {
        self.node.shape = Shape::Map;
        v.visit_map(Fields {
            fields: Vec::new().into_iter(),
            value: None,
        })
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, TraceError> {
        self.node.shape = Shape::Table(fields.iter().map(|f| (*f, Node::new())).collect());
        let Shape::Table(nodes) = &mut self.node.shape else {
            unreachable!()
        };
        let fields: Vec<(&'static str, &mut Node)> =
            nodes.iter_mut().map(|(n, node)| (*n, node)).collect();
        v.visit_map(Fields {
            fields: fields.into_iter(),
            value: None,
        })
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        variants: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, TraceError> {
        self.node.shape = Shape::Choice(variants);
        v.visit_enum(UnitVariant(variants.first().copied().unwrap_or("")))
    }
}

/// The elements of an array: the first traced, the rest placeholders.
struct Elements<'a> {
    first: Option<&'a mut Node>,
    remaining: usize,
    /// For lists: an element that cannot be built from placeholders (a
    /// scheme block) ends the list instead of failing the trace.
    lenient: bool,
}

impl<'de> SeqAccess<'de> for Elements<'_> {
    type Error = TraceError;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, TraceError> {
        if self.remaining == 0 {
            return Ok(None);
        }
        self.remaining -= 1;
        let mut scratch = Node::new();
        let node = self.first.take().unwrap_or(&mut scratch);
        match seed.deserialize(Tracer { node }) {
            Ok(v) => Ok(Some(v)),
            Err(_) if self.lenient => Ok(None),
            Err(e) => Err(e),
        }
    }
}

/// A struct's fields, each traced.
struct Fields<'a> {
    fields: std::vec::IntoIter<(&'static str, &'a mut Node)>,
    value: Option<&'a mut Node>,
}

impl<'de> MapAccess<'de> for Fields<'_> {
    type Error = TraceError;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, TraceError> {
        let Some((name, node)) = self.fields.next() else {
            return Ok(None);
        };
        self.value = Some(node);
        seed.deserialize(name.into_deserializer()).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> Result<V::Value, TraceError> {
        let mut scratch = Node::new();
        let node = self.value.take().unwrap_or(&mut scratch);
        seed.deserialize(Tracer { node })
    }
}

/// The first variant of an enum of unit variants.
struct UnitVariant(&'static str);

impl<'de> de::EnumAccess<'de> for UnitVariant {
    type Error = TraceError;
    type Variant = Self;

    fn variant_seed<V: DeserializeSeed<'de>>(
        self,
        seed: V,
    ) -> Result<(V::Value, Self), TraceError> {
        let v = seed.deserialize(self.0.into_deserializer())?;
        Ok((v, self))
    }
}

impl<'de> de::VariantAccess<'de> for UnitVariant {
    type Error = TraceError;

    fn unit_variant(self) -> Result<(), TraceError> {
        Ok(())
    }
    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, _: T) -> Result<T::Value, TraceError> {
        Err(de::Error::custom("not a unit variant"))
    }
    fn tuple_variant<V: Visitor<'de>>(self, _: usize, _: V) -> Result<V::Value, TraceError> {
        Err(de::Error::custom("not a unit variant"))
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        _: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, TraceError> {
        Err(de::Error::custom("not a unit variant"))
    }
}
