//! Text for SVG: escaping, number formatting, identifiers, round lengths.

use tpp_geom::Real;

/// A round length near `target`: 1, 2 or 5 times a power of ten, at most `target` (and at least 0.01).
pub fn nice_length(target: Real) -> Real {
    if !(target.is_finite() && target > 0.01) {
        return 0.01;
    }
    let magnitude = Real::powi(10.0, target.log10().floor() as i32);
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|k| k * magnitude)
        .find(|&v| v <= target)
        .unwrap_or(magnitude)
}

/// A number for SVG: rounded to hundredths, shortest form, no `-0`, non-finite as 0.
pub fn num(v: Real) -> String {
    let r = (v * 100.0).round() / 100.0;
    if !r.is_finite() || r == 0.0 {
        "0".to_string()
    } else {
        format!("{r}")
    }
}

/// Escapes text for XML content and attribute values: `& < > " '` become entities, and characters XML 1.0
/// forbids (control characters other than tab, newline and carriage return, and U+FFFE, U+FFFF) become
/// U+FFFD.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(ch),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// A name made safe for an `id` attribute: ASCII letters, digits, `-` and `_`; anything else becomes `_`.
pub(super) fn ident(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_covers_markup_and_forbidden_characters() {
        assert_eq!(escape(r#"a<b>&"c"'d'"#), "a&lt;b&gt;&amp;&quot;c&quot;&apos;d&apos;");
        assert_eq!(escape("tab\tok\u{1}bad\u{FFFF}"), "tab\tok\u{FFFD}bad\u{FFFD}");
        assert_eq!(escape("ünïcode ✓"), "ünïcode ✓");
    }

    #[test]
    fn numbers_are_short_and_never_negative_zero() {
        assert_eq!(num(12.0), "12");
        assert_eq!(num(12.345_6), "12.35");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(Real::NAN), "0");
        assert_eq!(num(0.1 + 0.2), "0.3");
    }

    #[test]
    fn nice_lengths() {
        assert_eq!(nice_length(10.0), 10.0);
        assert_eq!(nice_length(23.0), 20.0);
        assert_eq!(nice_length(60.0), 50.0);
        assert_eq!(nice_length(0.7), 0.5);
        assert_eq!(nice_length(0.0), 0.01);
    }
}
