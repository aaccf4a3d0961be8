//! Time integration of the assembled linear system.
