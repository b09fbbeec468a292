//! Scene values that take one of two TOML shapes (a number or an array, a string or an array).
//!
//! Each has a hand-written visitor instead of `#[serde(untagged)]`, so that a wrong value is reported by the
//! parser at its own line and column with a message saying what is expected.

use std::fmt;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};

pub use crate::problem::Elements;

/// A material constant: one number (isotropic) or an array (orthotropic: `[E1, E2, E3]`, …).
#[derive(Clone, Debug, PartialEq)]
pub enum Constants {
    /// `key = 2.07e11`.
    Scalar(f64),
    /// `key = [a, b, c]`.
    Vector(Vec<f64>),
}

/// `loads[i].at`: a material point `[x, y]` or a boundary `"x=L"`.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadAt {
    /// `at = [x, y]`.
    Point(Vec<f64>),
    /// `at = "x=L"`.
    Boundary(String),
}

fn count<E: de::Error>(v: i64) -> Result<usize, E> {
    usize::try_from(v).map_err(|_| E::custom(format!("must be a positive integer, got {v}")))
}

impl<'de> Deserialize<'de> for Elements {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Elements;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a positive integer, or [nx, ny] for a plate")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Elements, E> {
                count(v).map(Elements::Count)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Elements, E> {
                count(i64::try_from(v).unwrap_or(i64::MAX)).map(Elements::Count)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Elements, A::Error> {
                let mut out = Vec::new();
                while let Some(v) = seq.next_element::<i64>()? {
                    out.push(count::<A::Error>(v)?);
                }
                match out[..] {
                    [nx, ny] => Ok(Elements::Grid([nx, ny])),
                    _ => Err(de::Error::custom(format!(
                        "an element grid must have 2 entries [nx, ny], got {}",
                        out.len()
                    ))),
                }
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for Elements {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Elements::Count(n) => n.serialize(s),
            Elements::Grid(g) => g.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Constants {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Constants;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or an array of numbers for an orthotropic material")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Constants, E> {
                Ok(Constants::Scalar(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Constants, E> {
                Ok(Constants::Scalar(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Constants, E> {
                Ok(Constants::Scalar(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Constants, A::Error> {
                let mut out = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    out.push(v);
                }
                Ok(Constants::Vector(out))
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for Constants {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Constants::Scalar(v) => v.serialize(s),
            Constants::Vector(v) => v.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for LoadAt {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = LoadAt;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a point [x, y] or a boundary such as \"x=L\"")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<LoadAt, E> {
                Ok(LoadAt::Boundary(v.to_owned()))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<LoadAt, A::Error> {
                let mut out = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    out.push(v);
                }
                Ok(LoadAt::Point(out))
            }
        }
        d.deserialize_any(V)
    }
}

impl fmt::Display for LoadAt {
    /// As written in a scene: `[x, y]` or `x=L`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadAt::Point(p) => {
                let parts: Vec<String> = p.iter().map(|v| v.to_string()).collect();
                write!(f, "[{}]", parts.join(", "))
            }
            LoadAt::Boundary(b) => f.write_str(b),
        }
    }
}

impl Serialize for LoadAt {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            LoadAt::Point(p) => p.serialize(s),
            LoadAt::Boundary(b) => b.serialize(s),
        }
    }
}
