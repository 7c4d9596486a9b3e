//! The poses of a pose set, addressed by index: explicit lists (lists, trajectory samples) are
//! stored, grids are not. A grid of positions crossed with orientations is its axes and its
//! orientations, and pose `i` is computed from `i`, so a box of hundreds of millions of poses
//! costs a few kilobytes until a batch of it is solved.

use cablebench_model::{Pose, UnitQuaternion, Vector3};
use std::borrow::Cow;
use std::ops::Range;

/// The poses of a pose set, in pose-id order.
#[derive(Debug, Clone, PartialEq)]
pub enum Poses {
    /// Stored poses.
    Listed(Vec<Pose>),
    /// Every `(x, y, z, orientation)` of the axes, x slowest and the orientation fastest (the
    /// order of MATLAB-style nested loops over x, y, z, then the orientations).
    Grid {
        /// x values.
        xs: Vec<f64>,
        /// y values.
        ys: Vec<f64>,
        /// z values.
        zs: Vec<f64>,
        /// Orientations per position, yaw fastest.
        orientations: Vec<UnitQuaternion<f64>>,
    },
}

impl Poses {
    /// Number of poses.
    pub fn len(&self) -> usize {
        match self {
            Poses::Listed(p) => p.len(),
            Poses::Grid {
                xs,
                ys,
                zs,
                orientations,
            } => xs.len() * ys.len() * zs.len() * orientations.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Pose `i` (`i < len()`).
    pub fn get(&self, i: usize) -> Pose {
        match self {
            Poses::Listed(p) => p[i],
            Poses::Grid {
                xs,
                ys,
                zs,
                orientations,
            } => {
                let (rest, o) = (i / orientations.len(), i % orientations.len());
                let (rest, z) = (rest / zs.len(), rest % zs.len());
                let (x, y) = (rest / ys.len(), rest % ys.len());
                Pose {
                    position: Vector3::new(xs[x], ys[y], zs[z]),
                    orientation: orientations[o],
                }
            }
        }
    }

    /// The poses of `range`: borrowed when stored, computed for a grid.
    pub fn slice(&self, range: Range<usize>) -> Cow<'_, [Pose]> {
        match self {
            Poses::Listed(p) => Cow::Borrowed(&p[range]),
            Poses::Grid { .. } => Cow::Owned(range.map(|i| self.get(i)).collect()),
        }
    }

    /// The z levels of a grid, ascending and distinct (its workspace profile's levels);
    /// `None` for stored poses.
    pub fn z_levels(&self) -> Option<Vec<f64>> {
        match self {
            Poses::Listed(_) => None,
            Poses::Grid { zs, .. } => {
                let mut levels = zs.clone();
                levels.sort_by(f64::total_cmp);
                levels.dedup();
                Some(levels)
            }
        }
    }

    /// Keeps the first `n` poses (a grid becomes the list of them).
    pub fn truncate(&mut self, n: usize) {
        match self {
            Poses::Listed(p) => p.truncate(n),
            Poses::Grid { .. } => {
                let kept = self.slice(0..n.min(self.len())).into_owned();
                *self = Poses::Listed(kept);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_addresses_the_poses_of_nested_loops() {
        let orientations = vec![
            UnitQuaternion::identity(),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
        ];
        let (xs, ys, zs) = (
            vec![-1.0, 0.0, 1.0],
            vec![2.0, 3.0],
            vec![0.5, 1.0, 1.5, 2.0],
        );
        // The loops the grid stands for, written out.
        let mut looped = Vec::new();
        for &x in &xs {
            for &y in &ys {
                for &z in &zs {
                    for &q in &orientations {
                        looped.push(Pose {
                            position: Vector3::new(x, y, z),
                            orientation: q,
                        });
                    }
                }
            }
        }
        let grid = Poses::Grid {
            xs,
            ys,
            zs,
            orientations,
        };
        assert_eq!(grid.len(), looped.len());
        assert_eq!(
            (0..grid.len()).map(|i| grid.get(i)).collect::<Vec<_>>(),
            looped
        );
        assert_eq!(grid.slice(5..17).as_ref(), &looped[5..17]);
        let listed = Poses::Listed(looped.clone());
        assert!(matches!(listed.slice(3..9), Cow::Borrowed(_)));
        assert_eq!(listed.get(7), looped[7]);
        let mut first = grid.clone();
        first.truncate(5);
        assert_eq!(first, Poses::Listed(looped[..5].to_vec()));
    }
}
