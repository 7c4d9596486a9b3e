//! One file per method family. Register a new family in [`crate::registry::REGISTRY`].

pub mod barycenter;
pub mod closed_form;
pub mod pnorm;
