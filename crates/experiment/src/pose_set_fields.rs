//! Reading a pose set (`pose_sets:` entries) so that a wrong value is reported where it is
//! written. A derived internally tagged enum (`kind: box`) buffers the whole mapping before it
//! reads the tag, and every error inside it then takes the mapping's first line and no field
//! name. Here each key's value is read into its type as it comes (every key has one type in
//! every kind it belongs to; `z` is a range in a box and a height in a slice, told apart by
//! its shape), and the kind then takes the fields it has, refusing the others with serde's own
//! messages (`unknown field`, `missing field`, `unknown variant`).

use crate::grid::Convention;
use crate::schema::{
    Axis, DynamicsSpec, Finite, InterpolationSpec, Orientation, OrientationGrid, PlaneSpec,
    PoseEntry, PoseSetSpec, Positive, Rates, WaypointSpec,
};
use serde::de::{self, Deserializer, IgnoredAny, MapAccess, Visitor};
use serde::Deserialize;
use std::fmt;

/// The kinds of pose set, as written.
pub(crate) const KINDS: &[&str] = &[
    "box",
    "slice",
    "list",
    "trajectory",
    "line",
    "circle",
    "hull",
    "helix",
];

/// The keys of each kind, in the order serde's messages list them (the enum's field order).
pub(crate) fn kind_fields(kind: &str) -> &'static [&'static str] {
    match kind {
        "box" => &[
            "name",
            "x",
            "y",
            "z",
            "step",
            "convention",
            "orientation",
            "orientations",
        ],
        "slice" => &["name", "x", "y", "z", "step", "convention", "orientation"],
        "list" => &["name", "poses"],
        "trajectory" => &[
            "name",
            "interpolation",
            "rate",
            "waypoints",
            "dynamics",
            "warm_start",
        ],
        "line" => &[
            "name",
            "from",
            "to",
            "duration",
            "interpolation",
            "rate",
            "orientation",
            "dynamics",
            "warm_start",
        ],
        "circle" => &[
            "name",
            "center",
            "radius",
            "plane",
            "period",
            "turns",
            "start_deg",
            "rate",
            "orientation",
            "dynamics",
            "warm_start",
        ],
        "hull" => &[
            "name",
            "within",
            "center",
            "subdivisions",
            "depth",
            "radius",
        ],
        "helix" => &[
            "name",
            "center",
            "radius",
            "plane",
            "pitch",
            "period",
            "turns",
            "start_deg",
            "rate",
            "orientation",
            "dynamics",
            "warm_start",
        ],
        _ => &[],
    }
}

/// `z`: a range (a box) or a height (a slice), by its shape.
#[derive(Debug, Clone)]
enum Height {
    Range(Axis),
    Level(Finite),
}

impl<'de> Deserialize<'de> for Height {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Shape;
        impl<'de> Visitor<'de> for Shape {
            type Value = Height;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a range `{min, max}` (a box) or a height (a slice)")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Height, A::Error> {
                Axis::deserialize(de::value::MapAccessDeserializer::new(map)).map(Height::Range)
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Height, E> {
                Finite::deserialize(de::value::F64Deserializer::<E>::new(v)).map(Height::Level)
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Height, E> {
                self.visit_f64(v as f64)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Height, E> {
                self.visit_f64(v as f64)
            }
        }
        d.deserialize_any(Shape)
    }
}

/// Every key a pose set of any kind may have, each read where it is written.
#[derive(Default)]
struct Fields {
    /// The keys read, in order (`kind` included).
    present: Vec<&'static str>,
    /// The first key that no kind has.
    unknown: Option<String>,
    kind: Option<String>,
    name: Option<String>,
    x: Option<Axis>,
    y: Option<Axis>,
    z: Option<Height>,
    step: Option<Positive>,
    convention: Option<Convention>,
    orientation: Option<Orientation>,
    orientations: Option<OrientationGrid>,
    poses: Option<Vec<PoseEntry>>,
    interpolation: Option<InterpolationSpec>,
    rate: Option<Rates>,
    waypoints: Option<Vec<WaypointSpec>>,
    dynamics: Option<DynamicsSpec>,
    warm_start: Option<bool>,
    from: Option<[Finite; 3]>,
    to: Option<[Finite; 3]>,
    duration: Option<Positive>,
    center: Option<[Finite; 3]>,
    radius: Option<Positive>,
    plane: Option<PlaneSpec>,
    period: Option<Positive>,
    turns: Option<Positive>,
    start_deg: Option<Finite>,
    pitch: Option<Finite>,
    within: Option<String>,
    subdivisions: Option<u32>,
    depth: Option<u32>,
}

/// Reads the value of `key` into `slot` (`null` leaves it unset, as the derived reader did for
/// optional fields), refusing a key given twice (`present`: the keys read so far).
fn read<'de, A: MapAccess<'de>, T: Deserialize<'de>>(
    map: &mut A,
    present: &mut Vec<&'static str>,
    slot: &mut Option<T>,
    key: &'static str,
) -> Result<(), A::Error> {
    if present.contains(&key) {
        return Err(de::Error::duplicate_field(key));
    }
    present.push(key);
    *slot = map.next_value()?;
    Ok(())
}

impl Fields {
    /// Reads one key's value (an unknown key's is skipped, and the key remembered).
    fn read_key<'de, A: MapAccess<'de>>(&mut self, map: &mut A, key: &str) -> Result<(), A::Error> {
        macro_rules! keys {
            ($($field:ident),*) => {
                match key {
                    "kind" => return read(map, &mut self.present, &mut self.kind, "kind"),
                    $(stringify!($field) => {
                        return read(map, &mut self.present, &mut self.$field, stringify!($field));
                    })*
                    _ => {}
                }
            };
        }
        keys!(
            name,
            x,
            y,
            z,
            step,
            convention,
            orientation,
            orientations,
            poses,
            interpolation,
            rate,
            waypoints,
            dynamics,
            warm_start,
            from,
            to,
            duration,
            center,
            radius,
            plane,
            period,
            turns,
            start_deg,
            pitch,
            within,
            subdivisions,
            depth
        );
        self.unknown.get_or_insert_with(|| key.to_string());
        map.next_value::<IgnoredAny>().map(|_| ())
    }

    /// The pose set of the kind given, or serde's message for what does not fit it.
    fn into_spec<E: de::Error>(self) -> Result<PoseSetSpec, E> {
        let kind = self.kind.clone().ok_or_else(|| E::missing_field("kind"))?;
        if !KINDS.contains(&kind.as_str()) {
            return Err(E::unknown_variant(&kind, KINDS));
        }
        let fields = kind_fields(&kind);
        let stray = self.unknown.clone().or_else(|| {
            self.present
                .iter()
                .find(|&&k| k != "kind" && !fields.contains(&k))
                .map(|k| k.to_string())
        });
        if let Some(key) = stray {
            return Err(E::unknown_field(&key, fields));
        }
        self.build(&kind)
    }

    /// The pose set of `kind`, every key present being one of its fields.
    fn build<E: de::Error>(self, kind: &str) -> Result<PoseSetSpec, E> {
        match kind {
            "box" | "slice" => self.grid(kind == "box"),
            "list" => Ok(PoseSetSpec::List {
                name: need(self.name, "name")?,
                poses: need(self.poses, "poses")?,
            }),
            "hull" => Ok(PoseSetSpec::Hull {
                name: need(self.name, "name")?,
                within: need(self.within, "within")?,
                center: need(self.center, "center")?,
                subdivisions: self.subdivisions,
                depth: self.depth,
                radius: self.radius,
            }),
            _ => self.path(kind),
        }
    }

    /// A box (`is_box`, `z` a range) or a slice (`z` one height).
    fn grid<E: de::Error>(self, is_box: bool) -> Result<PoseSetSpec, E> {
        let (name, x, y) = (
            need(self.name, "name")?,
            need(self.x, "x")?,
            need(self.y, "y")?,
        );
        match (need(self.z, "z")?, is_box) {
            (Height::Range(z), true) => Ok(PoseSetSpec::Box {
                name,
                x,
                y,
                z,
                step: self.step,
                convention: self.convention,
                orientation: self.orientation,
                orientations: self.orientations,
            }),
            (Height::Level(z), false) => Ok(PoseSetSpec::Slice {
                name,
                x,
                y,
                z,
                step: self.step,
                convention: self.convention,
                orientation: self.orientation,
            }),
            (Height::Level(_), true) => Err(E::custom(
                "z: a box's z is a range `{min, max}` (one height is a slice's)",
            )),
            (Height::Range(_), false) => Err(E::custom(
                "z: a slice is at one height, a number (a range `{min, max}` is a box's)",
            )),
        }
    }

    /// A trajectory, line, circle or helix.
    fn path<E: de::Error>(self, kind: &str) -> Result<PoseSetSpec, E> {
        let name = need(self.name, "name")?;
        let rate = need(self.rate, "rate")?;
        let (orientation, dynamics, warm_start) =
            (self.orientation, self.dynamics, self.warm_start);
        Ok(match kind {
            "trajectory" => PoseSetSpec::Trajectory {
                name,
                interpolation: self.interpolation,
                rate,
                waypoints: need(self.waypoints, "waypoints")?,
                dynamics,
                warm_start,
            },
            "line" => PoseSetSpec::Line {
                name,
                from: need(self.from, "from")?,
                to: need(self.to, "to")?,
                duration: need(self.duration, "duration")?,
                interpolation: self.interpolation,
                rate,
                orientation,
                dynamics,
                warm_start,
            },
            "circle" => PoseSetSpec::Circle {
                name,
                center: need(self.center, "center")?,
                radius: need(self.radius, "radius")?,
                plane: self.plane,
                period: need(self.period, "period")?,
                turns: self.turns,
                start_deg: self.start_deg,
                rate,
                orientation,
                dynamics,
                warm_start,
            },
            _ => PoseSetSpec::Helix {
                name,
                center: need(self.center, "center")?,
                radius: need(self.radius, "radius")?,
                plane: self.plane,
                pitch: need(self.pitch, "pitch")?,
                period: need(self.period, "period")?,
                turns: need(self.turns, "turns")?,
                start_deg: self.start_deg,
                rate,
                orientation,
                dynamics,
                warm_start,
            },
        })
    }
}

/// A required field's value, or serde's `missing field` error.
fn need<T, E: de::Error>(v: Option<T>, key: &'static str) -> Result<T, E> {
    v.ok_or_else(|| E::missing_field(key))
}

impl<'de> Deserialize<'de> for PoseSetSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Set;
        impl<'de> Visitor<'de> for Set {
            type Value = PoseSetSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a pose set: a mapping with its `kind` and `name`")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<PoseSetSpec, A::Error> {
                let mut fields = Fields::default();
                while let Some(key) = map.next_key::<String>()? {
                    fields.read_key(&mut map, &key)?;
                }
                fields.into_spec()
            }
        }
        d.deserialize_map(Set)
    }
}

#[cfg(test)]
mod tests {
    use super::{kind_fields, KINDS};
    use crate::schema::PoseSetSpec;

    fn read(yaml: &str) -> Result<PoseSetSpec, String> {
        serde_yaml::from_str(yaml).map_err(|e| e.to_string())
    }

    /// What the derived reader accepted and refused, this one does too: an optional field
    /// given as `null` is unset, a key given twice or not of the kind is refused, a wrong
    /// value is reported at its own line, and `z` takes the shape of its kind.
    #[test]
    fn pose_sets_read_as_the_derived_reader_did_with_errors_where_written() {
        let grid = "name: g\nkind: box\nx: {min: 0, max: 1}\ny: {min: 0, max: 1}\n";
        let with = |more: &str| format!("{grid}{more}");
        let spec = read(&with("z: {min: 0, max: 1}\nstep: 0.5\norientation: null\n")).unwrap();
        assert!(matches!(
            spec,
            PoseSetSpec::Box {
                orientation: None,
                ..
            }
        ));
        let twice = read(&with("z: {min: 0, max: 1}\nstep: 0.5\nstep: 0.4\n")).unwrap_err();
        assert!(twice.contains("duplicate field `step`"), "{twice}");
        let stray = read(&with("z: {min: 0, max: 1}\nrate: 10\n")).unwrap_err();
        assert!(
            stray.contains("unknown field `rate`, expected one of `name`, `x`"),
            "{stray}"
        );
        let level = read(&with("z: 1.0\n")).unwrap_err();
        assert!(level.contains("a box's z is a range"), "{level}");
        let slice = read(&with("z: 1.0\n").replace("box", "slice")).unwrap();
        assert!(matches!(slice, PoseSetSpec::Slice { .. }));
        // The NaN is on line 5, column 10 (`.nan` after `z: {min: `): its own position, not the set's.
        let nan = read(&with("z: {min: .nan, max: 1}\n")).unwrap_err();
        assert!(
            nan.contains("z.min") && nan.contains("line 5 column 10"),
            "{nan}"
        );
        let missing = read("name: g\nkind: list\n").unwrap_err();
        assert!(missing.contains("missing field `poses`"), "{missing}");
        let kind = read("name: g\nkind: cube\n").unwrap_err();
        assert!(kind.contains("unknown variant `cube`"), "{kind}");
    }

    /// The keys each kind accepts here are the properties of its variant in the experiment's
    /// JSON schema (generated from the enum): the reader and the schema cannot drift apart.
    #[test]
    fn every_kind_takes_the_fields_of_its_schema_variant() {
        let schema = serde_json::to_value(schemars::schema_for!(crate::schema::PoseSetSpec))
            .expect("the schema serializes");
        let variants = schema["oneOf"].as_array().expect("one schema per kind");
        assert_eq!(variants.len(), KINDS.len());
        for variant in variants {
            let properties = variant["properties"].as_object().expect("properties");
            let kind = properties["kind"]["const"]
                .as_str()
                .or_else(|| properties["kind"]["enum"][0].as_str())
                .expect("the kind's tag");
            let mut want: Vec<&str> = properties
                .keys()
                .map(String::as_str)
                .filter(|&k| k != "kind")
                .collect();
            let mut have = kind_fields(kind).to_vec();
            want.sort_unstable();
            have.sort_unstable();
            assert_eq!(have, want, "kind {kind}");
        }
    }
}
