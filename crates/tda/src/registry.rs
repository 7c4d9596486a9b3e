//! The explicit list of method families. Adding a method: one file in `methods/`, one line here.

use crate::method::{MethodFamily, ParamError, ParamMap};
use crate::methods::{
    analytic_centre::AnalyticCentreFamily,
    barycenter::BarycenterFamily,
    capacity_margin::CapacityMarginFamily,
    closed_form::ClosedFormFamily,
    optimally_safe::OptimallySafeFamily,
    pnorm::PNormFamily,
    projection::{AlternatingProjectionFamily, DykstraFamily},
    wrench_closure::WrenchClosureFamily,
    wrench_feasible::WrenchFeasibleFamily,
};
use crate::TensionDistribution;

/// Every method family, in `list-methods` order.
pub const REGISTRY: &[&dyn MethodFamily] = &[
    &PNormFamily,
    &BarycenterFamily,
    &ClosedFormFamily,
    &OptimallySafeFamily,
    &AnalyticCentreFamily,
    &DykstraFamily,
    &AlternatingProjectionFamily,
    &WrenchFeasibleFamily,
    &CapacityMarginFamily,
    &WrenchClosureFamily,
];

/// The family called `name`.
pub fn family(name: &str) -> Result<&'static dyn MethodFamily, ParamError> {
    REGISTRY
        .iter()
        .copied()
        .find(|f| f.name() == name)
        .ok_or_else(|| ParamError::UnknownFamily {
            name: name.to_string(),
            valid: REGISTRY
                .iter()
                .map(|f| f.name())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Builds one method variant from a family name and scalar parameters.
pub fn build_method(
    name: &str,
    params: &ParamMap,
) -> Result<Box<dyn TensionDistribution>, ParamError> {
    family(name)?.build(params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn family_names_and_variant_ids_are_unique() {
        let names: HashSet<_> = REGISTRY.iter().map(|f| f.name()).collect();
        assert_eq!(names.len(), REGISTRY.len());
        let mut ids = HashSet::new();
        // A parameter name means one type across families: it is one summary column.
        let mut kinds = std::collections::HashMap::new();
        for fam in REGISTRY {
            for p in fam.params() {
                let number = matches!(p.kind, crate::ParamKind::Number);
                assert_eq!(*kinds.entry(p.name).or_insert(number), number, "{}", p.name);
            }
            if let Some(axis) = fam.spec().sweep {
                let p = fam
                    .spec()
                    .param(axis)
                    .expect("the sweep axis is a parameter");
                assert!(
                    matches!(p.kind, crate::ParamKind::Number),
                    "{axis} is not numeric"
                );
            }
            for params in fam.conformance_variants() {
                let m = fam.build(&params).unwrap();
                assert!(ids.insert(m.id().to_string()), "duplicate id {}", m.id());
                assert!(!m.describe().is_empty());
            }
        }
        assert!(ids.contains("pnorm-p3-lower-mid"));
        assert!(ids.contains("pnorm-pinf-none-zero-general"));
    }

    #[test]
    fn unknown_names_list_the_valid_choices() {
        let err = build_method("pnrom", &ParamMap::new())
            .unwrap_err()
            .to_string();
        assert!(err.contains("pnorm") && err.contains("barycenter"), "{err}");
        let mut params = ParamMap::new();
        params.insert("p".into(), crate::ParamValue::Number(3.0));
        params.insert("constraint".into(), crate::ParamValue::Text("upper".into()));
        let err = build_method("pnorm", &params).unwrap_err().to_string();
        assert!(err.contains("none, lower, box"), "{err}");
        params.insert("constraint".into(), crate::ParamValue::Text("lower".into()));
        params.insert("q".into(), crate::ParamValue::Number(1.0));
        let err = build_method("pnorm", &params).unwrap_err().to_string();
        assert!(err.contains("no parameter `q`"), "{err}");
        params.remove("q");
        params.insert("p".into(), crate::ParamValue::Number(0.5));
        assert!(build_method("pnorm", &params).is_err());
    }
}
