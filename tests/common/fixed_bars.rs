//! A coach text that loads at any mode cut-off, for the tests and benches that need only the
//! state size of the 1000 Hz model (one copy, included by both).

#![allow(dead_code)]

/// The coach text, with `bars-12hz`'s bars at the stiffness they are sized to at the default
/// cut-off (300 Hz) when the file's 12 Hz target is refused at `cutoff`: at 1000 Hz the first
/// symmetric bending is not continuous in the bar stiffness (another mode takes the label, the
/// sizing ends at 10.64 Hz); only the state size matters here.
pub fn fixed_bars(text: &str, path: &std::path::Path, cutoff: f64) -> String {
    if railride::model::VehicleModel::from_text(text.to_string(), path, Some("bars-12hz")).is_ok() {
        return text.to_string();
    }
    assert_eq!(cutoff, 1000.0, "only the 1000 Hz cut-off misses the target");
    let sized = railride::model::VehicleModel::load(path, Some("bars-12hz")).unwrap();
    let k = sized
        .params()
        .bars
        .as_ref()
        .unwrap()
        .effective_stiffness_n_m;
    text.replacen(
        "target_bending_hz = 12.0",
        &format!("axial_stiffness_n_m = {k:e}"),
        1,
    )
}
