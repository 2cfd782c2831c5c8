//! The viewer SDK, as the recorder uses it: Rerun's SDK crates (`re_sdk`, its types and its
//! `.rrd` decoder) under the paths the `rerun` crate gives them, so the recorder reads
//! `rerun::Points3D` as Rerun's own documentation does.
//!
//! The `rerun` crate is a facade over exactly these crates, but whatever its features it also
//! depends on Rerun's data-platform client (`re_redap_client`: sign-in over HTTPS, whose TLS
//! stack brings aws-lc, a C library built from source, and a chunk store and query engine). A
//! recorder that writes a file or streams to a viewer on this machine uses none of it; leaving
//! the facade out takes about seventy crates and that C build off every cold build. The SDK
//! crates are pinned to the same release (`=0.36.3`) in the workspace's `Cargo.toml`.

pub use re_sdk::*;
pub use re_sdk_types::archetypes::*;
pub use re_sdk_types::{components, datatypes};

pub use re_sdk::log::TimeColumn;
pub use re_sdk_types::components::{FillMode, MediaType, TextLogLevel};
pub use re_sdk_types::datatypes::Quaternion;

/// The crates the SDK is built on, as the `rerun` crate re-exports them.
pub mod external {
    pub use re_sdk::external::*;
    pub use re_sdk_types;
}
