//! A required wrench set: the convex set of wrenches a pose must be able to balance, by its
//! vertices, and for an axis-aligned box also by its centre and half-widths, so that its support
//! along a direction has a closed form (what makes the capacity margin cheap).

use crate::factorization::ProblemError;
use nalgebra::Vector6;
use std::sync::Arc;

/// A convex set of wrenches: the hull of its vertices; for a box, `center ± half_widths`.
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchSet {
    vertices: Arc<[Vector6<f64>]>,
    cuboid: Option<(Vector6<f64>, Vector6<f64>)>,
}

impl WrenchSet {
    /// The convex hull of `vertices`; refused when empty or not finite.
    pub fn points(vertices: Vec<Vector6<f64>>) -> Result<WrenchSet, ProblemError> {
        if vertices.is_empty() {
            return Err(ProblemError::EmptyWrenchSet);
        }
        if !vertices.iter().all(|w| w.iter().all(|v| v.is_finite())) {
            return Err(ProblemError::NotFinite("the required wrench set"));
        }
        Ok(WrenchSet {
            vertices: vertices.into(),
            cuboid: None,
        })
    }

    /// The axis-aligned box `center ± half_widths`: one vertex per sign pattern of the
    /// components with a positive half-width (at most 64). Refused when not finite or when a
    /// half-width is negative.
    pub fn cuboid(
        center: Vector6<f64>,
        half_widths: Vector6<f64>,
    ) -> Result<WrenchSet, ProblemError> {
        if !center
            .iter()
            .chain(half_widths.iter())
            .all(|v| v.is_finite())
        {
            return Err(ProblemError::NotFinite("the required wrench set"));
        }
        if let Some(k) = half_widths.iter().position(|&h| h < 0.0) {
            return Err(ProblemError::NegativeHalfWidth {
                component: k,
                value: half_widths[k],
            });
        }
        let generators: Vec<Vector6<f64>> = (0..6)
            .filter(|&i| half_widths[i] > 0.0)
            .map(|i| Vector6::ith(i, half_widths[i]))
            .collect();
        Ok(WrenchSet {
            vertices: zonotope_vertices(&center, &generators).into(),
            cuboid: Some((center, half_widths)),
        })
    }

    /// The vertices (for a box, every sign pattern; for points, as given).
    pub fn vertices(&self) -> &[Vector6<f64>] {
        &self.vertices
    }

    /// The centre and half-widths when the set is a box.
    pub(crate) fn as_cuboid(&self) -> Option<(&Vector6<f64>, &Vector6<f64>)> {
        self.cuboid.as_ref().map(|(c, h)| (c, h))
    }

    /// The set `{about − v : v in this set}` (a box stays a box): what `W f` must equal when
    /// `about` is the wrench of gravity and each member an external wrench.
    pub fn reflected(&self, about: &Vector6<f64>) -> WrenchSet {
        WrenchSet {
            vertices: self.vertices.iter().map(|v| about - v).collect(),
            cuboid: self.cuboid.map(|(c, h)| (about - c, h)),
        }
    }
}

/// The points `center + Σ_k ±g_k`, one per sign pattern of the generators (bit k of the index
/// set: `+g_k`): the candidate vertices of a zonotope (every vertex of a box when the
/// generators are its half-widths along the axes).
pub(crate) fn zonotope_vertices(
    center: &Vector6<f64>,
    generators: &[Vector6<f64>],
) -> Vec<Vector6<f64>> {
    (0..1u32 << generators.len())
        .map(|mask| {
            generators.iter().enumerate().fold(*center, |v, (bit, g)| {
                if mask & (1 << bit) != 0 {
                    v + g
                } else {
                    v - g
                }
            })
        })
        .collect()
}
