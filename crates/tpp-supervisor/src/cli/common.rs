//! Helpers shared by the subcommands.

use std::path::Path;

use tpp_geom::{Space, World};

use super::CliError;

/// Loads and checks the world file `path` (`CONTRACTS.md` section 1). Any problem (a missing or
/// unreadable file, broken TOML, a rule of the contract broken) is bad input: exit code 2, with the
/// one-sentence message of [`tpp_geom::WorldError`], which names the file, the field and its line.
/// The file, and the occupancy maps and images it names, are registered as inputs
/// ([`super::output::register_input`]): no output may overwrite them.
pub fn load_world_arg(path: &Path) -> Result<World, CliError> {
    super::output::register_input(path);
    let world = tpp_geom::load_world(path).map_err(|e| CliError::bad_input(e.to_string()))?;
    for file in tpp_geom::io::input_files(path) {
        super::output::register_input(&file);
    }
    Ok(world)
}

/// [`load_world_arg`], then the check `validate` adds (every landmark free in the planner's clearance
/// field, `validate::planner_can_start`): what `plan`, `paths` and `simulate` load, so that
/// they refuse (exit 2) exactly the worlds `validate` refuses, instead of failing later (exit 1).
pub fn load_plannable_world(path: &Path) -> Result<World, CliError> {
    load_plannable_world_and_space(path).map(|(world, _)| world)
}

/// Like [`load_plannable_world`], with the space of the known obstacles that the check built (no
/// clearance field), so that `plan` does not build it again.
///
/// # Errors
/// As [`load_plannable_world`].
pub fn load_plannable_world_and_space(path: &Path) -> Result<(World, Space), CliError> {
    let world = load_world_arg(path)?;
    let space = super::validate::planner_can_start(&world, path)?;
    Ok((world, space))
}

/// Reads a JSON (or other text) input file of a command: a regular file within the size limit of
/// [`tpp_geom::io::limits::read_file`], UTF-8. The file is registered as an input. `what` names it in
/// messages ("paths file", "plan").
///
/// # Errors
/// Bad input (exit 2) in one sentence naming the file.
pub fn read_input_text(path: &Path, what: &str) -> Result<String, CliError> {
    super::output::register_input(path);
    let shown = path.display();
    let bytes = tpp_geom::io::limits::read_file(path).map_err(|e| {
        CliError::bad_input(format!(
            "{shown}: cannot read the {what}: {}",
            lowercase_first(&e.to_string())
        ))
    })?;
    String::from_utf8(bytes).map_err(|_| CliError::bad_input(format!("{shown}: the {what} is not UTF-8 text")))
}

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
