//! The words of each comfort scale.

/// EN 12299 mean-comfort scale for `N_MV` (and `N_VA`, `N_VD`): each band's lower bound and
/// word, `< 1` very comfortable, `[1, 2)` comfortable, `[2, 4)` medium, `[4, 5)` uncomfortable,
/// `≥ 5` very uncomfortable.
pub const EN12299_BANDS: [(f64, &str); 5] = [
    (0.0, "very comfortable"),
    (1.0, "comfortable"),
    (2.0, "medium"),
    (4.0, "uncomfortable"),
    (5.0, "very uncomfortable"),
];

/// The word of the EN 12299 mean-comfort scale ([`EN12299_BANDS`]) for `n` (a value that is
/// not a number is past every bound: very uncomfortable).
pub fn en12299_scale(n: f64) -> &'static str {
    let [b0, b1, b2, b3, b4] = EN12299_BANDS;
    if n < b1.0 {
        b0.1
    } else if n < b2.0 {
        b1.1
    } else if n < b3.0 {
        b2.1
    } else if n < b4.0 {
        b3.1
    } else {
        b4.1
    }
}

/// ISO 2631-1:1997 (Annex C) reaction to the overall weighted rms `a_w` (m/s²).
///
/// The standard's bands overlap on purpose (`< 0.315` not uncomfortable, `0.315–0.63` a little,
/// `0.5–1` fairly, `0.8–1.6` uncomfortable, `1.25–2.5` very, `> 2` extremely uncomfortable);
/// a value inside an overlap gets both words, e.g. `a little uncomfortable to fairly
/// uncomfortable` for 0.5 ≤ a_w < 0.63.
pub fn iso2631_scale(a_w: f64) -> &'static str {
    if a_w < 0.315 {
        "not uncomfortable"
    } else if a_w < 0.5 {
        "a little uncomfortable"
    } else if a_w < 0.63 {
        "a little uncomfortable to fairly uncomfortable"
    } else if a_w < 0.8 {
        "fairly uncomfortable"
    } else if a_w < 1.0 {
        "fairly uncomfortable to uncomfortable"
    } else if a_w < 1.25 {
        "uncomfortable"
    } else if a_w < 1.6 {
        "uncomfortable to very uncomfortable"
    } else if a_w < 2.0 {
        "very uncomfortable"
    } else if a_w < 2.5 {
        "very uncomfortable to extremely uncomfortable"
    } else {
        "extremely uncomfortable"
    }
}

/// Sperling ride-comfort scale for `Wz` (B_S weighting): a value takes the words of the highest
/// scale point it reaches (1 just noticeable, 2 clearly noticeable, 2.5 more pronounced but not
/// unpleasant, 3 strong, irregular, but still tolerable, 3.25 very irregular, 3.5 extremely
/// irregular, unpleasant, annoying, not tolerable for a long time, 4 extremely unpleasant,
/// harmful for long exposure); below 1, `below just noticeable`.
pub fn sperling_comfort_scale(wz: f64) -> &'static str {
    if wz < 1.0 {
        "below just noticeable"
    } else if wz < 2.0 {
        "just noticeable"
    } else if wz < 2.5 {
        "clearly noticeable"
    } else if wz < 3.0 {
        "more pronounced but not unpleasant"
    } else if wz < 3.25 {
        "strong, irregular, but still tolerable"
    } else if wz < 3.5 {
        "very irregular"
    } else if wz < 4.0 {
        "extremely irregular, unpleasant, not tolerable for a long time"
    } else {
        "extremely unpleasant, harmful for long exposure"
    }
}

/// Sperling ride-quality scale for `Wz` (B_W weighting): 1 very good, 2 good, 3 satisfactory,
/// 4 acceptable for running, 4.5 not acceptable for running, 5 dangerous; a value takes the
/// words of the highest point it reaches (below 2: very good).
pub fn sperling_quality_scale(wz: f64) -> &'static str {
    if wz < 2.0 {
        "very good"
    } else if wz < 3.0 {
        "good"
    } else if wz < 4.0 {
        "satisfactory"
    } else if wz < 4.5 {
        "acceptable for running"
    } else if wz < 5.0 {
        "not acceptable for running"
    } else {
        "dangerous"
    }
}
