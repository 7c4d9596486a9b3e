//! One file per method family. Register a new family in [`crate::registry::REGISTRY`].

pub mod analytic_centre;
pub mod barycenter;
pub mod capacity_margin;
pub mod closed_form;
pub mod dynamic_feasible;
pub mod external;
pub mod interference_free;
pub mod optimally_safe;
pub mod pnorm;
pub mod projection;
pub mod static_workspace;
pub mod wrench_closure;
pub mod wrench_feasible;
