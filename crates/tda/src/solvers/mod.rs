//! Numerical building blocks shared by the methods: the 8-cable QR of Wᵀ on arrays
//! (`householder`, the fixed cost of every pose), exact small LPs (a dual simplex for any
//! size, a primal edge walk for the three-variable LPs of 8 cables), damped Newton (one
//! implementation for every point type), the nullspace paths for any redundancy and their
//! allocation-free forms for redundancy 1 (`segment`: one λ) and 2 (`planar`, with the
//! feasible polygon), the Cadzow minimum-effort algorithm, the explicit feasible polytope of
//! any redundancy up to 6 (`polytope`: vertices, volume, centroid), the nearest point of a
//! polytope (`nearest`: the 2-norm with limits for any redundancy), the log-barrier method for
//! the other finite p-norms with limits (`barrier`), and the Clarabel general path.

pub mod barrier;
pub mod cadzow;
pub mod general;
pub mod householder;
pub mod lp;
pub mod minimax;
pub mod nearest;
pub mod newton;
pub mod nullspace;
pub mod planar;
pub mod polytope;
pub mod segment;
