//! The square root every algorithm uses. IEEE 754 rounds it correctly, so every
//! implementation gives the same bits; this picks the fastest one available. With `std` it is
//! `f64::sqrt` (LLVM's intrinsic: `sqrtsd`/`vsqrtsd` on x86, `f64.sqrt` in wasm). Without it,
//! `libm::sqrt`, whose x86 version is inline assembly in the legacy SSE encoding: in code
//! built for AVX (`-C target-cpu=native`) every call then pays an SSE/AVX transition, which
//! made a whole RK4 step of ur5 twice as slow.

/// `√x` (NaN for x < 0).
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}
