//! A catalogue of malformed worlds, each with the error it must give: the variant, the file, the field,
//! the line where TOML gives one, and the key words of the message. Plus the positive cases: the world of
//! `CONTRACTS.md` section 1 parses with the right values and defaults.

mod support;

mod dynamic_keys;
mod files;
mod no_panic;
mod positive;
mod shapes_and_landmarks;
mod syntax_and_fields;
mod types_and_numbers;
