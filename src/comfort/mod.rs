//! Comfort indices: EN 12299 `N_MV^Z`, ISO 2631 `a_w`, Sperling `Wz`.

mod error;

pub use error::ComfortError;
