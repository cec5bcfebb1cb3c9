//! Files and occupancy maps.

use super::support::*;

fn world_with_map(dir: &Path, map_entry: &str) -> PathBuf {
    let text = with(
        "[[landmarks]]\nname = \"base\"",
        &format!("{map_entry}\n[[landmarks]]\nname = \"base\""),
    );
    let path = dir.join("world.toml");
    std::fs::write(&path, text).unwrap();
    path
}

const YAML: &str =
    "image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn missing_world_file() {
    let e = load_world(Path::new("no/such/world.toml")).unwrap_err();
    assert!(matches!(e, WorldError::Read { .. }), "{e:?}");
    check_message(
        &e,
        "no/such/world.toml",
        None,
        &["cannot read the world file", "no such file"],
    );
}

#[test]
fn world_file_not_utf8() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("world.toml");
    std::fs::write(&path, b"name = \"\xff\"\n").unwrap();
    let e = load_world(&path).unwrap_err();
    assert!(matches!(e, WorldError::Syntax { .. }), "{e:?}");
    check_message(&e, "world.toml", None, &["not UTF-8", "line 1"]);
}

#[test]
fn occupancy_yaml_missing() {
    let dir = tempfile::tempdir().unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"maps/none.yaml\"");
    let e = load_world(&path).unwrap_err();
    let line = line_of(&std::fs::read_to_string(&path).unwrap(), "map = ");
    check_message(
        &e,
        "world.toml",
        Some(line),
        &["occupancy[0]: ", "maps/none.yaml: cannot read the file"],
    );
    assert!(matches!(e, WorldError::Occupancy { index: 0, .. }), "{e:?}");
}

#[test]
fn occupancy_yaml_unreadable() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), "image: [unclosed\n").unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"");
    let e = load_world(&path).unwrap_err();
    check_message(&e, "world.toml", None, &["occupancy[0]", "m.yaml", "invalid yaml"]);
    assert!(matches!(e, WorldError::Occupancy { .. }), "{e:?}");
}

#[test]
fn occupancy_yaml_without_resolution() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), YAML.replace("resolution: 0.5\n", "")).unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"");
    let e = load_world(&path).unwrap_err();
    check_message(&e, "world.toml", None, &["m.yaml: missing key \"resolution\""]);
}

#[test]
fn occupancy_pointing_at_a_bad_image() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), YAML).unwrap();
    std::fs::write(dir.path().join("m.pgm"), b"GIF89a not a map").unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"");
    let e = load_world(&path).unwrap_err();
    check_message(
        &e,
        "world.toml",
        None,
        &["occupancy[0]", "m.pgm: not a PGM, PPM or PNG image"],
    );
    // A truncated PGM is bad too.
    std::fs::write(dir.path().join("m.pgm"), b"P5 4 4 255\n\x00\x00").unwrap();
    let e = load_world(&path).unwrap_err();
    check_message(&e, "world.toml", None, &["m.pgm: the pixel data is truncated"]);
}

#[test]
fn occupancy_pointing_at_a_missing_image() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), YAML).unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"");
    let e = load_world(&path).unwrap_err();
    check_message(&e, "world.toml", None, &["m.pgm: cannot read the file"]);
}

#[test]
fn occupancy_with_unknown_semantics() {
    let dir = tempfile::tempdir().unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"\nsemantics = \"nav3\"");
    let e = load_world(&path).unwrap_err();
    check_message(
        &e,
        "world.toml",
        None,
        &[
            "occupancy[0].semantics is \"nav3\"",
            "\"ros1\", \"nav2\" or \"nav2-2025\"",
        ],
    );
    assert!(matches!(e, WorldError::BadChoice { .. }), "{e:?}");
}

#[test]
fn landmark_on_an_occupied_map_cell() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), YAML).unwrap();
    // 4 x 4 cells of 0.5 m: only the bottom-left cell (image row 3, column 0) is occupied.
    std::fs::write(
        dir.path().join("m.pgm"),
        b"P2 4 4 255\n254 254 254 254\n254 254 254 254\n254 254 254 254\n0 254 254 254\n",
    )
    .unwrap();
    let text = std::fs::read_to_string(world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"")).unwrap();
    let text = text
        .replace("at = [5.0, 5.0]", "at = [0.25, 0.25]")
        .replace("min = [0.0, 0.0]", "min = [-5.0, -5.0]");
    let e = parse_world(&text, &dir.path().join("world.toml")).unwrap_err();
    check_message(
        &e,
        "world.toml",
        None,
        &["inside an occupied cell of occupancy[0] (\"m.yaml\")"],
    );
}
