//! Hand-written serde forms whose error messages say what the file should contain
//! ("expected an array of [x, y] points" rather than "expected a sequence").

use std::fmt;

use serde::de::{self, Deserializer, IgnoredAny, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};

use crate::model::{Land, StartMission};

const POINT: &str = "an [x, y] point (two numbers, metres)";
const ROUTE: &str = "an array of [x, y] points";

/// One `[x, y]` point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point(pub [f64; 2]);

impl<'de> Deserialize<'de> for Point {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Point;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(POINT)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Point, A::Error> {
                let x: f64 = seq
                    .next_element()?
                    .ok_or_else(|| de::Error::invalid_length(0, &self))?;
                let y: f64 = seq
                    .next_element()?
                    .ok_or_else(|| de::Error::invalid_length(1, &self))?;
                if seq.next_element::<IgnoredAny>()?.is_some() {
                    return Err(de::Error::invalid_length(3, &self));
                }
                Ok(Point([x, y]))
            }
        }
        d.deserialize_seq(V)
    }
}

/// A list of `[x, y]` points.
struct Points(Vec<[f64; 2]>);

impl<'de> Deserialize<'de> for Points {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Points;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(ROUTE)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Points, A::Error> {
                let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1024));
                while let Some(Point(p)) = seq.next_element()? {
                    out.push(p);
                }
                Ok(Points(out))
            }
        }
        d.deserialize_seq(V)
    }
}

/// `deserialize_with` for a required point.
pub(crate) fn point<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    Point::deserialize(d).map(|p| p.0)
}

/// `deserialize_with` for a required list of points.
pub(crate) fn route<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    Points::deserialize(d).map(|p| p.0)
}

/// `deserialize_with` for an optional point (use with `#[serde(default)]`).
pub(crate) fn opt_point<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    point(d).map(Some)
}

/// `deserialize_with` for an optional list of points (use with `#[serde(default)]`).
pub(crate) fn opt_route<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<Option<Vec<[f64; 2]>>, D::Error> {
    route(d).map(Some)
}

/// A keyword or a time in seconds (`"at_altitude"` / `120.0`).
struct KeywordOrTime {
    keyword: &'static str,
}

enum KeywordOr {
    Keyword,
    Time(f64),
}

impl<'de> Visitor<'de> for KeywordOrTime {
    type Value = KeywordOr;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "\"{}\" or a time in seconds", self.keyword)
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<KeywordOr, E> {
        if v == self.keyword {
            Ok(KeywordOr::Keyword)
        } else {
            Err(E::invalid_value(de::Unexpected::Str(v), &self))
        }
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<KeywordOr, E> {
        Ok(KeywordOr::Time(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<KeywordOr, E> {
        // Seconds in a scenario are far below 2^53, so the conversion is exact.
        Ok(KeywordOr::Time(v as f64))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<KeywordOr, E> {
        Ok(KeywordOr::Time(v as f64))
    }
}

impl<'de> Deserialize<'de> for StartMission {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(
            match d.deserialize_any(KeywordOrTime {
                keyword: "at_altitude",
            })? {
                KeywordOr::Keyword => StartMission::AtAltitude,
                KeywordOr::Time(t) => StartMission::AtS(t),
            },
        )
    }
}

impl Serialize for StartMission {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            StartMission::AtAltitude => s.serialize_str("at_altitude"),
            StartMission::AtS(t) => s.serialize_f64(*t),
        }
    }
}

impl<'de> Deserialize<'de> for Land {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(
            match d.deserialize_any(KeywordOrTime {
                keyword: "at_launch",
            })? {
                KeywordOr::Keyword => Land::AtLaunch,
                KeywordOr::Time(t) => Land::AtS(t),
            },
        )
    }
}

impl Serialize for Land {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Land::AtLaunch => s.serialize_str("at_launch"),
            Land::AtS(t) => s.serialize_f64(*t),
        }
    }
}
