//! Numerical building blocks shared by the methods: the 8-cable QR of Wᵀ on arrays
//! (`householder`, the fixed cost of every pose), exact small LPs (a dual simplex for any
//! size, a primal edge walk for the three-variable LPs of 8 cables), damped Newton (one
//! implementation for every point type), the nullspace paths for any redundancy and their
//! allocation-free forms for redundancy 1 (`segment`: one λ) and 2 (`planar`, with the
//! feasible polygon), the Cadzow minimum-effort algorithm, the explicit feasible polytope of
//! any redundancy up to 6 (`polytope`: vertices, volume, centroid), the nearest point of a
//! polytope (`nearest`: the 2-norm with limits for any redundancy), the log-barrier method for
//! the other finite p-norms with limits (`barrier`), and the Clarabel general path.

/// Defines `$name`, which runs the `#[inline(always)]` function `$body` compiled for AVX2 (as
/// `$avx2`) on a CPU that has it, chosen at run time, and its portable build elsewhere. The
/// AVX2 build enables no FMA (a fused multiply-add rounds once where the portable build
/// rounds twice) and the body fixes the order of every sum, so both give the same bits; each
/// use has a test that holds this. For the hottest kernels: the binary targets baseline
/// x86-64, whose registers are two doubles wide.
///
/// With `= $avx2 | $avx512 => $body`, a third build for AVX-512F (no FMA either: LLVM fuses no
/// multiply-add Rust does not ask for) is tried first: for the lane kernels, whose arrays of
/// eight doubles fill one AVX-512 register.
macro_rules! avx2_dispatch {
    (
        $(#[$attr:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty
            = $avx2:ident => $body:ident;
    ) => {
        $(#[$attr])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            $crate::solvers::avx2_dispatch!(@try "avx2", $avx2($($arg),*));
            $body($($arg),*)
        }
        $crate::solvers::avx2_dispatch!(
            @build "avx2", "AVX2", $name, $avx2($($arg: $ty),*) -> $ret = $body
        );
    };
    (
        $(#[$attr:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty
            = $avx2:ident | $avx512:ident => $body:ident;
    ) => {
        $(#[$attr])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            $crate::solvers::avx2_dispatch!(@try "avx512f", $avx512($($arg),*));
            $crate::solvers::avx2_dispatch!(@try "avx2", $avx2($($arg),*));
            $body($($arg),*)
        }
        $crate::solvers::avx2_dispatch!(
            @build "avx2", "AVX2", $name, $avx2($($arg: $ty),*) -> $ret = $body
        );
        $crate::solvers::avx2_dispatch!(
            @build "avx512f", "AVX-512F", $name, $avx512($($arg: $ty),*) -> $ret = $body
        );
    };
    // The call of one build where the CPU has its feature.
    (@try $feature:tt, $build:ident($($arg:ident),*)) => {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!($feature) {
            #[allow(unsafe_code)]
            // SAFETY: the CPU has the build's feature, detected just above (the only
            // requirement of the call).
            return unsafe { $build($($arg),*) };
        }
    };
    // One build: the body compiled with a target feature.
    (
        @build $feature:tt, $label:tt, $name:ident,
        $build:ident($($arg:ident: $ty:ty),*) -> $ret:ty = $body:ident
    ) => {
        #[doc = concat!("[`", stringify!($name), "`] compiled for ", $label, " (no FMA).")]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        fn $build($($arg: $ty),*) -> $ret {
            $body($($arg),*)
        }
    };
}
pub(crate) use avx2_dispatch;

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
