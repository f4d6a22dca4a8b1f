//! Shared helpers of rpr's cross-crate integration tests (in `tests/tests/`).

/// The workspace root (where `configs/` lives).
pub fn workspace_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The generator of the peer comparisons' random states (reproducible uniform numbers
/// without another dependency): rpr-dh's one SplitMix64.
pub use rpr_dh::rng::SplitMix64;
