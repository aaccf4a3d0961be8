//! SVG plots (placeholder, filled below).
