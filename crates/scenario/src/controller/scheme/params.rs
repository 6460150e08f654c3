//! Reading one block's parameters, with the key of each in errors.

use std::collections::BTreeSet;

use quatcopter_core::scheme::{PortType, Value};
use toml::Value as Toml;

/// A parameter problem: the parameter's name (or `None` for the block as a
/// whole) and what is wrong.
pub(crate) type ParamIssue = (Option<String>, String);

/// The parameters of one block, read one by one; [`Params::finish`]
/// rejects any left unread.
pub(crate) struct Params<'a> {
    table: &'a toml::Table,
    kind: &'a str,
    /// The parameters the kind takes (`kinds::params_of`).
    listed: &'static [&'static str],
    used: BTreeSet<&'static str>,
}

fn issue(name: &str, message: impl Into<String>) -> ParamIssue {
    (Some(name.to_owned()), message.into())
}

fn number(v: &Toml) -> Option<f64> {
    match v {
        Toml::Float(f) => Some(*f),
        Toml::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl<'a> Params<'a> {
    /// The parameters `table` of a block of `kind`, which takes `listed`.
    pub(crate) fn new(
        table: &'a toml::Table,
        kind: &'a str,
        listed: &'static [&'static str],
    ) -> Self {
        Self {
            table,
            kind,
            listed,
            used: BTreeSet::new(),
        }
    }

    fn get(&mut self, name: &'static str) -> Option<&'a Toml> {
        self.used.insert(name);
        self.table.get(name)
    }

    /// A finite number, `default` when absent (`None`: required).
    pub(crate) fn f64(
        &mut self,
        name: &'static str,
        default: Option<f64>,
    ) -> Result<f64, ParamIssue> {
        match self.get(name) {
            None => default.ok_or_else(|| {
                (
                    None,
                    format!("missing parameter `{name}` of a {} block", self.kind),
                )
            }),
            Some(v) => match number(v) {
                Some(x) if x.is_finite() => Ok(x),
                Some(x) => Err(issue(name, format!("must be finite, got {x}"))),
                None => Err(issue(name, "must be a number")),
            },
        }
    }

    /// A number that is finite and > 0.
    pub(crate) fn positive(
        &mut self,
        name: &'static str,
        default: Option<f64>,
    ) -> Result<f64, ParamIssue> {
        let v = self.f64(name, default)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(issue(name, format!("must be a finite number > 0, got {v}")))
        }
    }

    /// A limit: a number, `±inf` allowed, `default` when absent.
    pub(crate) fn limit(&mut self, name: &'static str, default: f64) -> Result<f64, ParamIssue> {
        match self.get(name) {
            None => Ok(default),
            Some(v) => match number(v) {
                Some(x) if !x.is_nan() => Ok(x),
                _ => Err(issue(name, "must be a number (inf allowed)")),
            },
        }
    }

    /// A per-axis gain: one number for the three axes, or `[x, y, z]`,
    /// each finite and > 0.
    pub(crate) fn axes(&mut self, name: &'static str) -> Result<[f64; 3], ParamIssue> {
        let v = self.get(name).ok_or_else(|| {
            (
                None,
                format!("missing parameter `{name}` of a {} block", self.kind),
            )
        })?;
        let values = match v {
            Toml::Array(a) if a.len() == 3 => {
                let n: Option<Vec<f64>> = a.iter().map(number).collect();
                n.map(|n| [n[0], n[1], n[2]])
            }
            other => number(other).map(|x| [x; 3]),
        }
        .ok_or_else(|| issue(name, "expected a number or an array of 3 numbers [x, y, z]"))?;
        if values.iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(values)
        } else {
            Err(issue(
                name,
                format!("gains must be finite numbers > 0, got {values:?}"),
            ))
        }
    }

    /// A boolean, `default` when absent.
    pub(crate) fn bool(&mut self, name: &'static str, default: bool) -> Result<bool, ParamIssue> {
        match self.get(name) {
            None => Ok(default),
            Some(Toml::Boolean(b)) => Ok(*b),
            Some(_) => Err(issue(name, "must be true or false")),
        }
    }

    /// One of `choices`, `choices[0]` when absent.
    pub(crate) fn choice(
        &mut self,
        name: &'static str,
        choices: &[&'static str],
    ) -> Result<&'static str, ParamIssue> {
        match self.get(name) {
            None => Ok(choices[0]),
            Some(Toml::String(s)) => choices.iter().copied().find(|c| c == s).ok_or_else(|| {
                issue(
                    name,
                    format!("unknown value `{s}`, expected one of {}", quoted(choices)),
                )
            }),
            Some(_) => Err(issue(
                name,
                format!("must be a string, one of {}", quoted(choices)),
            )),
        }
    }

    /// An integer among `choices`, `choices[0]` when absent.
    pub(crate) fn size(
        &mut self,
        name: &'static str,
        choices: &[i64],
    ) -> Result<usize, ParamIssue> {
        match self.get(name) {
            None => Ok(choices[0] as usize),
            Some(Toml::Integer(i)) if choices.contains(i) => Ok(*i as usize),
            Some(_) => Err(issue(name, format!("must be one of {choices:?}"))),
        }
    }

    /// Components of a typed value: a number (scalar), `[x, y, z]`
    /// (vector3) or `[a, b, c, d]` (vector4).
    fn components(name: &str, v: &Toml) -> Result<Value, ParamIssue> {
        let bad = || {
            issue(
                name,
                "expected a number, [x, y, z] or [u1, u2, u3, u4] (finite)",
            )
        };
        let (ty, values): (PortType, Vec<f64>) = match v {
            Toml::Array(a) => {
                let n: Vec<f64> = a
                    .iter()
                    .map(number)
                    .collect::<Option<_>>()
                    .ok_or_else(bad)?;
                match n.len() {
                    3 => (PortType::Vector3, n),
                    4 => (PortType::Vector4, n),
                    _ => return Err(bad()),
                }
            }
            other => (PortType::Scalar, vec![number(other).ok_or_else(bad)?]),
        };
        if !values.iter().all(|x| x.is_finite()) {
            return Err(bad());
        }
        let mut data = [0.0; 4];
        data[..values.len()].copy_from_slice(&values);
        Ok(Value { ty, data })
    }

    /// A typed value from `name` (see `components`) or from `quaternion`
    /// (`[w, x, y, z]`, normalised, not zero). `default` when both absent
    /// (`None`: required).
    pub(crate) fn value(
        &mut self,
        name: &'static str,
        default: Option<Value>,
    ) -> Result<Value, ParamIssue> {
        let plain = self.get(name);
        let quat = self.get("quaternion");
        match (plain, quat) {
            (Some(_), Some(_)) => Err(issue(
                "quaternion",
                format!("give `{name}` or `quaternion`, not both"),
            )),
            (Some(v), None) => Self::components(name, v),
            (None, Some(q)) => {
                let v = Self::components("quaternion", q)?;
                let n = v.data.iter().map(|x| x * x).sum::<f64>().sqrt();
                if v.ty != PortType::Vector4 || n < 1e-9 {
                    return Err(issue(
                        "quaternion",
                        "expected [w, x, y, z] with a nonzero norm (the identity is [1, 0, 0, 0])",
                    ));
                }
                Ok(Value {
                    ty: PortType::Quaternion,
                    data: v.data.map(|x| x / n),
                })
            }
            (None, None) => default.ok_or_else(|| {
                (
                    None,
                    format!(
                        "missing parameter `{name}` (or `quaternion`) of a {} block",
                        self.kind
                    ),
                )
            }),
        }
    }

    /// An initial value applied componentwise: a number (every component)
    /// or an array of 3 or 4; `None` when absent.
    pub(crate) fn initial(&mut self, name: &'static str) -> Result<Option<[f64; 4]>, ParamIssue> {
        match self.get(name) {
            None => Ok(None),
            Some(v) => {
                let v = Self::components(name, v)?;
                Ok(Some(if v.ty == PortType::Scalar {
                    [v.data[0]; 4]
                } else {
                    v.data
                }))
            }
        }
    }

    /// An array of finite numbers.
    pub(crate) fn numbers(&mut self, name: &'static str) -> Result<Vec<f64>, ParamIssue> {
        match self.get(name) {
            None => Err((
                None,
                format!("missing parameter `{name}` of a {} block", self.kind),
            )),
            Some(Toml::Array(a)) => a
                .iter()
                .map(|v| number(v).filter(|x| x.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| issue(name, "must be an array of finite numbers")),
            Some(_) => Err(issue(name, "must be an array of finite numbers")),
        }
    }

    /// An array of typed values, all of one type.
    pub(crate) fn values(&mut self, name: &'static str) -> Result<Vec<Value>, ParamIssue> {
        match self.get(name) {
            Some(Toml::Array(a)) if !a.is_empty() => {
                let v: Vec<Value> = a
                    .iter()
                    .map(|x| Self::components(name, x))
                    .collect::<Result<_, _>>()?;
                if v.iter().any(|x| x.ty != v[0].ty) {
                    return Err(issue(name, "every value must have the same size"));
                }
                Ok(v)
            }
            None => Err((
                None,
                format!("missing parameter `{name}` of a {} block", self.kind),
            )),
            Some(_) => Err(issue(name, "must be a non-empty array")),
        }
    }

    /// A string.
    pub(crate) fn string(
        &mut self,
        name: &'static str,
        default: &'static str,
    ) -> Result<&'a str, ParamIssue> {
        match self.get(name) {
            None => Ok(default),
            Some(Toml::String(s)) => Ok(s.as_str()),
            Some(_) => Err(issue(name, "must be a string")),
        }
    }

    /// Rejects parameters that were not read; a parameter read but not
    /// listed (`kinds::params_of`) is a bug named here.
    pub(crate) fn finish(self) -> Result<(), ParamIssue> {
        let listed = self.listed;
        if let Some(k) = self.used.iter().find(|k| !listed.contains(k)) {
            return Err((
                None,
                format!(
                    "internal error: a {} block reads `{k}`, which params_of does not list",
                    self.kind
                ),
            ));
        }
        if let Some(k) = self.table.keys().find(|k| !self.used.contains(k.as_str())) {
            let takes = if listed.is_empty() {
                "none".to_owned()
            } else {
                listed.join(", ")
            };
            return Err(issue(
                k,
                format!(
                    "unknown parameter `{k}` of a {} block (it takes: {takes})",
                    self.kind
                ),
            ));
        }
        Ok(())
    }
}

fn quoted(choices: &[&str]) -> String {
    choices
        .iter()
        .map(|c| format!("\"{c}\""))
        .collect::<Vec<_>>()
        .join(", ")
}
