//! The tension-distribution trait, method families and their parameters.

use crate::{Problem, Solution, Status};
use nalgebra::DVector;
use std::collections::BTreeMap;
use std::fmt;
use thiserror::Error;

pub use crate::constraint::{Constraint, Reference};

/// The declared description of a method family: its parameters, its sweep axis and its extra
/// per-pose outputs. Consumers (runner, summary, report) work from this description alone and
/// never name a family.
#[derive(Debug)]
pub struct FamilySpec {
    /// The YAML name and the first part of every variant id, e.g. `pnorm`.
    pub name: &'static str,
    /// Human name for report headings, e.g. `p-norm minimization`.
    pub title: &'static str,
    /// One-line description for `cablebench list-methods`.
    pub summary: &'static str,
    /// The parameters, in id and label order.
    pub params: &'static [ParamInfo],
    /// Whether its variants distribute tensions or decide workspace membership.
    pub role: FamilyRole,
    /// The numeric parameter reports chart along (p for `pnorm`), if any.
    pub sweep: Option<&'static str>,
    /// What a solve costs and why, where that is worth a report's sentence (its algorithm's
    /// growth, the best known alternative): printed in the family's section of every report.
    pub cost: Option<&'static str>,
    /// Extra per-pose outputs of every variant, in [`Solution::outputs`] order.
    pub outputs: &'static [OutputInfo],
}

impl FamilySpec {
    /// The parameter called `name`.
    pub fn param(&self, name: &str) -> Option<&'static ParamInfo> {
        self.params.iter().find(|p| p.name == name)
    }
}

/// What a family's variants compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FamilyRole {
    /// Tensions for a pose: rows carry tensions, admissibility is judged from them.
    Distribution,
    /// Workspace membership of a pose (`solved` means inside, `infeasible` outside): rows carry
    /// no tensions, and `admissible` is that membership.
    Workspace,
}

/// The type and domain of a parameter's values.
#[derive(Debug, Clone, Copy)]
pub enum ParamKind {
    /// A real number (validated by the family's `build`); `inf` is a number too where the
    /// family accepts it. Stored as a Float64 result column.
    Number,
    /// One word of a fixed list. Stored as a String result column.
    Word(&'static [Choice]),
    /// A list of real numbers given as one value (`weights: [1, 1, 2]`; a list of such lists
    /// is a sweep), validated by the family; its default, if any, is a word (`uniform`).
    /// Stored as a String result column (`[1, 1, 2]`).
    Numbers,
    /// Free text, checked by the family (a plugin's name, the command that starts it); a
    /// list of texts is a sweep. Stored as a String result column.
    Text,
}

/// One allowed word of a [`ParamKind::Word`] parameter.
#[derive(Debug, Clone, Copy)]
pub struct Choice {
    /// The YAML / Parquet spelling.
    pub value: &'static str,
    /// How labels show it; empty to leave it out of labels (a default not worth repeating).
    pub label: &'static str,
}

/// The choices of the `solver` parameter of families with an exact fast path and a Clarabel
/// path: `auto` (the fast path where it applies; left out of labels) and `general` (Clarabel).
pub const SOLVER_CHOICES: &[Choice] = &[
    Choice {
        value: "auto",
        label: "",
    },
    Choice {
        value: "general",
        label: "Clarabel",
    },
];

/// The `solver` parameter ([`SOLVER_CHOICES`], default `auto`), with the family's own
/// `summary` of what each path does.
pub const fn solver_param(summary: &'static str) -> ParamInfo {
    ParamInfo {
        name: "solver",
        summary,
        kind: ParamKind::Word(SOLVER_CHOICES),
        default: Some("auto"),
        id_style: IdStyle::ValueUnlessDefault,
        examples: &[],
    }
}

/// The same variant on the other solver path (`auto` ↔ `general`): the
/// [`MethodFamily::counterpart`] of a family with a [`solver_param`].
pub(crate) fn other_solver(
    family: &'static str,
    params: &ParamMap,
) -> Option<(&'static str, ParamMap)> {
    let general = matches!(params.get("solver"), Some(ParamValue::Text(t)) if t == "general");
    let mut other = params.clone();
    other.insert(
        "solver".into(),
        ParamValue::Text(if general { "auto" } else { "general" }.into()),
    );
    Some((family, other))
}

/// How a parameter appears in a variant id.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IdStyle {
    /// Name then value: `p3`, `pinf`.
    NameValue,
    /// The value alone: `lower`.
    Value,
    /// The value alone, left out when it is the default: `general`, nothing for `auto`.
    ValueUnlessDefault,
    /// Name then value, left out (of ids and labels) when it is the default: nothing for the
    /// default iteration limit, `-iteration_limit500` otherwise.
    NameValueUnlessDefault,
    /// Left out of ids and labels: how a variant is reached, not what it is (the command
    /// that starts a plugin; the variant's `name` says what it is).
    Hidden,
}

/// Documentation and domain of one parameter of a family.
#[derive(Debug, Clone, Copy)]
pub struct ParamInfo {
    /// Name in YAML and of the summary column.
    pub name: &'static str,
    /// What it means.
    pub summary: &'static str,
    /// Its type and allowed values.
    pub kind: ParamKind,
    /// Default when omitted, `None` when required.
    pub default: Option<&'static str>,
    /// Its part of the variant id.
    pub id_style: IdStyle,
    /// Values a starter experiment (`cablebench init`) lists for a required parameter, as YAML
    /// (empty: a word parameter lists its choices; a family with a required parameter and no
    /// examples is left out of a starter experiment).
    pub examples: &'static [&'static str],
}

impl ParamInfo {
    /// Whether `value` is this parameter's default (numbers compared as numbers, so `1e-9`
    /// and `0.000000001` are the same).
    pub(crate) fn is_default(&self, value: &ParamValue) -> bool {
        let Some(default) = self.default else {
            return false;
        };
        let default = ParamValue::Text(default.into());
        match (self.kind, default.as_number(), value.as_number()) {
            (ParamKind::Number, Some(d), Some(v)) => d == v,
            (ParamKind::Number, None, Some(v)) => default.to_string().parse::<f64>() == Ok(v),
            _ => default == *value,
        }
    }

    /// The allowed words (empty for numbers).
    pub fn choices(&self) -> Vec<&'static str> {
        match self.kind {
            ParamKind::Number | ParamKind::Numbers | ParamKind::Text => Vec::new(),
            ParamKind::Word(choices) => choices.iter().map(|c| c.value).collect(),
        }
    }
}

/// An extra per-pose output a family declares (a safety margin, a vertex count...): a nullable
/// Float64 column of `poses.parquet` named `name`.
#[derive(Debug, Clone, Copy)]
pub struct OutputInfo {
    /// Column name.
    pub name: &'static str,
    /// Unit (`force` for the robot's force unit, `1` for ratios and 0/1 indicators, `count`
    /// for counts, `cable` for a cable's number and `obstacle` for an obstacle's: whole numbers,
    /// which the report prints as such).
    pub unit: &'static str,
    /// What it holds, and on which rows it is null.
    pub summary: &'static str,
}

/// What identifies one variant: its family and its typed parameter values (one per
/// [`FamilySpec::params`], defaults filled in). The id and the human label are built here and
/// only here.
#[derive(Debug, Clone)]
pub struct MethodMeta {
    /// The family's description.
    pub family: &'static FamilySpec,
    /// One value per parameter of the family, in declaration order.
    pub values: Vec<ParamValue>,
    id: String,
    label: String,
    series: String,
}

impl MethodMeta {
    /// The variant's parameter values, read by name.
    pub fn params(&self) -> Params {
        Params {
            spec: self.family,
            values: self.values.clone(),
        }
    }

    /// The description of a variant with parameter `values` (one per family parameter).
    pub fn new(family: &'static FamilySpec, values: Vec<ParamValue>) -> MethodMeta {
        debug_assert_eq!(values.len(), family.params.len());
        let mut id = family.name.to_string();
        for (info, value) in family.params.iter().zip(&values) {
            let text = value.to_id_text();
            match info.id_style {
                IdStyle::NameValue => id.push_str(&format!("-{}{text}", info.name)),
                IdStyle::Value => id.push_str(&format!("-{text}")),
                IdStyle::ValueUnlessDefault => {
                    if !info.is_default(value) {
                        id.push_str(&format!("-{text}"));
                    }
                }
                IdStyle::NameValueUnlessDefault => {
                    if !info.is_default(value) {
                        id.push_str(&format!("-{}{text}", info.name));
                    }
                }
                IdStyle::Hidden => {}
            }
        }
        let part = |info: &ParamInfo, value: &ParamValue| -> String {
            let default_hidden =
                info.id_style == IdStyle::NameValueUnlessDefault && info.is_default(value);
            if default_hidden || info.id_style == IdStyle::Hidden {
                return String::new();
            }
            match (info.kind, value) {
                (ParamKind::Word(choices), ParamValue::Text(t)) => choices
                    .iter()
                    .find(|c| c.value == t)
                    .map_or(t.clone(), |c| c.label.to_string()),
                (ParamKind::Text, value) => value.to_string(),
                _ => format!("{} = {}", info.name, value.to_label_text()),
            }
        };
        let join = |skip_sweep: bool| {
            let parts: Vec<String> = family
                .params
                .iter()
                .zip(&values)
                .filter(|(info, _)| !(skip_sweep && family.sweep == Some(info.name)))
                .map(|(info, value)| part(info, value))
                .filter(|p| !p.is_empty())
                .collect();
            if parts.is_empty() {
                family.title.to_string()
            } else {
                format!("{}, {}", family.title, parts.join(", "))
            }
        };
        MethodMeta {
            family,
            label: join(false),
            series: join(true),
            values,
            id: bounded_id(id),
        }
    }

    /// Canonical id, e.g. `pnorm-p3-lower-mid`: the Parquet `method` column.
    pub fn id(&self) -> &str {
        &self.id
    }

    /// Human label with every parameter, e.g. `p-norm, p = 3, f ≥ f_min, relative`.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The label without the sweep parameter: the series this variant belongs to in charts
    /// along the sweep axis (the whole label when the family has none).
    pub fn series(&self) -> &str {
        &self.series
    }

    /// The value of parameter `name`.
    pub fn value(&self, name: &str) -> Option<&ParamValue> {
        let k = self.family.params.iter().position(|p| p.name == name)?;
        self.values.get(k)
    }

    /// The parameters as a map, as an experiment file would give them.
    pub fn param_map(&self) -> ParamMap {
        self.family
            .params
            .iter()
            .zip(&self.values)
            .map(|(info, v)| (info.name.to_string(), v.clone()))
            .collect()
    }
}

/// A configured tension-distribution method.
///
/// `solve` never panics and never returns an error for a numerical outcome: it returns a
/// [`Solution`] whose [`crate::Status`] says what happened.
pub trait TensionDistribution: Send + Sync + fmt::Debug {
    /// Family, parameters, id and label of this variant.
    fn meta(&self) -> &MethodMeta;
    /// Canonical id, stable across runs: the Parquet `method` column, e.g. `pnorm-p3-lower-mid`.
    fn id(&self) -> &str {
        self.meta().id()
    }
    /// One-line description (the equation it solves).
    fn describe(&self) -> String;
    /// The tension limits every answer with tensions satisfies (checked by the conformance
    /// suite).
    fn guarantees(&self) -> Constraint;
    /// Whether the method applies to a robot with `cables` cables.
    fn supports(&self, cables: usize) -> Result<(), String>;
    /// The per-pose data beyond W and the limits that this method reads from its [`Problem`]
    /// (computed by the caller only when some method asks). By default none.
    fn pose_data(&self) -> PoseData {
        PoseData::default()
    }
    /// Computes tensions for one pose.
    fn solve(&self, problem: &Problem) -> Solution;
    /// The value the method minimizes at `f`, if it minimizes something; used by the
    /// conformance suite to check optimality against independent computations.
    fn objective(&self, problem: &Problem, f: &DVector<f64>) -> Option<f64>;
    /// Whether [`TensionDistribution::solve_from`] uses the previous answer (a warm start).
    fn warm_starts(&self) -> bool {
        false
    }
    /// Solves one pose starting from `previous`, this method's tensions at the previous sample
    /// of a trajectory: an iterative method may start there. The answer must be
    /// [`TensionDistribution::solve`]'s within the method's stated convergence tolerance (the
    /// test suite checks it for every method that warm-starts). By default, `solve`.
    fn solve_from(&self, problem: &Problem, previous: &DVector<f64>) -> Solution {
        let _ = previous;
        self.solve(problem)
    }
    /// Poses per [`TensionDistribution::solve_batch`] call for a method that solves many poses
    /// at once (a plugin behind a pipe, whose round trip is paid per call); `None`, the
    /// default: the caller solves pose by pose with [`TensionDistribution::solve`].
    fn batch_size(&self) -> Option<usize> {
        None
    }
    /// Solves `problems` (the poses numbered `pose_ids` in their pose set) at once, returning
    /// per pose the solution and the method's own time for it, ns. By default, one
    /// [`TensionDistribution::solve`] per pose, each timed.
    fn solve_batch(&self, problems: &[&Problem], pose_ids: &[u64]) -> Vec<(Solution, u64)> {
        let _ = pose_ids;
        problems
            .iter()
            .map(|problem| {
                let built_before = problem.nullspace_build_ns();
                let start = crate::clock::now();
                let s = self.solve(problem);
                let ns = start.elapsed_ns();
                let own = problem.own_time_ns(ns, &s, built_before);
                (s, own)
            })
            .collect()
    }
    /// The status a `solved` row is stored with when its tensions do not hold the method's
    /// claims (equilibrium, the limits it [`TensionDistribution::guarantees`]): by default
    /// `almost-solved` (a solver that stopped short), [`Status::WrongAnswer`] for a method
    /// whose answers come from outside and are checked, not trusted.
    fn broken_claim_status(&self) -> Status {
        Status::AlmostSolved
    }
    /// What went wrong during the run that its rows alone do not say (a plugin that
    /// crashed, with its last words), for the caller to show once; empty by default.
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
}

/// Per-pose data a method needs besides the wrench matrix: the caller computes each only when
/// a method of the run asks for it, and attaches it to the pose's [`Problem`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PoseData {
    /// The interference measures ([`Problem::with_interference`]).
    pub interference: bool,
    /// The platform's dynamics ([`Problem::with_dynamics`]); a robot without inertia data does
    /// not support such a method.
    pub dynamics: bool,
}

impl PoseData {
    /// What either asks for.
    pub fn union(self, other: PoseData) -> PoseData {
        PoseData {
            interference: self.interference || other.interference,
            dynamics: self.dynamics || other.dynamics,
        }
    }
}

/// Whether `method` runs on `robot`: its cable count ([`TensionDistribution::supports`]) and
/// the data its [`PoseData`] needs.
pub fn runs_on(
    method: &dyn TensionDistribution,
    robot: &cablebench_model::Robot,
) -> Result<(), String> {
    method.supports(robot.cable_count())?;
    if method.pose_data().dynamics && robot.spec().inertia.is_none() {
        return Err(format!(
            "`{}` needs the platform's inertia (`inertia:` in the robot file or its entry)",
            method.id()
        ));
    }
    Ok(())
}

/// A parameter value as written in an experiment file.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A number (`p: 3`).
    Number(f64),
    /// A word (`constraint: lower`, `p: inf`).
    Text(String),
    /// A list of numbers given as one value (`weights: [1, 1, 2]`).
    Numbers(Vec<f64>),
}

impl ParamValue {
    /// The number, for numeric values (`inf` included).
    pub fn as_number(&self) -> Option<f64> {
        match self {
            ParamValue::Number(v) => Some(*v),
            ParamValue::Text(t) if matches!(t.as_str(), "inf" | "infinity" | "∞") => {
                Some(f64::INFINITY)
            }
            ParamValue::Text(_) | ParamValue::Numbers(_) => None,
        }
    }

    /// The spelling in ids: `3`, `2.5`, `inf`, the word, or a list's numbers joined by `_`.
    pub fn to_id_text(&self) -> String {
        if let ParamValue::Numbers(values) = self {
            return values
                .iter()
                .map(|v| format_number(*v))
                .collect::<Vec<_>>()
                .join("_");
        }
        match self.as_number() {
            Some(v) => format_number(v),
            None => self.to_string(),
        }
    }

    /// The spelling in labels: as in ids, with `∞` for infinity and lists in parentheses.
    pub(crate) fn to_label_text(&self) -> String {
        if let ParamValue::Numbers(values) = self {
            let parts: Vec<String> = values.iter().map(|v| format_number(*v)).collect();
            return format!("({})", parts.join(", "));
        }
        match self.as_number() {
            Some(v) if v.is_infinite() => "∞".into(),
            _ => self.to_id_text(),
        }
    }
}

pub use cablebench_results::format_number;

/// The longest method id kept as built; a longer one (long weight lists) keeps its first
/// [`MAX_ID_LEN`] − 17 characters and a hash of the whole, so ids stay distinct and short
/// enough to name files.
pub const MAX_ID_LEN: usize = 96;

/// `id` bounded to [`MAX_ID_LEN`] characters (ids are ASCII).
fn bounded_id(id: String) -> String {
    if id.len() <= MAX_ID_LEN {
        return id;
    }
    // FNV-1a, 64 bits: stable across builds and platforms, unlike `DefaultHasher`.
    let hash = id.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    let mut cut = MAX_ID_LEN - 17;
    while !id.is_char_boundary(cut) {
        cut -= 1;
    }
    format!(
        "{}-{hash:016x}",
        id[..cut].trim_end_matches(['-', '_', '.'])
    )
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Number(v) => write!(f, "{}", format_number(*v)),
            ParamValue::Text(t) => write!(f, "{t}"),
            ParamValue::Numbers(values) => {
                let parts: Vec<String> = values.iter().map(|v| format_number(*v)).collect();
                write!(f, "[{}]", parts.join(", "))
            }
        }
    }
}

/// The parameters of one method variant, by name (after list expansion).
pub type ParamMap = BTreeMap<String, ParamValue>;

/// A bad parameter set for a family; messages name the valid choices.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    /// No family by that name.
    #[error("unknown method family `{name}`; valid families: {valid}")]
    UnknownFamily {
        /// What was asked for.
        name: String,
        /// Comma-separated valid names.
        valid: String,
    },
    /// The family has no such parameter.
    #[error("method family `{family}` has no parameter `{name}`; valid parameters: {valid}")]
    UnknownParam {
        /// Family name.
        family: &'static str,
        /// Parameter given.
        name: String,
        /// Comma-separated valid names.
        valid: String,
    },
    /// A required parameter is missing.
    #[error("method family `{family}` needs parameter `{name}`")]
    Missing {
        /// Family name.
        family: &'static str,
        /// Missing parameter.
        name: &'static str,
    },
    /// A parameter has a value outside its domain.
    #[error("parameter `{name}` of `{family}`: {message}")]
    BadValue {
        /// Family name.
        family: &'static str,
        /// Parameter name.
        name: &'static str,
        /// What is wrong and what is valid.
        message: String,
    },
}

/// A family of methods sharing one implementation, selected by `family:` in YAML.
///
/// Adding a method is one file implementing this trait plus one line in
/// [`crate::registry::REGISTRY`]; the conformance suite then tests every
/// [`MethodFamily::conformance_variants`] automatically.
pub trait MethodFamily: Sync {
    /// Its declared description.
    fn spec(&self) -> &'static FamilySpec;
    /// The YAML name, e.g. `pnorm`.
    fn name(&self) -> &'static str {
        self.spec().name
    }
    /// One-line description for `cablebench list-methods`.
    fn summary(&self) -> &'static str {
        self.spec().summary
    }
    /// The parameters the family accepts.
    fn params(&self) -> &'static [ParamInfo] {
        self.spec().params
    }
    /// Builds one variant from scalar parameters (after list expansion).
    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError>;
    /// Parameter sets the conformance suite checks; should cover every code path.
    fn conformance_variants(&self) -> Vec<ParamMap>;
    /// A variant (family name and parameters) that computes the same answer as the variant with
    /// `params` by a different algorithm, for the conformance suite to compare with; `None`
    /// when there is none.
    fn counterpart(&self, params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        let _ = params;
        None
    }
    /// Whether every run includes this family's one variant, first, without the experiment
    /// listing it (the static-workspace test: the reference workspace). Such a family has no
    /// parameters, and an experiment may not list it.
    fn always_runs(&self) -> bool {
        false
    }
}

/// A family's parameter values resolved against its spec: every parameter present (defaults
/// filled in), words among their choices, lists of numbers where lists are taken. A family
/// reads them by name, never by position.
#[derive(Debug, Clone)]
pub struct Params {
    spec: &'static FamilySpec,
    values: Vec<ParamValue>,
}

impl Params {
    /// The position of parameter `name` in the spec; a name the family does not declare is a
    /// programming error of the family (the conformance suite builds every family).
    fn position(&self, name: &str) -> usize {
        self.spec
            .params
            .iter()
            .position(|p| p.name == name)
            .unwrap_or_else(|| panic!("family `{}` has no parameter `{name}`", self.spec.name))
    }

    /// The value of parameter `name`.
    pub fn value(&self, name: &str) -> &ParamValue {
        &self.values[self.position(name)]
    }

    /// The word of a word parameter (one of its choices), or the text of any other value.
    pub fn word(&self, name: &str) -> String {
        self.value(name).to_string()
    }

    /// The number of parameter `name`, `None` when it is a word or a list.
    pub fn number(&self, name: &str) -> Option<f64> {
        self.value(name).as_number()
    }

    /// The list of numbers of parameter `name`, `None` when it is not a list (its default
    /// word, for one).
    pub fn numbers(&self, name: &str) -> Option<&[f64]> {
        match self.value(name) {
            ParamValue::Numbers(v) => Some(v),
            _ => None,
        }
    }

    /// Replaces the value of parameter `name` (a family normalizing what was written).
    pub fn set(&mut self, name: &str, value: ParamValue) {
        let k = self.position(name);
        self.values[k] = value;
    }

    /// The values in the spec's order, as a method's meta records them.
    pub fn into_values(self) -> Vec<ParamValue> {
        self.values
    }
}

/// The values of every parameter of `spec` from `params` (defaults filled in), rejecting
/// unknown names, missing required values and words outside their choices. Numbers are
/// checked by the family.
pub fn resolve_params(spec: &'static FamilySpec, params: &ParamMap) -> Result<Params, ParamError> {
    // Unknown names first: a misspelt parameter explains a "missing" one.
    if let Some(key) = params.keys().find(|k| spec.param(k).is_none()) {
        return Err(ParamError::UnknownParam {
            family: spec.name,
            name: key.clone(),
            valid: if spec.params.is_empty() {
                "(none)".into()
            } else {
                spec.params
                    .iter()
                    .map(|p| p.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            },
        });
    }
    let mut out = Vec::with_capacity(spec.params.len());
    for info in spec.params {
        let given = params.get(info.name).cloned();
        let default = info.default.map(|d| match (info.kind, d.parse::<f64>()) {
            (ParamKind::Number, Ok(v)) => ParamValue::Number(v),
            _ => ParamValue::Text(d.into()),
        });
        let Some(value) = given.or(default) else {
            return Err(ParamError::Missing {
                family: spec.name,
                name: info.name,
            });
        };
        match info.kind {
            ParamKind::Word(choices) => {
                let ok =
                    matches!(&value, ParamValue::Text(t) if choices.iter().any(|c| c.value == t));
                if !ok {
                    return Err(ParamError::BadValue {
                        family: spec.name,
                        name: info.name,
                        message: format!("`{value}` is not one of: {}", info.choices().join(", ")),
                    });
                }
            }
            ParamKind::Numbers => {
                let ok = matches!(&value, ParamValue::Numbers(v) if !v.is_empty())
                    || info.is_default(&value);
                if !ok {
                    let default = info.default.map_or(String::new(), |d| format!(" or `{d}`"));
                    return Err(ParamError::BadValue {
                        family: spec.name,
                        name: info.name,
                        message: format!("`{value}` is not a list of numbers{default}"),
                    });
                }
            }
            ParamKind::Text => {
                if !matches!(&value, ParamValue::Text(t) if !t.trim().is_empty()) {
                    return Err(ParamError::BadValue {
                        family: spec.name,
                        name: info.name,
                        message: format!("`{value}` is not a non-empty text"),
                    });
                }
            }
            ParamKind::Number => {
                if let ParamValue::Numbers(_) = value {
                    return Err(ParamError::BadValue {
                        family: spec.name,
                        name: info.name,
                        message: format!("`{value}` is a list, not one number"),
                    });
                }
            }
        }
        out.push(value);
    }
    Ok(Params { spec, values: out })
}
