//! Helpers shared by this crate's integration tests.

use cablebench_model::Vector3;

/// A deterministic generator (a 64-bit linear congruential one, its top 53 bits as the value).
pub struct Lcg(pub u64);

impl Lcg {
    /// The next value, uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A point uniform in the cube of side `size` centred on `centre`.
    pub fn point(&mut self, centre: Vector3<f64>, size: f64) -> Vector3<f64> {
        centre + Vector3::new(self.next() - 0.5, self.next() - 0.5, self.next() - 0.5) * size
    }
}
