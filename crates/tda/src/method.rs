//! The tension-distribution trait, method families and their parameters.

use crate::{Problem, Solution};
use nalgebra::DVector;
use std::collections::BTreeMap;
use std::fmt;
use thiserror::Error;

/// Which tension limits a method guarantees on a solved answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Constraint {
    /// Only `W f = w` (the paper's "unconstrained").
    None,
    /// `f ≥ f_min` (the paper's "sign-constrained", since its f_min is 0).
    Lower,
    /// `f_min ≤ f ≤ f_max`.
    Box,
}

impl Constraint {
    /// Every choice, in YAML spelling order.
    pub const ALL: [Constraint; 3] = [Constraint::None, Constraint::Lower, Constraint::Box];

    /// The YAML / Parquet spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Constraint::None => "none",
            Constraint::Lower => "lower",
            Constraint::Box => "box",
        }
    }

    /// Parses the YAML spelling.
    pub fn parse(text: &str) -> Option<Constraint> {
        Constraint::ALL.into_iter().find(|c| c.as_str() == text)
    }
}

/// The point the norm is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Reference {
    /// ‖f‖ ("absolute").
    Zero,
    /// ‖f − f_mid‖ with f_mid = (f_min + f_max)/2 ("relative", Gosselin & Grenier 2011).
    Mid,
}

impl Reference {
    /// Every choice.
    pub const ALL: [Reference; 2] = [Reference::Zero, Reference::Mid];

    /// The YAML / Parquet spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Reference::Zero => "zero",
            Reference::Mid => "mid",
        }
    }

    /// Parses the YAML spelling.
    pub fn parse(text: &str) -> Option<Reference> {
        Reference::ALL.into_iter().find(|c| c.as_str() == text)
    }

    /// The reference vector c for a problem.
    pub fn vector(self, problem: &Problem) -> DVector<f64> {
        match self {
            Reference::Zero => DVector::zeros(problem.cable_count()),
            Reference::Mid => problem.f_mid(),
        }
    }
}

/// The parameter columns every method reports, so results of all families share one schema.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodColumns {
    /// What is optimized, e.g. `pnorm`, `barycenter`.
    pub objective: &'static str,
    /// The norm order (`+inf` for ∞), NaN when the objective has none.
    pub p: f64,
    /// Declared constraint.
    pub constraint: Constraint,
    /// Norm reference.
    pub reference: Reference,
    /// Which solver path was requested (`auto`, `general`, ...).
    pub solver: &'static str,
}

/// A configured tension-distribution method.
///
/// `solve` never panics and never returns an error for a numerical outcome: it returns a
/// [`Solution`] whose [`crate::Status`] says what happened.
pub trait TensionDistribution: Send + Sync + fmt::Debug {
    /// Canonical id, stable across runs: the Parquet `method` column, e.g. `pnorm-p3-lower-mid`.
    fn id(&self) -> &str;
    /// One-line description.
    fn describe(&self) -> String;
    /// Parameter columns for result files.
    fn columns(&self) -> MethodColumns;
    /// Whether the method applies to a robot with `cables` cables.
    fn supports(&self, cables: usize) -> Result<(), String>;
    /// Computes tensions for one pose.
    fn solve(&self, problem: &Problem) -> Solution;
    /// The value the method minimizes at `f`, if it minimizes something; used by the
    /// conformance suite to check optimality against independent computations.
    fn objective(&self, problem: &Problem, f: &DVector<f64>) -> Option<f64>;
}

/// A parameter value as written in an experiment file.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A number (`p: 3`).
    Number(f64),
    /// A word (`constraint: lower`, `p: inf`).
    Text(String),
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Number(v) => write!(f, "{v}"),
            ParamValue::Text(t) => write!(f, "{t}"),
        }
    }
}

/// Scalar parameters of one method variant, by name.
pub type ParamMap = BTreeMap<String, ParamValue>;

/// Documentation of one parameter of a family.
#[derive(Debug, Clone, Copy)]
pub struct ParamInfo {
    /// Name in YAML.
    pub name: &'static str,
    /// What it means.
    pub summary: &'static str,
    /// Valid words, empty for numbers.
    pub choices: &'static [&'static str],
    /// Default when omitted, `None` when required.
    pub default: Option<&'static str>,
}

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
    /// The YAML name, e.g. `pnorm`.
    fn name(&self) -> &'static str;
    /// One-line description for `cablebench list-methods`.
    fn summary(&self) -> &'static str;
    /// The parameters the family accepts.
    fn params(&self) -> &'static [ParamInfo];
    /// Builds one variant from scalar parameters (after list expansion).
    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError>;
    /// Parameter sets the conformance suite checks; should cover every code path.
    fn conformance_variants(&self) -> Vec<ParamMap>;
}

/// Checks that `params` only names parameters of `info`, and returns the value of `name` or
/// its default.
pub fn param_or_default(
    family: &'static str,
    info: &'static [ParamInfo],
    params: &ParamMap,
    name: &'static str,
) -> Result<Option<ParamValue>, ParamError> {
    for key in params.keys() {
        if !info.iter().any(|p| p.name == key) {
            return Err(ParamError::UnknownParam {
                family,
                name: key.clone(),
                valid: info.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
            });
        }
    }
    let spec = info
        .iter()
        .find(|p| p.name == name)
        .expect("families only ask for parameters they declare");
    Ok(match params.get(name) {
        Some(v) => Some(v.clone()),
        None => spec.default.map(|d| ParamValue::Text(d.to_string())),
    })
}

/// Reads a word parameter constrained to `choices`.
pub fn word_param(
    family: &'static str,
    info: &'static [ParamInfo],
    params: &ParamMap,
    name: &'static str,
) -> Result<String, ParamError> {
    let choices = info
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.choices)
        .unwrap_or(&[]);
    match param_or_default(family, info, params, name)? {
        None => Err(ParamError::Missing { family, name }),
        Some(ParamValue::Text(t)) if choices.contains(&t.as_str()) => Ok(t),
        Some(other) => Err(ParamError::BadValue {
            family,
            name,
            message: format!("`{other}` is not one of: {}", choices.join(", ")),
        }),
    }
}
