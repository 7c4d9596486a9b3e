//! The serde types of experiment and robot files (format version 1) and their JSON Schema.
//!
//! Numeric newtypes validate while parsing, so a NaN or a non-positive step is reported at its
//! own line and column by the YAML parser.

use crate::grid::Convention;
use cablebench_model::MAX_MAGNITUDE;
use cablebench_tda::{ParamMap, ParamValue, REGISTRY};
use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fmt;

/// A finite number (NaN and infinities are rejected where they appear).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Finite(pub f64);

/// Reads a number and keeps it only if `ok`. The check runs inside the number's own visitor,
/// so the YAML parser reports the number's line and path (`mass`, `anchors[2][1]`); checked
/// after the number was read, the error took the position of the enclosing mapping (a robot
/// file's first line).
fn checked_number<'de, D: Deserializer<'de>>(
    d: D,
    ok: fn(f64) -> bool,
    expected: &'static str,
) -> Result<f64, D::Error> {
    struct Checked {
        ok: fn(f64) -> bool,
        expected: &'static str,
    }
    impl<'de> Visitor<'de> for Checked {
        type Value = f64;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str(self.expected)
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
            if (self.ok)(v) {
                Ok(v)
            } else {
                Err(E::custom(format!(
                    "expected {}, found {}",
                    self.expected,
                    shown(v)
                )))
            }
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
            self.visit_f64(v as f64)
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
            self.visit_f64(v as f64)
        }
    }
    d.deserialize_f64(Checked { ok, expected })
}

impl<'de> Deserialize<'de> for Finite {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        checked_number(
            d,
            |v| v.is_finite() && v.abs() <= MAX_MAGNITUDE,
            "a finite number of magnitude at most 1e9",
        )
        .map(Finite)
    }
}

impl JsonSchema for Finite {
    fn schema_name() -> Cow<'static, str> {
        "Finite".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": "number" })
    }
}

/// A finite number > 0 (steps, tolerances).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Positive(pub f64);

impl<'de> Deserialize<'de> for Positive {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        checked_number(
            d,
            |v| v.is_finite() && v > 0.0 && v <= MAX_MAGNITUDE,
            "a finite number > 0 and at most 1e9",
        )
        .map(Positive)
    }
}

impl JsonSchema for Positive {
    fn schema_name() -> Cow<'static, str> {
        "Positive".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": "number", "exclusiveMinimum": 0 })
    }
}

/// A trajectory's sampling rate(s), samples per second: one number, or a list (one pose set per
/// rate, for comparing how a method's steps scale with the rate).
#[derive(Debug, Clone, PartialEq)]
pub struct Rates(pub Vec<Positive>);

impl<'de> Deserialize<'de> for Rates {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Rates;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a rate in samples per second (a number > 0) or a list of them")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Rates, E> {
                if v.is_finite() && v > 0.0 && v <= MAX_MAGNITUDE {
                    Ok(Rates(vec![Positive(v)]))
                } else {
                    Err(E::custom(format!(
                        "a rate must be a finite number > 0 and at most 1e9, found {}",
                        shown(v)
                    )))
                }
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Rates, E> {
                self.visit_f64(v as f64)
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Rates, E> {
                self.visit_f64(v as f64)
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Rates, A::Error> {
                let mut rates = Vec::new();
                while let Some(r) = seq.next_element::<Positive>()? {
                    rates.push(r);
                }
                if rates.is_empty() {
                    return Err(de::Error::custom("the list of rates is empty"));
                }
                Ok(Rates(rates))
            }
        }
        d.deserialize_any(V)
    }
}

impl JsonSchema for Rates {
    fn schema_name() -> Cow<'static, str> {
        "Rates".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "oneOf": [
            { "type": "number", "exclusiveMinimum": 0 },
            { "type": "array", "items": { "type": "number", "exclusiveMinimum": 0 }, "minItems": 1 }
        ] })
    }
}

/// The format version; only 1 exists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Version;

impl<'de> Deserialize<'de> for Version {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match u32::deserialize(d)? {
            1 => Ok(Version),
            v => Err(de::Error::custom(format!(
                "unsupported format version {v}; this cablebench reads version 1"
            ))),
        }
    }
}

impl JsonSchema for Version {
    fn schema_name() -> Cow<'static, str> {
        "Version".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "const": 1 })
    }
}

/// A number as an error message shows it: the ids' short form (exponent form when huge or
/// tiny: a 1e308 printed plainly is 309 digits).
pub(crate) fn shown(v: f64) -> String {
    cablebench_tda::format_number(v)
}

/// A map that refuses a key given twice (serde's own maps keep the last silently).
fn unique_keys<'de, D, V>(d: D) -> Result<BTreeMap<String, V>, D::Error>
where
    D: Deserializer<'de>,
    V: Deserialize<'de>,
{
    struct Unique<V>(std::marker::PhantomData<V>);
    impl<'de, V: Deserialize<'de>> Visitor<'de> for Unique<V> {
        type Value = BTreeMap<String, V>;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("a map")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut out = BTreeMap::new();
            while let Some(key) = map.next_key::<String>()? {
                let value = map.next_value()?;
                if out.insert(key.clone(), value).is_some() {
                    return Err(de::Error::custom(format!("duplicate key `{key}`")));
                }
            }
            Ok(out)
        }
    }
    d.deserialize_map(Unique(std::marker::PhantomData))
}

/// Per-cable limits: one number for every cable, or a list with one entry per cable.
#[derive(Debug, Clone, PartialEq)]
pub enum Limits {
    /// The same value for every cable.
    All(f64),
    /// One value per cable.
    Each(Vec<f64>),
}

impl Limits {
    /// The per-cable vector for `n` cables, `None` when a list has the wrong length.
    pub(crate) fn expand(&self, n: usize) -> Option<Vec<f64>> {
        match self {
            Limits::All(v) => Some(vec![*v; n]),
            Limits::Each(list) => (list.len() == n).then(|| list.clone()),
        }
    }
}

impl<'de> Deserialize<'de> for Limits {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Limits;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a list of numbers (one per cable)")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Limits, E> {
                if v.is_finite() && v.abs() <= MAX_MAGNITUDE {
                    Ok(Limits::All(v))
                } else {
                    Err(E::custom(format!(
                        "expected a finite number of magnitude at most 1e9, found {}",
                        shown(v)
                    )))
                }
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Limits, E> {
                self.visit_f64(v as f64)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Limits, E> {
                self.visit_f64(v as f64)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Limits, A::Error> {
                let mut out = Vec::new();
                while let Some(Finite(v)) = seq.next_element()? {
                    out.push(v);
                }
                Ok(Limits::Each(out))
            }
        }
        d.deserialize_any(V)
    }
}

impl JsonSchema for Limits {
    fn schema_name() -> Cow<'static, str> {
        "Limits".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "oneOf": [ { "type": "number" }, { "type": "array", "items": { "type": "number" } } ] })
    }
}

/// A robot file (`experiments/robots/*.yaml`), or an inline robot. Read through
/// [`RobotFields`] ([`read_robot`]), so that a robot missing several required fields is told
/// all of them at once.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    /// Format version, 1.
    pub version: Version,
    /// Display name.
    pub name: String,
    /// Free text: what the robot is, units.
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from: a paper and its table, or a peer's configuration file, its
    /// commit and licence (default none; every shipped robot file has one).
    #[serde(default)]
    pub source: Option<String>,
    /// Cable exit points G_i, world frame, one `[x, y, z]` per cable.
    pub anchors: Vec<[Finite; 3]>,
    /// Attachment points M_i⁰, platform frame, one per cable.
    pub attachments: Vec<[Finite; 3]>,
    /// Platform plus payload mass.
    pub mass: Finite,
    /// Centre of mass in the platform frame (default: at P).
    #[serde(default)]
    pub center_of_mass: Option<[Finite; 3]>,
    /// Lower tension limits.
    pub tension_min: Limits,
    /// Upper tension limits.
    pub tension_max: Limits,
    /// Gravity vector (default `[0, 0, -1]`: forces in kilogram-force, as in the paper).
    #[serde(default)]
    pub gravity: Option<[Finite; 3]>,
    /// Extra external wrench at P, `[fx, fy, fz, mx, my, mz]` (default zero).
    #[serde(default)]
    pub external_wrench: Option<[Finite; 6]>,
    /// The platform's inertia (for the dynamic wrench along trajectories; default none: every
    /// trajectory sample gets the static wrench).
    #[serde(default)]
    pub inertia: Option<InertiaSpec>,
    /// Swivel pulleys at the anchors: one `{radius, axis}` for every cable, or a list with one
    /// entry per cable (`null` for a fixed exit point). Each anchor is then the point where its
    /// cable meets the pulley, on the swivel axis (default: fixed exit points).
    #[serde(default)]
    pub pulleys: Option<PulleysSpec>,
    /// The cables' mass, axial stiffness and the tension floor they imply (default none: ideal
    /// cables, massless, rigid and straight; nothing of the cable physics is computed).
    #[serde(default)]
    pub cables: Option<CablesSpec>,
    /// The platform's solid body for the interference analysis: the vertices of its convex
    /// hull, platform frame, 4 to 64 of them, spanning a volume, with every attachment point on
    /// its surface (default none: cables are checked against each other only).
    #[serde(default)]
    pub platform_body: Option<Vec<[Finite; 3]>>,
    /// Boxes of the environment the cables must clear, world frame (default none).
    #[serde(default)]
    pub obstacles: Option<Vec<ObstacleSpec>>,
}

/// An axis-aligned box of the environment, world frame: `min ≤ max` on every axis.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// The corner of smallest coordinates.
    pub min: [Finite; 3],
    /// The corner of largest coordinates.
    pub max: [Finite; 3],
}

/// The cables' physical properties. Each property is one number for every cable or a list
/// with one per cable. Units: `density` in the robot's mass unit (that of `mass`) per length
/// (kg/m), so its weight per length is `density · |gravity|` in the robot's force unit;
/// `axial_stiffness` (EA) in the robot's force unit (kgf for the paper's robot); `diameter`,
/// `sag_bound` and `max_sag` in the length unit; `min_frequency` in Hz; `stiffness_bound` in
/// force per length (translation) and force·length per radian (rotation).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CablesSpec {
    /// Mass per unstretched length (≥ 0).
    pub density: Limits,
    /// Axial stiffness EA, force (> 0).
    pub axial_stiffness: Limits,
    /// Diameter (> 0), recorded with the robot.
    #[serde(default)]
    pub diameter: Option<Limits>,
    /// The physical acceleration of gravity in length/s² (default 9.80665), for the
    /// eigenfrequency bound.
    #[serde(default)]
    pub gravity_acceleration: Option<Positive>,
    /// The sag the report measures each method's admissible poses against (default the
    /// floor's `max_sag`).
    #[serde(default)]
    pub sag_bound: Option<Positive>,
    /// Pose-dependent lower tension limits: each cable's lower limit at a pose is raised to the
    /// lowest tension meeting these bounds, for the static workspace and every method.
    #[serde(default)]
    pub tension_min_from: Option<TensionFloorSpec>,
    /// The stiffness workspace the report measures: the poses where the chosen method's
    /// tensions give the platform at least this stiffness.
    #[serde(default)]
    pub stiffness_bound: Option<StiffnessBoundSpec>,
}

/// The least stiffness of a pose of the stiffness workspace: the smallest eigenvalue of the
/// symmetric part of K(f)'s translational block (force per length) and of its rotational block
/// (force·length per radian, moments about P). Give one or both.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StiffnessBoundSpec {
    /// Least translational stiffness (> 0).
    #[serde(default)]
    pub translation: Option<Positive>,
    /// Least rotational stiffness (> 0).
    #[serde(default)]
    pub rotation: Option<Positive>,
}

/// The bounds a pose's lower tension limits follow.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TensionFloorSpec {
    /// The largest sag (length) of a cable's elastic catenary.
    #[serde(default)]
    pub max_sag: Option<Positive>,
    /// The lowest first transverse eigenfrequency of a cable (Hz): T ≥ 4 f² l² ρ.
    #[serde(default)]
    pub min_frequency: Option<Positive>,
}

/// A swivel pulley (see `cablebench_model::pulley`): radius in the robot's length unit, and
/// the swivel axis's direction, world frame, the way the cable travels into the pulley.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PulleySpec {
    /// Radius (> 0).
    pub radius: Positive,
    /// Swivel axis direction (non-zero; normalized).
    pub axis: [Finite; 3],
}

/// One pulley for every cable, or one entry per cable.
#[derive(Debug, Clone, JsonSchema)]
#[serde(untagged)]
pub enum PulleysSpec {
    /// The same pulley at every anchor (its axis too).
    All(PulleySpec),
    /// One entry per cable; `null` for a cable without a pulley.
    PerCable(Vec<Option<PulleySpec>>),
}

/// A mapping is one pulley for all cables, a sequence one per cable: told apart by their
/// shape, so that an error inside either (a negative radius) is reported as itself, not as
/// "no variant matched".
impl<'de> Deserialize<'de> for PulleysSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Shape;
        impl<'de> serde::de::Visitor<'de> for Shape {
            type Value = PulleysSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "a pulley `{radius, axis}` for every cable, or a list with one per cable",
                )
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<PulleysSpec, A::Error> {
                PulleySpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(PulleysSpec::All)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<PulleysSpec, A::Error> {
                Vec::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))
                    .map(PulleysSpec::PerCable)
            }
        }
        d.deserialize_any(Shape)
    }
}

/// The platform's inertia about its centre of mass, platform frame (mass × length², e.g.
/// kg·m²): `tensor` (3 × 3, symmetric) or `diagonal` (principal moments along the platform
/// axes).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InertiaSpec {
    /// The full tensor, three rows of three.
    #[serde(default)]
    pub tensor: Option<[[Finite; 3]; 3]>,
    /// The diagonal `[Ixx, Iyy, Izz]` (instead of `tensor`).
    #[serde(default)]
    pub diagonal: Option<[Finite; 3]>,
    /// The physical acceleration of gravity in length/s² (default 9.80665): mass × acceleration
    /// × |gravity| / gravity_acceleration is in the robot's force unit.
    #[serde(default)]
    pub gravity_acceleration: Option<Positive>,
}

/// The fields of a robot as written, each optional, so that every missing required field is
/// found before any is reported.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotFields {
    version: Option<Version>,
    name: Option<String>,
    #[serde(default)]
    description: String,
    #[serde(default)]
    source: Option<String>,
    anchors: Option<Vec<[Finite; 3]>>,
    attachments: Option<Vec<[Finite; 3]>>,
    mass: Option<Finite>,
    #[serde(default)]
    center_of_mass: Option<[Finite; 3]>,
    tension_min: Option<Limits>,
    tension_max: Option<Limits>,
    #[serde(default)]
    gravity: Option<[Finite; 3]>,
    #[serde(default)]
    external_wrench: Option<[Finite; 6]>,
    #[serde(default)]
    inertia: Option<InertiaSpec>,
    #[serde(default)]
    pulleys: Option<PulleysSpec>,
    #[serde(default)]
    cables: Option<CablesSpec>,
    #[serde(default)]
    platform_body: Option<Vec<[Finite; 3]>>,
    #[serde(default)]
    obstacles: Option<Vec<ObstacleSpec>>,
}

/// Reads a robot, naming every missing required field in one error.
pub fn read_robot<'de, D: serde::Deserializer<'de>>(d: D) -> Result<RobotFile, D::Error> {
    RobotFile::try_from(RobotFields::deserialize(d)?).map_err(serde::de::Error::custom)
}

fn inline_robot<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<RobotFile>, D::Error> {
    read_robot(d).map(Some)
}

impl TryFrom<RobotFields> for RobotFile {
    type Error = String;

    fn try_from(f: RobotFields) -> Result<Self, String> {
        let mut missing = Vec::new();
        let mut need = |present: bool, name: &'static str| {
            if !present {
                missing.push(format!("`{name}`"));
            }
        };
        need(f.version.is_some(), "version");
        need(f.name.is_some(), "name");
        need(f.anchors.is_some(), "anchors");
        need(f.attachments.is_some(), "attachments");
        need(f.mass.is_some(), "mass");
        need(f.tension_min.is_some(), "tension_min");
        need(f.tension_max.is_some(), "tension_max");
        match (
            f.version,
            f.name,
            f.anchors,
            f.attachments,
            f.mass,
            f.tension_min,
            f.tension_max,
        ) {
            (
                Some(version),
                Some(name),
                Some(anchors),
                Some(attachments),
                Some(mass),
                Some(tension_min),
                Some(tension_max),
            ) => Ok(RobotFile {
                version,
                name,
                description: f.description,
                source: f.source,
                anchors,
                attachments,
                mass,
                center_of_mass: f.center_of_mass,
                tension_min,
                tension_max,
                gravity: f.gravity,
                external_wrench: f.external_wrench,
                inertia: f.inertia,
                pulleys: f.pulleys,
                cables: f.cables,
                platform_body: f.platform_body,
                obstacles: f.obstacles,
            }),
            _ => Err(format!(
                "the robot is missing {} {} (a robot needs `version`, `name`, `anchors`, \
                 `attachments`, `mass`, `tension_min` and `tension_max`; see the README's robot \
                 file format)",
                if missing.len() == 1 {
                    "field"
                } else {
                    "fields"
                },
                missing.join(", ")
            )),
        }
    }
}

/// A robot of an experiment: a file or an inline description, with optional overrides.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotEntry {
    /// Identifier used in result files.
    pub id: String,
    /// Robot file, relative to the experiment file.
    #[serde(default)]
    pub file: Option<String>,
    /// Inline robot description (instead of `file`).
    #[serde(default, deserialize_with = "inline_robot")]
    pub inline: Option<RobotFile>,
    /// Overrides the robot's mass (payload).
    #[serde(default)]
    pub mass: Option<Finite>,
    /// Overrides the lower tension limits.
    #[serde(default)]
    pub tension_min: Option<Limits>,
    /// Overrides the upper tension limits.
    #[serde(default)]
    pub tension_max: Option<Limits>,
    /// Overrides the external wrench.
    #[serde(default)]
    pub external_wrench: Option<[Finite; 6]>,
    /// Overrides the experiment's required wrench set for this robot.
    #[serde(default)]
    pub wrench_set: Option<WrenchSetSpec>,
    /// Overrides (or gives) the platform's inertia, for trajectories' dynamic wrench.
    #[serde(default)]
    pub inertia: Option<InertiaSpec>,
    /// Overrides (or gives) the cables' properties, the whole block.
    #[serde(default)]
    pub cables: Option<CablesSpec>,
    /// Overrides (or gives) the platform's solid body (vertices, platform frame).
    #[serde(default)]
    pub platform_body: Option<Vec<[Finite; 3]>>,
    /// Overrides (or gives) the boxes of the environment.
    #[serde(default)]
    pub obstacles: Option<Vec<ObstacleSpec>>,
    /// The pose sets this robot is solved on, by name (a trajectory's name stands for every
    /// rate of it); default every pose set. Robots of different sizes each get their own box.
    #[serde(default)]
    pub pose_sets: Option<Vec<String>>,
}

/// The set of external wrenches (at P, world frame, as `external_wrench`, which it replaces for
/// the workspace analyses that test a set) acting together with gravity: `kind: box` with
/// `half_widths` (and an optional `center`, default the robot's `external_wrench`), or
/// `kind: points` with `wrenches` (their convex hull). A plain struct rather than a tagged enum,
/// so that errors inside it keep their line.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WrenchSetSpec {
    /// `box` or `points`.
    pub kind: WrenchSetKind,
    /// Box centre `[fx, fy, fz, mx, my, mz]`.
    #[serde(default)]
    pub center: Option<[Finite; 6]>,
    /// Box half-widths, each ≥ 0 (a zero width adds no vertices).
    #[serde(default)]
    pub half_widths: Option<[Finite; 6]>,
    /// The wrenches whose convex hull is the set, at least one.
    #[serde(default)]
    pub wrenches: Option<Vec<[Finite; 6]>>,
}

/// The shape of a wrench set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum WrenchSetKind {
    /// `center ± half_widths`.
    Box,
    /// The convex hull of `wrenches`.
    Points,
}

/// One axis of a grid.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// Lower end.
    pub min: Finite,
    /// Upper end.
    pub max: Finite,
    /// Points for `linspace`.
    #[serde(default)]
    pub count: Option<usize>,
}

/// A fixed platform orientation.
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Orientation {
    /// Roll, pitch, yaw in degrees: Q = Rz(yaw) Ry(pitch) Rx(roll).
    #[serde(default)]
    pub rpy_deg: Option<[Finite; 3]>,
    /// Unit quaternion `[w, x, y, z]` (normalized on load).
    #[serde(default)]
    pub quaternion: Option<[Finite; 4]>,
}

/// Orientations crossed with a box's positions: every position is solved at every combination
/// of the three angles, Q = Rz(yaw) Ry(pitch) Rx(roll) (degrees; a missing angle is 0).
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OrientationGrid {
    /// Roll range (about x), degrees.
    #[serde(default)]
    pub roll: Option<AngleRange>,
    /// Pitch range (about y), degrees.
    #[serde(default)]
    pub pitch: Option<AngleRange>,
    /// Yaw range (about z), degrees.
    #[serde(default)]
    pub yaw: Option<AngleRange>,
}

/// Angles from `min` to `max` degrees: by `step` (`min:step:max`, both ends included when the
/// step divides the range) or `count` evenly spaced values (both ends included); a single angle
/// when `min = max` and neither is given.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AngleRange {
    /// First angle, degrees.
    pub min: Finite,
    /// Last angle, degrees (≥ min).
    pub max: Finite,
    /// Spacing, degrees (> 0).
    #[serde(default)]
    pub step: Option<Positive>,
    /// Number of angles (≥ 1), instead of `step`.
    #[serde(default)]
    pub count: Option<usize>,
}

/// One explicit pose.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PoseEntry {
    /// Position of P, metres.
    pub position: [Finite; 3],
    /// Roll, pitch, yaw in degrees (default identity).
    #[serde(default)]
    pub rpy_deg: Option<[Finite; 3]>,
    /// Unit quaternion `[w, x, y, z]` (instead of `rpy_deg`).
    #[serde(default)]
    pub quaternion: Option<[Finite; 4]>,
}

/// A set of poses. Read by `pose_set_fields` (each value where it is written); the `serde`
/// attributes describe it to the JSON schema.
#[derive(Debug, Clone, JsonSchema)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum PoseSetSpec {
    /// A 3-D grid over a box at a fixed orientation (the Cartesian workspace C).
    Box {
        /// Name used in result files.
        name: String,
        /// x range.
        x: Axis,
        /// y range.
        y: Axis,
        /// z range.
        z: Axis,
        /// Grid step (all axes) unless `convention: linspace`.
        #[serde(default)]
        step: Option<Positive>,
        /// Grid convention (default `colon`).
        #[serde(default)]
        convention: Option<Convention>,
        /// Fixed orientation (default identity).
        #[serde(default)]
        orientation: Option<Orientation>,
        /// Orientations crossed with the positions, instead of one `orientation`: a
        /// total-orientation study (poses ordered x, y, z, then roll, pitch, yaw fastest).
        #[serde(default)]
        orientations: Option<OrientationGrid>,
    },
    /// A 2-D grid at fixed height z, for workspace figures.
    Slice {
        /// Name used in result files.
        name: String,
        /// x range.
        x: Axis,
        /// y range.
        y: Axis,
        /// Height of the slice.
        z: Finite,
        /// Grid step unless `convention: linspace`.
        #[serde(default)]
        step: Option<Positive>,
        /// Grid convention (default `colon`).
        #[serde(default)]
        convention: Option<Convention>,
        /// Fixed orientation (default identity).
        #[serde(default)]
        orientation: Option<Orientation>,
    },
    /// Explicit poses.
    List {
        /// Name used in result files.
        name: String,
        /// The poses.
        poses: Vec<PoseEntry>,
    },
    /// A timed path through waypoints, sampled at `rate` (one pose set per rate when a list).
    Trajectory {
        /// Name used in result files (with `-<rate>hz` appended per rate of a list).
        name: String,
        /// Position law between waypoints (default `quintic`).
        #[serde(default)]
        interpolation: Option<InterpolationSpec>,
        /// Samples per second, or a list of rates.
        rate: Rates,
        /// At least two waypoints, times strictly increasing.
        waypoints: Vec<WaypointSpec>,
        /// Which wrench each sample requires (default `newton-euler`).
        #[serde(default)]
        dynamics: Option<DynamicsSpec>,
        /// Also solve each sample warm, from the method's previous answer, for the methods
        /// that warm-start, and report the time beside the cold one (default true).
        #[serde(default)]
        warm_start: Option<bool>,
    },
    /// A straight move from `from` to `to` in `duration` seconds.
    Line {
        /// Name used in result files.
        name: String,
        /// Start position.
        from: [Finite; 3],
        /// End position.
        to: [Finite; 3],
        /// Seconds.
        duration: Positive,
        /// `linear` or `quintic` (default, rest to rest).
        #[serde(default)]
        interpolation: Option<InterpolationSpec>,
        /// Samples per second, or a list of rates.
        rate: Rates,
        /// Fixed orientation (default identity).
        #[serde(default)]
        orientation: Option<Orientation>,
        /// Which wrench each sample requires (default `newton-euler`).
        #[serde(default)]
        dynamics: Option<DynamicsSpec>,
        /// Also solve each sample warm, from the method's previous answer, for the methods
        /// that warm-start, and report the time beside the cold one (default true).
        #[serde(default)]
        warm_start: Option<bool>,
    },
    /// A circle at constant angular speed.
    Circle {
        /// Name used in result files.
        name: String,
        /// Centre.
        center: [Finite; 3],
        /// Radius.
        radius: Positive,
        /// Plane (default `xy`).
        #[serde(default)]
        plane: Option<PlaneSpec>,
        /// Seconds per turn.
        period: Positive,
        /// Turns (default 1).
        #[serde(default)]
        turns: Option<Positive>,
        /// Start angle in degrees from the plane's first axis (default 0).
        #[serde(default)]
        start_deg: Option<Finite>,
        /// Samples per second, or a list of rates.
        rate: Rates,
        /// Fixed orientation (default identity).
        #[serde(default)]
        orientation: Option<Orientation>,
        /// Which wrench each sample requires (default `newton-euler`).
        #[serde(default)]
        dynamics: Option<DynamicsSpec>,
        /// Also solve each sample warm, from the method's previous answer, for the methods
        /// that warm-start, and report the time beside the cold one (default true).
        #[serde(default)]
        warm_start: Option<bool>,
    },
    /// The workspace hull by ray bisection, for every method: rays leave `center` along an
    /// icosphere's vertices and each is bisected between the last pose its method admits and
    /// the first it does not. The hull is clipped to the cells of the box pose set `within`
    /// (its orientation is the hull's) and compared with that grid's count × cell volume.
    Hull {
        /// Name used in result files.
        name: String,
        /// The box pose set (one orientation, at least two values per axis) whose cells bound
        /// the hull.
        within: String,
        /// Where the rays start: inside the box's cells and the robot's frame.
        center: [Finite; 3],
        /// Icosphere subdivisions k, 0 to 6: `10·4ᵏ + 2` rays (default 3: 642 rays).
        #[serde(default)]
        subdivisions: Option<u32>,
        /// Bisection steps per ray, 1 to 40 (default 10): each boundary is bracketed within
        /// its ray's search length / 2^depth.
        #[serde(default)]
        depth: Option<u32>,
        /// Search no farther than this from the centre (default: to the box's cells only).
        #[serde(default)]
        radius: Option<Positive>,
    },
    /// A helix: a circle rising `pitch` per turn along the plane's normal.
    Helix {
        /// Name used in result files.
        name: String,
        /// Centre of the first turn.
        center: [Finite; 3],
        /// Radius.
        radius: Positive,
        /// Plane (default `xy`: rising along z).
        #[serde(default)]
        plane: Option<PlaneSpec>,
        /// Rise per turn (may be negative).
        pitch: Finite,
        /// Seconds per turn.
        period: Positive,
        /// Turns.
        turns: Positive,
        /// Start angle in degrees from the plane's first axis (default 0).
        #[serde(default)]
        start_deg: Option<Finite>,
        /// Samples per second, or a list of rates.
        rate: Rates,
        /// Fixed orientation (default identity).
        #[serde(default)]
        orientation: Option<Orientation>,
        /// Which wrench each sample requires (default `newton-euler`).
        #[serde(default)]
        dynamics: Option<DynamicsSpec>,
        /// Also solve each sample warm, from the method's previous answer, for the methods
        /// that warm-start, and report the time beside the cold one (default true).
        #[serde(default)]
        warm_start: Option<bool>,
    },
}

impl PoseSetSpec {
    /// The set's name.
    pub fn name(&self) -> &str {
        match self {
            PoseSetSpec::Box { name, .. }
            | PoseSetSpec::Slice { name, .. }
            | PoseSetSpec::List { name, .. }
            | PoseSetSpec::Trajectory { name, .. }
            | PoseSetSpec::Line { name, .. }
            | PoseSetSpec::Circle { name, .. }
            | PoseSetSpec::Helix { name, .. }
            | PoseSetSpec::Hull { name, .. } => name,
        }
    }
}

/// How a trajectory's positions move between waypoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum InterpolationSpec {
    /// Constant velocity per segment.
    Linear,
    /// Rest-to-rest quintic per segment (the default).
    Quintic,
    /// Clamped cubic spline through every waypoint.
    CubicSpline,
}

/// Which wrench a trajectory sample requires.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum DynamicsSpec {
    /// Gravity and the external wrench plus the Newton–Euler wrench of the motion (the default;
    /// the static wrench for a robot file without `inertia`).
    NewtonEuler,
    /// Gravity and the external wrench only, at every sample.
    Static,
}

/// The plane of a circle or helix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum PlaneSpec {
    /// Horizontal (a helix rises along z).
    Xy,
    /// Vertical, through x.
    Xz,
    /// Vertical, through y.
    Yz,
}

/// One timed waypoint of a trajectory.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WaypointSpec {
    /// Time, seconds (strictly increasing along the list).
    pub t: Finite,
    /// Position of P.
    pub position: [Finite; 3],
    /// Roll, pitch, yaw in degrees (default identity).
    #[serde(default)]
    pub rpy_deg: Option<[Finite; 3]>,
    /// Unit quaternion `[w, x, y, z]` (instead of `rpy_deg`).
    #[serde(default)]
    pub quaternion: Option<[Finite; 4]>,
}

/// A method parameter's value as written: a number (not NaN), a word, a boolean, or a list of
/// them (lists nest, for parameters that take a list of numbers), refused where it is written
/// otherwise.
struct ParamText(serde_yaml::Value);

impl<'de> Deserialize<'de> for ParamText {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ParamText;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, a word or a list of them")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<ParamText, E> {
                if v.is_nan() {
                    return Err(E::custom("expected a number, found NaN"));
                }
                Ok(ParamText(serde_yaml::Value::Number(v.into())))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<ParamText, E> {
                Ok(ParamText(serde_yaml::Value::Number(v.into())))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<ParamText, E> {
                Ok(ParamText(serde_yaml::Value::Number(v.into())))
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<ParamText, E> {
                Ok(ParamText(serde_yaml::Value::Bool(v)))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<ParamText, E> {
                Ok(ParamText(serde_yaml::Value::String(v.to_string())))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ParamText, A::Error> {
                let mut items = Vec::new();
                while let Some(ParamText(item)) = seq.next_element()? {
                    items.push(item);
                }
                Ok(ParamText(serde_yaml::Value::Sequence(items)))
            }
        }
        d.deserialize_any(V)
    }
}

/// A method family with parameters; list values expand to a cartesian product.
#[derive(Debug, Clone)]
pub struct MethodEntry {
    /// Family name from the registry.
    pub family: String,
    /// Expanded scalar parameter sets, already validated by the family.
    pub variants: Vec<ParamMap>,
}

/// One scalar parameter value; the error names the parameter (`what`) and what was found (a
/// method's parameters are read before its family is known, so the error is located at the
/// method entry, not at the value).
fn scalar<E: de::Error>(what: &str, v: &serde_yaml::Value) -> Result<ParamValue, E> {
    let found = || {
        serde_yaml::to_string(v)
            .unwrap_or_default()
            .trim()
            .to_string()
    };
    match v {
        serde_yaml::Value::Number(n) => n
            .as_f64()
            .filter(|x| !x.is_nan())
            .map(ParamValue::Number)
            .ok_or_else(|| E::custom(format!("{what}: expected a number, found `{}`", found()))),
        serde_yaml::Value::String(s) => Ok(ParamValue::Text(s.clone())),
        serde_yaml::Value::Bool(b) => Ok(ParamValue::Text(b.to_string())),
        _ => Err(E::custom(format!(
            "{what}: expected a number, a word or a list of them, found `{}`",
            found()
        ))),
    }
}

/// One list-of-numbers parameter value; every item must be a finite number.
fn numbers<E: de::Error>(key: &str, items: &[serde_yaml::Value]) -> Result<ParamValue, E> {
    items
        .iter()
        .map(|item| {
            item.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                E::custom(format!(
                    "parameter `{key}` is a list of numbers; `{}` is not a finite number",
                    serde_yaml::to_string(item).unwrap_or_default().trim()
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(ParamValue::Numbers)
}

/// The values a method entry gives parameter `key`: a list is a sweep, except for a
/// parameter whose one value is a list of numbers (`takes_list`): there a list of numbers is
/// one value and a list of lists the sweep.
fn param_values<E: de::Error>(
    key: &str,
    value: &serde_yaml::Value,
    takes_list: bool,
) -> Result<Vec<ParamValue>, E> {
    match value {
        serde_yaml::Value::Sequence(items) if items.is_empty() => {
            Err(E::custom(format!("parameter `{key}` is an empty list")))
        }
        serde_yaml::Value::Sequence(items) if takes_list && !items[0].is_sequence() => {
            Ok(vec![numbers(key, items)?])
        }
        serde_yaml::Value::Sequence(items) if takes_list => items
            .iter()
            .map(|item| match item {
                serde_yaml::Value::Sequence(inner) if !inner.is_empty() => numbers(key, inner),
                _ => Err(E::custom(format!(
                    "parameter `{key}` takes a list of numbers, or a list of such lists to sweep"
                ))),
            })
            .collect(),
        serde_yaml::Value::Sequence(items) => {
            let what = format!("parameter `{key}`");
            items.iter().map(|v| scalar(&what, v)).collect()
        }
        other => Ok(vec![scalar(&format!("parameter `{key}`"), other)?]),
    }
}

impl<'de> Deserialize<'de> for MethodEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = MethodEntry;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a method: `family: NAME` and its parameters")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<MethodEntry, A::Error> {
                let mut family: Option<String> = None;
                let mut raw: Vec<(String, serde_yaml::Value)> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    // A parameter's value is checked as it is read (so a NaN or a mapping is
                    // reported at its own line); its type comes from the family, later.
                    let value = match key.as_str() {
                        "family" => map.next_value::<serde_yaml::Value>()?,
                        _ => map.next_value::<ParamText>()?.0,
                    };
                    if (key == "family" && family.is_some()) || raw.iter().any(|(k, _)| *k == key) {
                        return Err(de::Error::custom(format!(
                            "duplicate key `{key}` in a method entry"
                        )));
                    }
                    if key == "family" {
                        family = Some(
                            value
                                .as_str()
                                .ok_or_else(|| de::Error::custom("`family` must be a name"))?
                                .to_string(),
                        );
                        continue;
                    }
                    raw.push((key, value));
                }
                let family = family.ok_or_else(|| de::Error::missing_field("family"))?;
                let fam = cablebench_tda::family(&family).map_err(de::Error::custom)?;
                let mut lists: BTreeMap<String, Vec<ParamValue>> = BTreeMap::new();
                for (key, value) in raw {
                    let takes_list = fam
                        .spec()
                        .param(&key)
                        .is_some_and(|p| matches!(p.kind, cablebench_tda::ParamKind::Numbers));
                    let values = param_values(&key, &value, takes_list)?;
                    lists.insert(key, values);
                }
                let mut variants = vec![ParamMap::new()];
                for (key, values) in &lists {
                    variants = variants
                        .into_iter()
                        .flat_map(|base| {
                            values.iter().map(move |v| {
                                let mut m = base.clone();
                                m.insert(key.clone(), v.clone());
                                m
                            })
                        })
                        .collect();
                }
                for params in &variants {
                    fam.build(params).map_err(de::Error::custom)?;
                }
                Ok(MethodEntry { family, variants })
            }
        }
        d.deserialize_map(V)
    }
}

impl JsonSchema for MethodEntry {
    fn schema_name() -> Cow<'static, str> {
        "MethodEntry".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        // The families an experiment may list (those that always run are not among them).
        let families: Vec<&str> = REGISTRY
            .iter()
            .filter(|f| !f.always_runs())
            .map(|f| f.name())
            .collect();
        let scalar = json_schema!({ "type": ["number", "string"] });
        let mut properties = serde_json::Map::new();
        properties.insert("family".into(), serde_json::json!({ "enum": families, "description": "method family (see `cablebench list-methods`)" }));
        for fam in REGISTRY {
            for p in fam.params() {
                let mut one =
                    serde_json::json!({ "description": format!("{}: {}", fam.name(), p.summary) });
                let choices = p.choices();
                if matches!(p.kind, cablebench_tda::ParamKind::Numbers) {
                    let list = json_schema!({ "type": "array", "items": { "type": "number" }, "minItems": 1 });
                    one["anyOf"] = serde_json::json!([ { "type": "string" }, list, { "type": "array", "items": list } ]);
                } else if !choices.is_empty() {
                    one["anyOf"] = serde_json::json!([ { "enum": choices }, { "type": "array", "items": { "enum": choices } } ]);
                } else {
                    one["anyOf"] =
                        serde_json::json!([ scalar, { "type": "array", "items": scalar } ]);
                }
                properties.insert(p.name.into(), one);
            }
        }
        json_schema!({ "type": "object", "required": ["family"], "properties": properties, "additionalProperties": false })
    }
}

/// Published reference values for one method.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PublishedEntry {
    /// Admissible percentage of the grid.
    #[serde(default)]
    pub percent: Option<Finite>,
    /// Force-distribution index μ (Eq. 14).
    #[serde(default)]
    pub mu: Option<Finite>,
}

/// A parameter value of a published series: a number or a word.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarParam(pub ParamValue);

impl<'de> Deserialize<'de> for ScalarParam {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // Checked as it is read (a NaN or a mapping reported where it is written).
        let v = ParamText::deserialize(d)?.0;
        scalar("a series' parameter", &v).map(ScalarParam)
    }
}

impl JsonSchema for ScalarParam {
    fn schema_name() -> Cow<'static, str> {
        "ScalarParam".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": ["number", "string"] })
    }
}

/// The publication's name for the variants of one family whose parameters match.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SeriesSpec {
    /// The publication's name, e.g. `Table 3`.
    pub label: String,
    /// Method family.
    pub family: String,
    /// Parameter values every matching variant has (others may vary).
    #[serde(default)]
    pub params: BTreeMap<String, ScalarParam>,
}

/// The publication's names for the report's figures and tables.
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FigureLabels {
    /// Admissible percentages along a family's sweep axis (the paper's `Fig. 6`).
    #[serde(default)]
    pub coverage: Option<String>,
    /// The force-distribution index table (the paper's `Table 7`).
    #[serde(default)]
    pub mu: Option<String>,
    /// Workspace slices (the paper's `Figs. 3-5`).
    #[serde(default)]
    pub slices: Option<String>,
}

/// Published values to put beside ours in reports.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PublishedSpec {
    /// Where the numbers come from.
    pub source: String,
    /// The pose set the values refer to.
    pub pose_set: String,
    /// Static workspace percentage.
    #[serde(default)]
    pub static_workspace: Option<Finite>,
    /// Values by canonical method id.
    #[serde(default, deserialize_with = "unique_keys")]
    pub methods: BTreeMap<String, PublishedEntry>,
    /// The publication's names for groups of variants (its table numbers).
    #[serde(default)]
    pub series: Vec<SeriesSpec>,
    /// The publication's names for the report's figures and tables.
    #[serde(default)]
    pub figures: FigureLabels,
}

/// What each pose keeps in the results folder (the `outputs:` block); every key is optional
/// and the defaults keep everything, as runs did before the block existed.
#[derive(Debug, Clone, Copy, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputsSpec {
    /// Whether `poses.parquet` has the `tension_*` columns (default true).
    #[serde(default)]
    pub tensions: Option<bool>,
    /// `per-solve` (default): `poses.parquet` has each solve's `time_ns`; `summary-only`: only
    /// the summary's time quantiles.
    #[serde(default)]
    pub timing: Option<TimingSpec>,
    /// Which rows `poses.parquet` keeps: `all` (default), `admissible-only` (rows whose tensions
    /// are admissible, workspace rows of poses inside) or `none` (no `poses.parquet`).
    #[serde(default)]
    pub per_pose: Option<PerPoseSpec>,
    /// Whether to write `admissibility.parquet`: one row per pose with one bit-packed Boolean
    /// column per method, enough for the report's slices and coverage (default false).
    #[serde(default)]
    pub admissibility: Option<bool>,
}

/// `outputs: timing:`.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TimingSpec {
    /// Each solve's time in `poses.parquet`.
    PerSolve,
    /// The summary's quantiles only.
    SummaryOnly,
}

/// `recommend:`, the report's recommendation.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RecommendSpec {
    /// The criteria, in the order the report states them (at least one, none twice).
    pub criteria: Vec<CriterionSpec>,
}

/// A criterion of the recommendation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum CriterionSpec {
    /// Poses of the static workspace where the method is admissible (more is better).
    Coverage,
    /// Mean μ over its admissible poses (lower is better).
    Balance,
    /// The 5th percentile of the limit margin over its admissible poses (higher is better).
    Margin,
    /// The median tension spread over its admissible poses (lower is better).
    Spread,
    /// p99 time per solve (lower is better).
    Time,
    /// Tension jumps along the experiment's trajectories (fewer is better).
    Continuity,
}

impl CriterionSpec {
    /// The criterion's name in files.
    pub fn as_str(self) -> &'static str {
        match self {
            CriterionSpec::Coverage => "coverage",
            CriterionSpec::Balance => "balance",
            CriterionSpec::Margin => "margin",
            CriterionSpec::Spread => "spread",
            CriterionSpec::Time => "time",
            CriterionSpec::Continuity => "continuity",
        }
    }
}

/// `outputs: per_pose:`.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum PerPoseSpec {
    /// Every pose × method row.
    All,
    /// Rows whose tensions are admissible.
    AdmissibleOnly,
    /// No `poses.parquet`.
    None,
}

impl OutputsSpec {
    /// The choices with defaults applied.
    pub fn resolve(&self) -> cablebench_results::Outputs {
        use cablebench_results::{Outputs, PerPose, Timing};
        let defaults = Outputs::default();
        Outputs {
            tensions: self.tensions.unwrap_or(defaults.tensions),
            timing: match self.timing {
                None => defaults.timing,
                Some(TimingSpec::PerSolve) => Timing::PerSolve,
                Some(TimingSpec::SummaryOnly) => Timing::SummaryOnly,
            },
            per_pose: match self.per_pose {
                None => defaults.per_pose,
                Some(PerPoseSpec::All) => PerPose::All,
                Some(PerPoseSpec::AdmissibleOnly) => PerPose::AdmissibleOnly,
                Some(PerPoseSpec::None) => PerPose::None,
            },
            admissibility: self.admissibility.unwrap_or(defaults.admissibility),
        }
    }
}

/// An experiment file (`experiments/*.yaml`).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExperimentFile {
    /// Format version, 1.
    pub version: Version,
    /// Name: the results and report folder.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Robots to run.
    pub robots: Vec<RobotEntry>,
    /// Pose sets to run.
    pub pose_sets: Vec<PoseSetSpec>,
    /// Method families; the static-workspace test always runs.
    pub methods: Vec<MethodEntry>,
    /// The required wrench set of the `wrench-feasible` analysis (default: the single required
    /// wrench, i.e. the static workspace).
    #[serde(default)]
    pub wrench_set: Option<WrenchSetSpec>,
    /// Admissibility tolerance in the force unit (default 1e-6; a finite number > 0, checked
    /// after parsing so that the error points at its line).
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// Solver settings (tolerances, iteration limits) by name; omitted ones keep their
    /// defaults (`cablebench list-settings`).
    #[serde(default, deserialize_with = "unique_keys")]
    pub settings: BTreeMap<String, f64>,
    /// Published values for comparison.
    #[serde(default)]
    pub published: Option<PublishedSpec>,
    /// Markdown paragraph(s) the report prints in its discussion section.
    #[serde(default)]
    pub discussion: Option<String>,
    /// How the report's recommendation ranks methods (default: every criterion, in the order
    /// coverage, balance, time, continuity).
    #[serde(default)]
    pub recommend: Option<RecommendSpec>,
    /// What each pose keeps in the results folder (default: every row, tensions and times).
    #[serde(default)]
    pub outputs: OutputsSpec,
}

/// The JSON Schema of experiment files, generated from these types.
pub fn json_schema() -> serde_json::Value {
    let schema = schemars::schema_for!(ExperimentFile);
    serde_json::to_value(&schema).unwrap_or(serde_json::Value::Null)
}
