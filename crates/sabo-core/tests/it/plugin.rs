//! The worked plugin example (`examples/band_push.rs`) compiles against the
//! public API and does what it says.

#[path = "../../examples/band_push.rs"]
mod band_push;

#[test]
fn band_push_moves_only_the_band() {
    let (moved, still, expected) = band_push::demo();
    // Symplectic Euler under a constant force travels sum_k k dt^2 F/m =
    // F t^2 / 2m (1 + dt/t): relative error dt/t = 1e-4 at t = 1 s.
    assert!(
        (moved - expected).abs() <= 1.5e-4 * expected,
        "moved {moved}, expected {expected}"
    );
    assert_eq!(still, 0.0, "a particle outside the band must not move");
}
