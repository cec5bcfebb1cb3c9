//! Helpers shared by the subcommands.

/// The loading step lives in [`super::load`]; these names stay here for callers of the old paths.
pub use super::load::{load_plannable_world, load_plannable_world_and_space, load_world_arg, read_input_text};

/// Lowercases the first character of an operating-system message (one function for the workspace, in
/// `tpp-geom`'s errors).
pub use tpp_geom::io::lowercase_first;

/// `s` with every control character escaped (`\n`, `\r`, `\t`, `\u{1b}` for ESC and other controls,
/// C1 controls included), so that a name from a file can neither break a one-line message nor send
/// terminal escape sequences. Quotes and every printable character are kept.
pub fn escape_control(s: &str) -> String {
    if !s.chars().any(char::is_control) {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", u32::from(c))),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped_and_quotes_kept() {
        assert_eq!(escape_control("shelf \"a\""), "shelf \"a\"");
        assert_eq!(escape_control("a\nb\x1b[31mc\u{85}\t"), "a\\nb\\u{1b}[31mc\\u{85}\\t");
        assert!(!escape_control("x\r\ny").contains('\n'));
    }
}
