//! The explicit list of method families. Adding a method: one file in `methods/`, one line here.

use crate::method::{MethodFamily, MethodMeta, ParamError, ParamMap};
use crate::methods::{
    analytic_centre::AnalyticCentreFamily,
    barycenter::BarycenterFamily,
    capacity_margin::CapacityMarginFamily,
    closed_form::ClosedFormFamily,
    dynamic_feasible::DynamicFeasibleFamily,
    external::ExternalFamily,
    interference_free::InterferenceFreeFamily,
    optimally_safe::OptimallySafeFamily,
    pnorm::PNormFamily,
    projection::{AlternatingProjectionFamily, DykstraFamily},
    static_workspace::StaticWorkspaceFamily,
    wrench_closure::WrenchClosureFamily,
    wrench_feasible::WrenchFeasibleFamily,
};
use crate::TensionDistribution;

/// Every method family, in `list-methods` order: the families that always run first (an
/// experiment does not list them; every plan starts with their one variant each).
pub const REGISTRY: &[&dyn MethodFamily] = &[
    &StaticWorkspaceFamily,
    &PNormFamily,
    &BarycenterFamily,
    &ClosedFormFamily,
    &OptimallySafeFamily,
    &AnalyticCentreFamily,
    &DykstraFamily,
    &AlternatingProjectionFamily,
    &ExternalFamily,
    &WrenchFeasibleFamily,
    &CapacityMarginFamily,
    &WrenchClosureFamily,
    &DynamicFeasibleFamily,
    &InterferenceFreeFamily,
];

/// The family called `name`.
pub fn family(name: &str) -> Result<&'static dyn MethodFamily, ParamError> {
    REGISTRY
        .iter()
        .copied()
        .find(|f| f.name() == name)
        .ok_or_else(|| ParamError::UnknownFamily {
            name: name.to_string(),
            // The families an experiment may list: those that always run are not among them.
            valid: REGISTRY
                .iter()
                .filter(|f| !f.always_runs())
                .map(|f| f.name())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// The families every run includes without being listed ([`MethodFamily::always_runs`]), in
/// result order: the static-workspace test, the run's reference workspace.
pub fn always_run() -> impl Iterator<Item = &'static dyn MethodFamily> {
    REGISTRY.iter().copied().filter(|f| f.always_runs())
}

/// Whether `meta`'s family is one that always runs.
pub fn runs_always(meta: &MethodMeta) -> bool {
    always_run().any(|f| std::ptr::eq(f.spec(), meta.family))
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

    /// The always-run family is the static-workspace test, whose id result files and the
    /// manifest's `reference_workspace` name; it has no parameters (one variant).
    #[test]
    fn the_always_run_family_is_the_reference_workspace() {
        let always: Vec<_> = always_run().collect();
        assert_eq!(always.len(), 1);
        assert_eq!(always[0].name(), cablebench_results::STATIC_WORKSPACE_ID);
        assert!(always[0].params().is_empty());
        let m = always[0].build(&ParamMap::new()).unwrap();
        assert_eq!(m.id(), cablebench_results::STATIC_WORKSPACE_ID);
        assert!(runs_always(m.meta()));
        let p2 = ParamMap::from([
            ("p".to_string(), crate::ParamValue::Number(2.0)),
            (
                "constraint".to_string(),
                crate::ParamValue::Text("none".into()),
            ),
        ]);
        assert!(!runs_always(build_method("pnorm", &p2).unwrap().meta()));
        assert!(matches!(
            family(always[0].name()),
            Ok(f) if f.always_runs()
        ));
    }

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
