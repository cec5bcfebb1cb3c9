//! `da-tpp generate` and `da-tpp render` end to end: output, determinism, exit codes, and SVG that is
//! well-formed XML with every landmark label and the unknown-obstacle style.

use std::path::Path;
use std::process::{Command, Output};

use tpp_geom::generate::{generate, GeneratorConfig, Layout, WorldKind};
use tpp_geom::io::{as_written, parse_world};

fn da_tpp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .args(args)
        .output()
        .expect("da-tpp runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// XML 1.0 well-formedness by `roxmltree` (one root, nesting, quoted unique attributes, only declared
/// entities); returns the element names in document order.
fn well_formed(xml: &str) -> Result<Vec<String>, String> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| e.to_string())?;
    Ok(doc
        .descendants()
        .filter(|n| n.is_element())
        .map(|n| n.tag_name().name().to_string())
        .collect())
}

#[test]
fn the_well_formedness_check_can_fail() {
    assert!(well_formed(r#"<?xml version="1.0"?><svg a="1"><g><text>x &amp; y</text></g></svg>"#).is_ok());
    for bad in [
        "<svg><g></svg>",
        "<svg></svg><svg></svg>",
        "<svg a=\"1\" a=\"2\"/>",
        "<svg a=1/>",
        "<svg><text>a & b</text></svg>",
        "<svg><text>a &nbsp; b</text></svg>",
        "<svg b=\"<\"/>",
        "<svg>",
        "text<svg/>",
    ] {
        assert!(well_formed(bad).is_err(), "accepted {bad}");
    }
}

#[test]
fn generate_prints_the_world_the_library_makes() {
    let out = da_tpp(&[
        "generate",
        "cluttered",
        "--size",
        "40",
        "--landmarks",
        "5",
        "--seed",
        "9",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout.clone()).unwrap();
    assert!(text.starts_with("# da-tpp generate cluttered --size 40 --landmarks 5 --seed 9\n"));
    let world = parse_world(&text, Path::new("x.toml")).unwrap();
    let mut c = GeneratorConfig::for_size(WorldKind::Cluttered, 40.0);
    c.landmarks = 5;
    c.seed = 9;
    assert_eq!(world, as_written(&generate(&c).unwrap()));
    assert_eq!(world.name, "cluttered-40-seed9");
    // Byte for byte the same on a second run.
    let again = da_tpp(&[
        "generate",
        "cluttered",
        "--size",
        "40",
        "--landmarks",
        "5",
        "--seed",
        "9",
    ]);
    assert_eq!(again.stdout, out.stdout);
}

#[test]
fn generate_options_reach_the_generator() {
    let out = da_tpp(&[
        "generate",
        "structured",
        "--size",
        "45",
        "--landmarks",
        "4",
        "--seed",
        "3",
        "--layout",
        "blocks",
        "--unknown",
        "0.3",
        "--density",
        "0.02",
        "--name",
        "town",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let world = parse_world(&String::from_utf8(out.stdout).unwrap(), Path::new("x.toml")).unwrap();
    let mut c = GeneratorConfig::for_size(WorldKind::Structured(Layout::Blocks), 45.0);
    c.landmarks = 4;
    c.seed = 3;
    c.unknown_fraction = 0.3;
    c.obstacle_density = 0.02;
    c.name = Some("town".to_string());
    assert_eq!(world, as_written(&generate(&c).unwrap()));
    assert!(world.unknown_obstacles().count() > 0);
    // Structured defaults to rooms.
    let rooms = da_tpp(&["generate", "structured", "--size", "30", "--seed", "2"]);
    let explicit = da_tpp(&[
        "generate",
        "structured",
        "--size",
        "30",
        "--seed",
        "2",
        "--layout",
        "rooms",
    ]);
    assert!(rooms.status.success());
    let body = |o: &Output| {
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .skip(1)
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&rooms), body(&explicit));
}

#[test]
fn generate_rejects_bad_values_with_exit_2_and_one_sentence() {
    for args in [
        &["generate", "cluttered", "--size", "2"][..],
        &["generate", "cluttered", "--size", "NaN"],
        &["generate", "cluttered", "--landmarks", "0"],
        &["generate", "cluttered", "--unknown", "1.5"],
        &["generate", "cluttered", "--density", "0.95"],
        &["generate", "cluttered", "--layout", "rooms"],
        &["generate", "posts", "--layout", "blocks"],
        &["generate", "posts", "--density", "0.1"],
        &["generate", "posts", "--size", "1000"],
    ] {
        let out = da_tpp(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(out.stdout.is_empty(), "{args:?}");
        let err = stderr(&out);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("da-tpp: "), "{err}");
    }
    // Values clap itself rejects are bad input too.
    for args in [
        &["generate", "mountains"][..],
        &["generate", "cluttered", "--size", "big"],
    ] {
        assert_eq!(da_tpp(args).status.code(), Some(2), "{args:?}");
    }
}

#[test]
fn generate_posts_prints_a_world_of_unknown_posts_that_reproduces() {
    let args = ["generate", "posts", "--size", "15", "--landmarks", "3", "--seed", "4"];
    let out = da_tpp(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("# da-tpp generate posts --size 15 --landmarks 3 --seed 4\n"),
        "{text}"
    );
    let world = parse_world(&text, Path::new("posts.toml")).expect("the output parses");
    assert_eq!(world.landmarks.len(), 3);
    assert!(world.obstacles.len() > 10 && world.obstacles.iter().all(|o| !o.known));
    assert_eq!(world.robot.sensor_rays, 720);
    let again = da_tpp(&args);
    assert_eq!(String::from_utf8(again.stdout).unwrap(), text, "same seed, same world");
    let half = da_tpp(&[
        "generate",
        "posts",
        "--size",
        "15",
        "--landmarks",
        "3",
        "--seed",
        "4",
        "--unknown",
        "0.5",
    ]);
    let half = String::from_utf8(half.stdout).unwrap();
    assert!(half.starts_with("# da-tpp generate posts --size 15 --landmarks 3 --seed 4 --unknown 0.5\n"));
    let half = parse_world(&half, Path::new("half.toml")).unwrap();
    let known = half.obstacles.iter().filter(|o| o.known).count();
    let n = half.obstacles.len();
    assert_eq!(known, n - (0.5 * n as f64).round() as usize, "half the posts are known");
}

#[test]
fn generate_failure_exits_1() {
    let out = da_tpp(&["generate", "cluttered", "--size", "20", "--landmarks", "2000"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
    assert!(stderr(&out).contains("cannot fit"), "{}", stderr(&out));
    let dense = da_tpp(&[
        "generate",
        "cluttered",
        "--size",
        "30",
        "--landmarks",
        "12",
        "--density",
        "0.85",
    ]);
    assert_eq!(dense.status.code(), Some(1), "{}", stderr(&dense));
    assert!(
        stderr(&dense).contains("no valid world after 20 attempts"),
        "{}",
        stderr(&dense)
    );
}

const ODD_WORLD: &str = r#"
name = "odd <names> & \"quotes\""
[bounds]
min = [0, 0]
max = [30, 20]
[[obstacles]]
shape = "rect"
min = [10, 5]
max = [12, 15]
[[obstacles]]
shape = "circle"
center = [20, 10]
radius = 2
known = false
[[obstacles]]
shape = "polygon"
points = [[24, 2], [28, 2], [26, 6]]
known = false
[[landmarks]]
name = "base"
at = [3, 3]
[[landmarks]]
name = "a<b & 'c'"
at = [26, 16]
tasks = ["pick"]
[[landmarks]]
name = "ünï ✓"
at = [15, 17]
[mission]
start = "base"
goal = "base"
"#;

#[test]
fn render_draws_every_label_and_the_unknown_style() {
    let dir = tempfile::tempdir().unwrap();
    let world_path = dir.path().join("odd.toml");
    std::fs::write(&world_path, ODD_WORLD).unwrap();
    let svg_path = dir.path().join("odd.svg");
    let out = da_tpp(&[
        "render",
        world_path.to_str().unwrap(),
        "-o",
        svg_path.to_str().unwrap(),
        "--heatmap",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let names = well_formed(&svg).unwrap_or_else(|e| panic!("not well-formed: {e}"));
    assert_eq!(names[0], "svg");
    for label in ["base", "a&lt;b &amp; &apos;c&apos;", "ünï ✓"] {
        assert!(svg.contains(&format!(">{label}</text>")), "label {label} missing");
    }
    assert!(svg.contains("<title>odd &lt;names&gt; &amp; &quot;quotes&quot;</title>"));
    // Two unknown obstacles plus the legend swatch carry the unknown style; the known one does not.
    assert_eq!(svg.matches("class=\"obstacle obstacle-unknown\"").count(), 3);
    assert_eq!(svg.matches("class=\"obstacle obstacle-known\"").count(), 2);
    assert!(svg.contains("stroke-dasharray"));
    assert!(svg.contains("unknown obstacle"));
    assert!(svg.contains("class=\"heat\""));
    assert!(svg.contains("id=\"scale-bar\""));
    // Without --heatmap there is no heat map; the same input draws the same bytes.
    let plain = da_tpp(&["render", world_path.to_str().unwrap(), "-o", "-"]);
    assert!(plain.status.success());
    let plain_svg = String::from_utf8(plain.stdout).unwrap();
    assert!(!plain_svg.contains("class=\"heat\""));
    well_formed(&plain_svg).unwrap();
    let again = da_tpp(&["render", world_path.to_str().unwrap(), "-o", "-"]);
    assert_eq!(again.stdout, plain_svg.as_bytes());
}

#[test]
fn render_overlays_a_plan() {
    let dir = tempfile::tempdir().unwrap();
    let world_path = dir.path().join("odd.toml");
    std::fs::write(&world_path, ODD_WORLD).unwrap();
    let plan_path = dir.path().join("plan.json");
    let plan = r#"{"world": "odd", "seed": 1, "feasible": true, "unreachable": [], "total_cost": 3.0,
      "steps": [
        {"action": "move", "from": "base", "to": "a<b & 'c'", "cost": 1.0, "length": 30.0,
         "path": [[3, 3], [15, 3], [26, 16]]},
        {"action": "pick", "at": "a<b & 'c'"},
        {"action": "move", "from": "a<b & 'c'", "to": "base", "cost": 2.0, "length": 30.0,
         "path": [[26, 16], [15, 18], [3, 3]]}
      ]}"#;
    std::fs::write(&plan_path, plan).unwrap();
    let out = da_tpp(&[
        "render",
        world_path.to_str().unwrap(),
        plan_path.to_str().unwrap(),
        "-o",
        "-",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let svg = String::from_utf8(out.stdout).unwrap();
    well_formed(&svg).unwrap_or_else(|e| panic!("not well-formed: {e}"));
    assert_eq!(svg.matches("class=\"move\"").count(), 2);
    assert!(svg.contains("marker-end=\"url(#arrow-"));
    assert!(svg.find(">1</text>").unwrap() < svg.find(">2</text>").unwrap());
    assert!(svg.contains("planned move"));
    // The plan is drawn above the obstacles and below the landmarks.
    let (obstacles, plan_layer, landmarks) = (
        svg.find("id=\"layer-obstacles\"").unwrap(),
        svg.find("id=\"layer-plan\"").unwrap(),
        svg.find("id=\"layer-landmarks\"").unwrap(),
    );
    assert!(obstacles < plan_layer && plan_layer < landmarks);
}

#[test]
fn render_rejects_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let world_path = dir.path().join("odd.toml");
    std::fs::write(&world_path, ODD_WORLD).unwrap();
    let world = world_path.to_str().unwrap();
    let bad_plan = dir.path().join("bad.json");
    std::fs::write(
        &bad_plan,
        r#"{"steps": [{"action": "move", "from": "base", "to": "x"}]}"#,
    )
    .unwrap();
    let short_plan = dir.path().join("short.json");
    std::fs::write(&short_plan, r#"{"steps": [{"action": "move", "path": [[1, 1]]}]}"#).unwrap();
    let not_json = dir.path().join("nope.json");
    std::fs::write(&not_json, "steps: []").unwrap();
    let missing = dir.path().join("missing.toml");
    for (args, code) in [
        (vec!["render", missing.to_str().unwrap(), "-o", "-"], 2),
        (vec!["render", world, bad_plan.to_str().unwrap(), "-o", "-"], 2),
        (vec!["render", world, short_plan.to_str().unwrap(), "-o", "-"], 2),
        (vec!["render", world, not_json.to_str().unwrap(), "-o", "-"], 2),
        (vec!["render", world, "-o", "-", "--width", "0"], 2),
        (vec!["render", world], 2),
        (
            vec![
                "render",
                world,
                "-o",
                dir.path().join("no/such/dir.svg").to_str().unwrap(),
            ],
            // An output folder that does not exist is bad input, refused before any work.
            2,
        ),
    ] {
        let out = da_tpp(&args);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {}", stderr(&out));
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    let out = da_tpp(&["render", world, bad_plan.to_str().unwrap(), "-o", "-"]);
    assert!(
        stderr(&out).contains("steps[0] is a move without a path"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn every_fixture_renders_to_well_formed_svg() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let mut count = 0;
    for name in [
        "warehouse.toml",
        "blocked-corridor.toml",
        "small-obstacle.toml",
        "structured-50.toml",
        "office.toml",
    ] {
        let out = da_tpp(&["render", dir.join(name).to_str().unwrap(), "-o", "-"]);
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        let svg = String::from_utf8(out.stdout).unwrap();
        well_formed(&svg).unwrap_or_else(|e| panic!("{name}: {e}"));
        count += 1;
    }
    assert_eq!(count, 5);
}
