//! Tension-distribution (redundancy-resolution) methods for cable-driven parallel robots.
//!
//! A [`Problem`] is one pose: the wrench matrix W, the required wrench w and the tension
//! limits, with the factorization of W computed once and shared by every method. A method
//! implements [`TensionDistribution`] and is built from YAML-style parameters by a
//! [`MethodFamily`] listed in the explicit [`registry::REGISTRY`]. [`static_workspace`] decides
//! whether any admissible tension exists (paper Eq. 9).
//!
//! Numerical outcomes are statuses ([`Status`]), never errors and never panics.

pub mod admissibility;
pub mod clock;
pub mod constraint;
pub mod factorization;
pub mod method;
pub mod methods;
pub mod outcome;
pub mod plugin;
pub mod problem;
pub mod registry;
pub mod settings;
pub mod shared;
pub mod solvers;
pub mod static_workspace;
pub mod workloads;
pub mod wrench_set;

pub use admissibility::{
    assess, checked_status, force_distribution, is_admissible, judge, residual, Assessment,
    DEFAULT_TOLERANCE,
};
pub use factorization::{Nullspace, ProblemError};
pub use method::{
    format_number, resolve_params, runs_on, Choice, Constraint, FamilyRole, FamilySpec, IdStyle,
    MethodFamily, MethodMeta, OutputInfo, ParamError, ParamInfo, ParamKind, ParamMap, ParamValue,
    Params, PoseData, Reference, TensionDistribution,
};
pub use outcome::{Solution, Status};
pub use problem::{PoseInputs, Problem};
pub use registry::{always_run, build_method, family, runs_always, REGISTRY};
pub use settings::{SettingInfo, SettingKind, Settings, SettingsError};
pub use solvers::householder::LANES;
pub use static_workspace::{static_workspace, FeasibilityPath, FeasibilityResult};
pub use wrench_set::WrenchSet;
