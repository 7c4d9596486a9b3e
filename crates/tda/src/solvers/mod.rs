//! Numerical building blocks shared by the methods: exact small LPs, damped Newton (one
//! implementation for every point type), the nullspace paths for any redundancy and their
//! allocation-free redundancy-2 form with its feasible polygon, the Cadzow minimum-effort
//! algorithm, and the Clarabel general path.

pub mod cadzow;
pub mod general;
pub mod lp;
pub mod newton;
pub mod nullspace;
pub mod planar;
