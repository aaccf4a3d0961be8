//! The words of parameter paths: a key's unit, the paths closest to a mistyped one.

/// The unit of a key, from its suffix (`docs/params.md` lists the convention); a few keys
/// whose suffix reads two ways are named whole.
pub fn unit_of(key: &str) -> &'static str {
    const WHOLE: &[(&str, &str)] = &[
        ("static_moment_n_m", "N·m"),
        ("rotary_inertia_kg_m", "kg·m"),
        ("mass_per_length_kg_m", "kg/m"),
    ];
    const SUFFIX: &[(&str, &str)] = &[
        ("_n_s_m", "N·s/m"),
        ("_n_m3", "N/m³"),
        ("_n_m2", "N·m²"),
        ("_n_m", "N/m"),
        ("_kg_m3", "kg/m³"),
        ("_kg_m2", "kg·m²"),
        ("_kg_m", "kg/m"),
        ("_m_s", "m/s"),
        ("_mpa", "MPa"),
        ("_pa", "Pa"),
        ("_hz", "Hz"),
        ("_kg", "kg"),
        ("_m", "m"),
        ("_n", "N"),
        ("_s", "s"),
    ];
    if let Some((_, u)) = WHOLE.iter().find(|(k, _)| *k == key) {
        return u;
    }
    SUFFIX
        .iter()
        .find(|(s, _)| key.ends_with(s))
        .map_or("", |(_, u)| u)
}

/// The `n` paths of `known` closest to `path` (edit distance, ties in list order).
pub(super) fn closest(path: &str, known: &[String], n: usize) -> Vec<String> {
    let mut scored: Vec<(usize, usize, &String)> = known
        .iter()
        .enumerate()
        .map(|(i, k)| (edit_distance(path, k), i, k))
        .collect();
    scored.sort();
    scored
        .into_iter()
        .take(n)
        .map(|(_, _, k)| k.clone())
        .collect()
}

/// Levenshtein distance over characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let up = row[j + 1];
            row[j + 1] = (diag + usize::from(ca != *cb)).min(up + 1).min(row[j] + 1);
            diag = up;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_follow_the_suffix() {
        assert_eq!(unit_of("secondary_damping_n_s_m"), "N·s/m");
        assert_eq!(unit_of("bending_stiffness_n_m2"), "N·m²");
        assert_eq!(unit_of("stiffness_n_m"), "N/m");
        assert_eq!(unit_of("static_moment_n_m"), "N·m");
        assert_eq!(unit_of("mount_tuned_hz"), "Hz");
        assert_eq!(unit_of("loss_factor"), "");
        assert_eq!(unit_of("x1_m"), "m");
    }

    #[test]
    fn closest_ranks_by_edit_distance() {
        let known: Vec<String> = [
            "carbody.mass_kg",
            "carbody.length_m",
            "bogies.frame_mass_kg",
        ]
        .map(String::from)
        .to_vec();
        assert_eq!(
            closest("carbody.mas_kg", &known, 1),
            vec!["carbody.mass_kg"]
        );
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
