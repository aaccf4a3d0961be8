//! Symbols typeset in the SVG text: plotters writes text verbatim, so the comfort symbols are
//! written in their ASCII form (`N_MV^Z`) and set here with sub- and superscripts (`<tspan>`
//! with `dy` shifts, which every SVG renderer supports, unlike `baseline-shift`).

/// `(ASCII form, base, subscript, superscript)` of each symbol set.
const SYMBOLS: [(&str, &str, &str, &str); 3] = [
    ("N_MV^Z", "N", "MV", "Z"),
    ("N_VD^Z", "N", "VD", "Z"),
    ("N_VA^Z", "N", "VA", "Z"),
];

/// The script size relative to the text, and the shifts in units of the text's font size:
/// the subscript's baseline 0.2 below, the superscript's 0.4 above.
const SCRIPT: f64 = 0.75;
const SUB_DROP: f64 = 0.2;
const SUP_RISE: f64 = 0.4;

/// `svg` with every symbol of [`SYMBOLS`] inside a text line set with a subscript and a
/// superscript, the rest of the line back on the baseline. Text outside `<text>` elements
/// (attribute values, element names) is never touched: symbols are searched in text content
/// only, i.e. between `>` and `<`.
pub fn typeset(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(open) = rest.find('>') {
        out.push_str(&rest[..=open]);
        rest = &rest[open + 1..];
        let close = rest.find('<').unwrap_or(rest.len());
        out.push_str(&set_line(&rest[..close]));
        rest = &rest[close..];
    }
    out.push_str(rest);
    out
}

/// One text content with its symbols set.
fn set_line(text: &str) -> String {
    let Some((at, (ascii, base, sub, sup))) = SYMBOLS
        .iter()
        .filter_map(|s| text.find(s.0).map(|i| (i, *s)))
        .min_by_key(|(i, _)| *i)
    else {
        return text.to_string();
    };
    // dy is in em of each tspan's own font size: the scripts are SCRIPT of the line's.
    let sub_dy = SUB_DROP / SCRIPT;
    let sup_dy = -(SUB_DROP + SUP_RISE) / SCRIPT;
    let after = &text[at + ascii.len()..];
    let mut s = format!(
        "{}{base}<tspan dy=\"{sub_dy:.3}em\" font-size=\"{:.0}%\">{sub}</tspan>\
         <tspan dy=\"{sup_dy:.3}em\" font-size=\"{:.0}%\">{sup}</tspan>",
        &text[..at],
        100.0 * SCRIPT,
        100.0 * SCRIPT
    );
    if !after.trim().is_empty() {
        // A space that opens a tspan may be dropped by a renderer's white-space rules: the
        // one after the symbol is written as a no-break space.
        let (space, after) = match after.strip_prefix(' ') {
            Some(rest) => ("&#160;", rest),
            None => ("", after),
        };
        s.push_str(&format!(
            "<tspan dy=\"{SUP_RISE:.3}em\">{space}{}</tspan>",
            set_line(after)
        ));
    } else {
        s.push_str(after);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The symbol gets a subscript and a superscript, the text after it returns to the
    /// baseline (the shifts add up to zero), and attributes are left alone.
    #[test]
    fn symbols_are_set_in_text_only() {
        let svg = "<text id=\"N_MV^Z\" font-size=\"15\">\nmean N_MV^Z against speed\n</text>";
        let out = typeset(svg);
        assert!(out.starts_with("<text id=\"N_MV^Z\" font-size=\"15\">"));
        assert!(out.contains("mean N<tspan dy=\"0.267em\" font-size=\"75%\">MV</tspan>"));
        assert!(out.contains("<tspan dy=\"-0.800em\" font-size=\"75%\">Z</tspan>"));
        assert!(out.contains("<tspan dy=\"0.400em\">&#160;against speed\n</tspan></text>"));
        // Net shift: 0.267·0.75 − 0.8·0.75 + 0.4 = 0 (in the line's em).
        let net =
            (SUB_DROP / SCRIPT) * SCRIPT - ((SUB_DROP + SUP_RISE) / SCRIPT) * SCRIPT + SUP_RISE;
        assert!(net.abs() < 1e-12);
        assert_eq!(typeset("<text>plain</text>"), "<text>plain</text>");
    }
}
