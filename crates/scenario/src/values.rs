//! Value forms shared by several sections.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A per-axis value: one number for all three axes, or `[x, y, z]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes(pub [f64; 3]);

impl<'de> Deserialize<'de> for Axes {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            One(f64),
            Three([f64; 3]),
        }
        match Form::deserialize(d) {
            Ok(Form::One(v)) => Ok(Axes([v; 3])),
            Ok(Form::Three(v)) => Ok(Axes(v)),
            Err(_) => Err(serde::de::Error::custom(
                "expected a number or an array of 3 numbers [x, y, z]",
            )),
        }
    }
}

impl Serialize for Axes {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let [x, y, z] = self.0;
        if x.to_bits() == y.to_bits() && y.to_bits() == z.to_bits() {
            s.serialize_f64(x)
        } else {
            self.0.serialize(s)
        }
    }
}
