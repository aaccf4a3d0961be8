//! The words of the EN 12299, ISO 2631-1 and Sperling scales at their boundaries.

use railride::comfort::{
    en12299_scale, iso2631_scale, sperling_comfort_scale, sperling_quality_scale,
};

/// EN 12299 N_MV scale: < 1, 1–2, 2–4, 4–5, ≥ 5 (reference/comfort.md §2).
#[test]
fn en12299_words() {
    assert_eq!(en12299_scale(0.99), "very comfortable");
    assert_eq!(en12299_scale(1.0), "comfortable");
    assert_eq!(en12299_scale(3.99), "medium");
    assert_eq!(en12299_scale(4.0), "uncomfortable");
    assert_eq!(en12299_scale(5.0), "very uncomfortable");
}

/// ISO 2631-1 Annex C: overlapping bands give both words.
#[test]
fn iso2631_words() {
    assert_eq!(iso2631_scale(0.3), "not uncomfortable");
    assert_eq!(iso2631_scale(0.4), "a little uncomfortable");
    assert_eq!(
        iso2631_scale(0.55),
        "a little uncomfortable to fairly uncomfortable"
    );
    assert_eq!(iso2631_scale(0.7), "fairly uncomfortable");
    assert_eq!(iso2631_scale(0.9), "fairly uncomfortable to uncomfortable");
    assert_eq!(iso2631_scale(1.1), "uncomfortable");
    assert_eq!(iso2631_scale(1.4), "uncomfortable to very uncomfortable");
    assert_eq!(iso2631_scale(1.8), "very uncomfortable");
    assert_eq!(
        iso2631_scale(2.2),
        "very uncomfortable to extremely uncomfortable"
    );
    assert_eq!(iso2631_scale(3.0), "extremely uncomfortable");
}

/// Sperling comfort and quality scales take the words of the highest point reached.
#[test]
fn sperling_words() {
    assert_eq!(sperling_comfort_scale(0.5), "below just noticeable");
    assert_eq!(sperling_comfort_scale(1.5), "just noticeable");
    assert_eq!(sperling_comfort_scale(2.2), "clearly noticeable");
    assert_eq!(
        sperling_comfort_scale(2.7),
        "more pronounced but not unpleasant"
    );
    assert_eq!(
        sperling_comfort_scale(3.1),
        "strong, irregular, but still tolerable"
    );
    assert_eq!(sperling_comfort_scale(3.3), "very irregular");
    assert_eq!(
        sperling_comfort_scale(3.6),
        "extremely irregular, unpleasant, not tolerable for a long time"
    );
    assert_eq!(
        sperling_comfort_scale(4.2),
        "extremely unpleasant, harmful for long exposure"
    );
    assert_eq!(sperling_quality_scale(1.5), "very good");
    assert_eq!(sperling_quality_scale(2.5), "good");
    assert_eq!(sperling_quality_scale(3.5), "satisfactory");
    assert_eq!(sperling_quality_scale(4.2), "acceptable for running");
    assert_eq!(sperling_quality_scale(4.7), "not acceptable for running");
    assert_eq!(sperling_quality_scale(5.0), "dangerous");
}
