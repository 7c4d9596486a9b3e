//! Numerical building blocks shared by the methods: exact small LPs, half-plane polygons,
//! Newton in the nullspace (general and allocation-free for redundancy 2), the Cadzow minimum-effort algorithm, and the Clarabel general path.

pub mod cadzow;
pub mod general;
pub mod lp;
pub mod nullspace;
pub mod planar;
pub mod polygon;
