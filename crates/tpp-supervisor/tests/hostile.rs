//! The hostile-input catalogue (issue 14): one case per class of defect, each with inputs the test
//! writes itself. Every case checks the exit code, exactly one line on stderr, a generous time bound,
//! a memory bound (the binary runs under `prlimit --as`, when util-linux's `prlimit` is installed), and
//! that no input file changed.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Address-space limit of every run: 2 GiB of virtual memory (the resident bound of the issue is 1 GB;
/// threads and allocator arenas reserve address space they never touch).
const MEMORY_LIMIT: &str = "--as=2147483648";
/// No case may take longer. The contract's bound is 10 s on an idle machine for a release build; the
/// tests run a debug build on a shared machine, so the bound here is three times that: it still catches
/// the quadratic and unbounded cases, which took minutes or for ever.
const TIME_LIMIT: Duration = Duration::from_secs(30);

fn has_prlimit() -> bool {
    Command::new("prlimit")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

fn command(args: &[&str]) -> Command {
    command_limited(MEMORY_LIMIT, args)
}

/// `da-tpp args` under the address-space limit `limit` (a `prlimit` flag).
fn command_limited(limit: &str, args: &[&str]) -> Command {
    let bin = env!("CARGO_BIN_EXE_da-tpp");
    let mut c = if has_prlimit() {
        let mut c = Command::new("prlimit");
        c.args([limit, "--", bin]);
        c
    } else {
        Command::new(bin)
    };
    c.args(args).stdin(Stdio::null());
    c
}

/// A run's outcome, with the checks every case shares.
struct Run {
    out: Output,
    took: Duration,
}

impl Run {
    fn code(&self) -> i32 {
        self.out.status.code().unwrap_or(-1)
    }
    fn stderr(&self) -> String {
        String::from_utf8_lossy(&self.out.stderr).into_owned()
    }
    fn stdout(&self) -> String {
        String::from_utf8_lossy(&self.out.stdout).into_owned()
    }
}

/// Runs `da-tpp args` and checks the exit code, one stderr line (when the code is not 0), the time
/// bound and that `inputs` are unchanged.
fn expect(case: &str, args: &[&str], code: i32, inputs: &[&Path]) -> Run {
    let before: Vec<Vec<u8>> = inputs.iter().map(|p| std::fs::read(p).unwrap_or_default()).collect();
    let start = Instant::now();
    let out = command(args).output().expect("da-tpp runs");
    let run = Run {
        out,
        took: start.elapsed(),
    };
    assert_eq!(run.code(), code, "{case}: exit code; stderr: {}", run.stderr());
    assert!(run.took < TIME_LIMIT, "{case}: took {:?}", run.took);
    if code != 0 {
        let err = run.stderr();
        assert_eq!(err.lines().count(), 1, "{case}: one line on stderr: {err}");
        assert!(err.starts_with("da-tpp: "), "{case}: {err}");
        assert!(!err.contains("panicked") && !err.contains('\u{1b}'), "{case}: {err}");
        assert!(run.stdout().is_empty(), "{case}: nothing on stdout: {}", run.stdout());
    }
    for (p, b) in inputs.iter().zip(before) {
        assert_eq!(
            std::fs::read(p).unwrap_or_default(),
            b,
            "{case}: {} changed",
            p.display()
        );
    }
    run
}

const WORLD: &str = r#"
[bounds]
min = [0, 0]
max = [20, 20]

[[landmarks]]
name = "base"
at = [2, 2]

[[landmarks]]
name = "shelf"
at = [18, 18]
tasks = ["pick"]

[mission]
start = "base"
"#;

struct Dir {
    dir: tempfile::TempDir,
}

impl Dir {
    fn new() -> Self {
        Self {
            dir: tempfile::tempdir().unwrap(),
        }
    }
    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A map YAML for image `image` (1 m cells).
fn map_yaml(image: &str) -> String {
    format!("image: {image}\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
}

fn map_world(yaml: &str) -> String {
    format!(
        "[[occupancy]]\nmap = \"{yaml}\"\n\n[[landmarks]]\nname = \"base\"\nat = [0.5, 0.5]\n\n[mission]\nstart = \"base\"\n"
    )
}

#[test]
fn class_1_decompression_sized_maps_are_refused_by_their_limits() {
    let d = Dir::new();
    // A 3000 x 3000 checkerboard: 4.5 million one-cell obstacles, beyond the 10^6 limit.
    let n = 3000;
    let mut pgm = format!("P5 {n} {n} 255\n").into_bytes();
    pgm.extend((0..n * n).map(|k| if (k / n + k % n) % 2 == 0 { 0u8 } else { 255 }));
    let img = d.write("board.pgm", &pgm);
    let yaml = d.write("board.yaml", map_yaml("board.pgm"));
    let world = d.write("board.toml", map_world("board.yaml"));
    let run = expect("checkerboard", &["validate", s(&world)], 2, &[&world, &yaml, &img]);
    assert!(run.stderr().contains("limit of 1000000 obstacles"), "{}", run.stderr());
    // A header that promises 10^10 pixels is refused before anything is allocated.
    let img = d.write("huge.pgm", "P5 100000 100000 255\n\0");
    let yaml = d.write("huge.yaml", map_yaml("huge.pgm"));
    let world = d.write("huge.toml", map_world("huge.yaml"));
    let run = expect("huge header", &["validate", s(&world)], 2, &[&world, &yaml, &img]);
    assert!(run.stderr().contains("limit of 100000000 pixels"), "{}", run.stderr());
}

/// A `n` x `n` checkerboard PGM of 1 m cells, black at (0, 0), with the `free` x `free` cells at the
/// bottom-left corner white.
fn checkerboard_pgm(n: usize, free: usize) -> Vec<u8> {
    let mut pgm = format!("P5 {n} {n} 255\n").into_bytes();
    // Image row 0 is the top; map row j = n - 1 - row.
    pgm.extend((0..n * n).map(|k| {
        let (i, j) = (k % n, n - 1 - k / n);
        if (i < free && j < free) || (i + j) % 2 == 1 {
            255u8
        } else {
            0
        }
    }));
    pgm
}

/// A world on the 1000 x 1000 checkerboard of [`checkerboard_pgm`] (500,000 one-cell obstacles) with a free
/// 60 m corner holding its two landmarks: the image, map YAML and world files written in `d`.
fn board_world(d: &Dir) -> (PathBuf, PathBuf, PathBuf) {
    let img = d.write("board.pgm", checkerboard_pgm(1000, 60));
    let yaml = d.write("board.yaml", map_yaml("board.pgm"));
    let text = map_world("board.yaml").replace("[0.5, 0.5]", "[10, 10]");
    let world = d.write(
        "board.toml",
        text.replace(
            "[mission]",
            "[[landmarks]]\nname = \"b\"\nat = [40, 40]\ntasks = [\"t\"]\n\n[mission]",
        ),
    );
    (img, yaml, world)
}

#[test]
fn class_1_a_checkerboard_map_stays_small() {
    // 1000 x 1000 cells, 500,000 one-cell obstacles: it took 1 GB (an `--as` of 1 GiB aborted it,
    // exit 134) and 43 s to validate; now about 240 MB.
    let d = Dir::new();
    let (img, yaml, world) = board_world(&d);
    let before = Instant::now();
    let out = command_limited("--as=1073741824", &["validate", s(&world)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(before.elapsed() < TIME_LIMIT, "took {:?}", before.elapsed());
    assert!(String::from_utf8_lossy(&out.stdout).contains("obstacles"));
    assert_eq!(
        std::fs::read(&img).unwrap(),
        checkerboard_pgm(1000, 60),
        "image unchanged"
    );
    drop(yaml);
}

#[test]
fn class_5_plan_and_paths_answer_whole_on_a_checkerboard_map() {
    // 500,000 one-cell obstacles: loading leaves little of a short deadline, and `paths` used to build the
    // map twice and free it before printing (8 s at --time 1). Whether the planner or the deadline's
    // watchdog answers, stdout is one whole JSON document and the exit code is the contract's.
    let d = Dir::new();
    let (img, yaml, world) = board_world(&d);
    for (cmd, codes) in [("paths", &[0][..]), ("plan", &[0, 4][..])] {
        let out = command_limited(MEMORY_LIMIT, &[cmd, s(&world), "--time", "0.3", "--json"])
            .output()
            .unwrap();
        let code = out.status.code().unwrap_or(-1);
        assert!(
            codes.contains(&code),
            "{cmd}: exit {code}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one whole JSON document");
        assert_eq!(v["world"], "board", "{cmd}: {v}");
        if cmd == "paths" {
            let pairs = v["pairs"].as_array().expect("pairs");
            assert_eq!(pairs.len(), 1, "{v}");
            assert_eq!(v["connected"].as_bool(), Some(!pairs[0]["path"].is_null()), "{v}");
        } else {
            assert_eq!(v["feasible"].as_bool(), Some(code == 0), "{v}");
        }
    }
    drop((img, yaml));
}

#[test]
fn class_1_simulate_on_a_checkerboard_map_stays_under_1_gib() {
    // The simulator's true world indexed the 500,000 static obstacles a second time (its own R-tree): 1.19 GB
    // peak. It now shares the static map's space: about 230 MB, so a 1 GiB address-space limit holds.
    let d = Dir::new();
    let (img, yaml, world) = board_world(&d);
    let trace = d.path("trace.json");
    let out = command_limited(
        "--as=1073741824",
        &["simulate", s(&world), "--time", "0.3", "--trace", s(&trace)],
    )
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&trace).unwrap()).expect("a whole trace");
    assert_eq!(v["completed"].as_bool(), Some(true), "{v}");
    assert_eq!(v["collisions"].as_u64(), Some(0), "{v}");
    assert_eq!(
        std::fs::read(&img).unwrap(),
        checkerboard_pgm(1000, 60),
        "image unchanged"
    );
    drop(yaml);
}

#[test]
fn class_4_plan_refuses_what_validate_refuses_with_the_same_sentence() {
    // A landmark inside the checkerboard: free by the exact rule with a 0.1 m robot, not in the
    // planner's 2.5 m field. `plan` exited 1 after 44 s; now it says what `validate` says, exit 2.
    let d = Dir::new();
    let img = d.write("board.pgm", checkerboard_pgm(200, 0));
    let yaml = d.write("board.yaml", map_yaml("board.pgm"));
    // Bounds of 1000 m make the planner's field spacing 2.5 m.
    let text = map_world("board.yaml").replace(
        "[[landmarks]]",
        "[bounds]\nmin = [0, 0]\nmax = [1000, 1000]\n\n[robot]\nradius = 0.1\n\n[[landmarks]]",
    );
    let world = d.write("board.toml", text.replace("[0.5, 0.5]", "[1.5, 0.5]"));
    let inputs = [world.as_path(), yaml.as_path(), img.as_path()];
    let validate = expect("validate", &["validate", s(&world)], 2, &inputs);
    assert!(
        validate.stderr().contains("not free for the planner"),
        "{}",
        validate.stderr()
    );
    for cmd in ["plan", "paths", "simulate"] {
        let run = expect(cmd, &[cmd, s(&world), "--time", "0.2"], 2, &inputs);
        assert_eq!(run.stderr(), validate.stderr(), "{cmd}");
    }
}

#[test]
fn class_5_a_2000_km_world_answers_within_its_deadline() {
    let d = Dir::new();
    let text = "[bounds]\nmin = [-1000000, -1000000]\nmax = [1000000, 1000000]\n[[obstacles]]\nshape = \"circle\"\n\
                center = [0, 0]\nradius = 1000\n[[landmarks]]\nname = \"a\"\nat = [-900000, -900000]\n\
                [[landmarks]]\nname = \"b\"\nat = [900000, 900000]\ntasks = [\"t\"]\n[mission]\nstart = \"a\"\n";
    let world = d.write("big.toml", text);
    expect("validate 1e6 m", &["validate", s(&world)], 0, &[&world]);
    let start = Instant::now();
    let out = command(&["plan", s(&world), "--time", "0.2", "--json"])
        .output()
        .unwrap();
    let took = start.elapsed();
    assert!(
        matches!(out.status.code(), Some(0 | 3 | 4)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The contract's bound is 0.2 s + 10% + 0.2 s on an idle machine (0.13 s measured in a release
    // build); the test allows a debug build on a shared machine ten times that.
    assert!(took < Duration::from_secs_f64(4.2), "plan --time 0.2 took {took:?}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v.is_object(), "{v}");
}

#[test]
fn class_2_only_regular_files_are_read() {
    let d = Dir::new();
    let run = expect("/dev/zero world", &["validate", "/dev/zero"], 2, &[]);
    assert!(run.stderr().contains("not a regular file"), "{}", run.stderr());
    let yaml = d.write("zero.yaml", map_yaml("/dev/zero"));
    let world = d.write("zero.toml", map_world("zero.yaml"));
    let run = expect("/dev/zero image", &["validate", s(&world)], 2, &[&world, &yaml]);
    assert!(run.stderr().contains("not a regular file"), "{}", run.stderr());
    let run = expect("directory", &["validate", s(d.dir.path())], 2, &[]);
    assert!(run.stderr().contains("a directory"), "{}", run.stderr());
    let fifo = d.path("fifo.toml");
    if Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
        let run = expect("fifo", &["validate", s(&fifo)], 2, &[]);
        assert!(run.stderr().contains("a FIFO"), "{}", run.stderr());
    }
}

#[test]
fn class_3_large_inputs_parse_in_linear_time() {
    let d = Dir::new();
    // 200 KB of nested flow lists in a map YAML.
    let nested = format!("{}x: {}\n", map_yaml("m.pgm"), "[".repeat(200_000));
    let yaml = d.write("nested.yaml", nested);
    let world = d.write("nested.toml", map_world("nested.yaml"));
    let run = expect("nested yaml", &["validate", s(&world)], 2, &[&world, &yaml]);
    assert!(run.stderr().contains("nested more than 32 deep"), "{}", run.stderr());
    // A 100,000-vertex star polygon is simple; checking it is O(n log n).
    let n = 100_000;
    let points: Vec<String> = (0..n)
        .map(|k| {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            let r = if k % 2 == 0 { 100.0 } else { 90.0 };
            format!("[{:.9}, {:.9}]", 500.0 + r * t.cos(), 500.0 + r * t.sin())
        })
        .collect();
    let text = format!(
        "[bounds]\nmin = [0, 0]\nmax = [1000, 1000]\n\n[[obstacles]]\nshape = \"polygon\"\npoints = [{}]\n\n\
         [[landmarks]]\nname = \"base\"\nat = [5, 5]\n\n[mission]\nstart = \"base\"\n",
        points.join(", ")
    );
    let world = d.write("star.toml", text);
    let run = expect("100,000-vertex polygon", &["validate", s(&world)], 0, &[&world]);
    assert!(run.stdout().contains("1 obstacle"), "{}", run.stdout());
    // 100,000 tasks at one landmark.
    let tasks: Vec<String> = (0..100_000).map(|k| format!("\"t{k}\"")).collect();
    let text = WORLD.replace("tasks = [\"pick\"]", &format!("tasks = [{}]", tasks.join(", ")));
    let world = d.write("tasks.toml", text);
    let run = expect("100,000 tasks", &["validate", s(&world)], 0, &[&world]);
    assert!(run.stdout().contains("100000 tasks"), "{}", run.stdout());
}

#[test]
fn class_4_validate_refuses_a_landmark_the_robot_disc_cannot_hold() {
    let d = Dir::new();
    let world = d.write("wall.toml", WORLD.replace("at = [2, 2]", "at = [0.4, 2]"));
    let run = expect("landmark at the wall", &["validate", s(&world)], 2, &[&world]);
    assert!(run.stderr().contains("landmarks[0]"), "{}", run.stderr());
    // A 1 mm world: free by the exact rules, but not for the planner's clearance field, so `plan`
    // could not start on it; `validate` says so.
    let tiny = "[bounds]\nmin = [0, 0]\nmax = [0.001, 0.001]\n[robot]\nradius = 0.0001\n[[landmarks]]\n\
                name = \"a\"\nat = [0.0002, 0.0002]\n[[landmarks]]\nname = \"b\"\nat = [0.0008, 0.0008]\n\
                tasks = [\"t\"]\n[mission]\nstart = \"a\"\n";
    let world = d.write("tiny.toml", tiny);
    let run = expect("1 mm world", &["validate", s(&world)], 2, &[&world]);
    assert!(run.stderr().contains("not free for the planner"), "{}", run.stderr());
}

#[test]
fn class_5_every_section_1_limit_is_named() {
    let d = Dir::new();
    let cases = [
        (
            "tiny resolution",
            WORLD.replace("[mission]", "[cost]\nresolution = 1e-9\n\n[mission]"),
            "cost.resolution",
        ),
        (
            "denormal resolution",
            WORLD.replace("[mission]", "[cost]\nresolution = 5e-324\n\n[mission]"),
            "cost.resolution",
        ),
        (
            "sensor rays",
            WORLD.replace("[mission]", "[robot]\nsensor_rays = 100000000\n\n[mission]"),
            "100,000",
        ),
        (
            "10,001 landmarks",
            WORLD.replace("[mission]", &many_landmarks(10_000)),
            "limit of 10000",
        ),
    ];
    for (case, text, needle) in cases {
        let world = d.write("limit.toml", text);
        let run = expect(case, &["validate", s(&world)], 2, &[&world]);
        assert!(run.stderr().contains(needle), "{case}: {}", run.stderr());
    }
    // `cost` on a path that leaves the bounds answers at once: invalid.
    let world = d.write("w.toml", WORLD);
    let paths = d.write("p.json", "[[[2, 2], [1e300, 2]], [[2, 2], [3, 3]]]");
    let run = expect("cost at 1e300", &["cost", s(&world), s(&paths)], 0, &[&world, &paths]);
    let v: serde_json::Value = serde_json::from_str(&run.stdout()).unwrap();
    assert_eq!(v[0]["valid"], false, "{v}");
    assert_eq!(v[1]["valid"], true, "{v}");
}

/// `n` more landmarks, then the `[mission]` header they replace.
fn many_landmarks(n: usize) -> String {
    let mut text: String = (0..n)
        .map(|k| format!("[[landmarks]]\nname = \"l{k}\"\nat = [10, 10]\n\n"))
        .collect();
    text.push_str("[mission]");
    text
}

#[test]
fn class_6_outputs_never_clobber_inputs() {
    let d = Dir::new();
    let world = d.write("w.toml", WORLD);
    let alias = d.dir.path().join(".").join("w.toml");
    let run = expect("render -o W", &["render", s(&world), "-o", s(&alias)], 2, &[&world]);
    assert!(run.stderr().contains("same file as an input"), "{}", run.stderr());
    let run = expect(
        "render -o DIR",
        &["render", s(&world), "-o", s(d.dir.path())],
        2,
        &[&world],
    );
    assert!(run.stderr().contains("is a directory"), "{}", run.stderr());
    let args = ["plan", s(&world), "--time", "0.2", "--svg", s(&alias)];
    let run = expect("plan --svg W", &args, 2, &[&world]);
    assert!(run.stderr().contains("same file as an input"), "{}", run.stderr());
    // The map image a world names is an input too.
    let img = d.write("m.pgm", [&b"P5 4 4 255\n"[..], &[255u8; 16]].concat());
    let yaml = d.write("m.yaml", map_yaml("m.pgm"));
    let map_world = d.write("m.toml", map_world("m.yaml").replace("[0.5, 0.5]", "[2, 2]"));
    let run = expect(
        "render -o IMAGE",
        &["render", s(&map_world), "-o", s(&img)],
        2,
        &[&map_world, &yaml, &img],
    );
    assert!(run.stderr().contains("same file as an input"), "{}", run.stderr());
    // A good output is written whole, with no temporary file left beside it.
    let svg = d.path("w.svg");
    expect("render", &["render", s(&world), "-o", s(&svg)], 0, &[&world]);
    assert!(std::fs::read_to_string(&svg).unwrap().trim_end().ends_with("</svg>"));
    let names: Vec<String> = std::fs::read_dir(d.dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with(".da-tpp")), "{names:?}");
}

/// Runs `da-tpp` with `args` (`WORLD` stands for a copy of the fixture `world`, and every other argument is
/// passed as is), sends it `signal` after `after`, and returns what it gave back. Under prlimit the child is
/// prlimit itself, which execs da-tpp: the pid is the same.
fn interrupted(d: &Dir, world: &str, args: &[&str], after: Duration, signal: &str) -> Output {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(world);
    let world = d.write("w.toml", std::fs::read(fixture).unwrap());
    let args: Vec<&str> = args.iter().map(|&a| if a == "WORLD" { s(&world) } else { a }).collect();
    let child = command(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    let sent = Command::new("kill").args([signal, &child.id().to_string()]).status();
    assert!(sent.is_ok_and(|s| s.success()));
    let start = Instant::now();
    let out = child.wait_with_output().unwrap();
    assert!(start.elapsed() < TIME_LIMIT);
    out
}

#[test]
fn class_7_an_interrupted_plan_exits_130_and_prints_nothing() {
    let d = Dir::new();
    let args = ["plan", "WORLD", "--time", "60", "--json"];
    let out = interrupted(&d, "cluttered-100.toml", &args, Duration::from_millis(700), "-TERM");
    assert_eq!(out.status.code(), Some(130), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty(), "nothing partial on stdout");
}

#[test]
fn class_7_an_interrupted_simulate_writes_the_trace_so_far() {
    let d = Dir::new();
    let trace = d.path("trace.json");
    let args = ["simulate", "WORLD", "--trace", s(&trace)];
    let out = interrupted(&d, "cluttered-300.toml", &args, Duration::from_millis(2500), "-INT");
    assert_eq!(out.status.code(), Some(130), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&trace).unwrap()).expect("a whole trace");
    assert_eq!(v["interrupted"].as_bool(), Some(true), "{v}");
    assert_eq!(v["completed"].as_bool(), Some(false), "{v}");
}

#[test]
fn class_8_messages_are_one_escaped_sentence() {
    let d = Dir::new();
    let world = d.write(
        "names.toml",
        WORLD.replace("name = \"shelf\"", "name = \"sh\\\"elf\\n\\u001b[31mred\""),
    );
    let run = expect("escaped names", &["validate", s(&world)], 0, &[&world]);
    assert_eq!(run.stdout().lines().count(), 1, "{}", run.stdout());
    assert!(!run.stdout().contains('\u{1b}'), "{}", run.stdout());
    let bad = d.write(
        "bad.toml",
        WORLD.replace("start = \"base\"", "start = \"ba\\u001b]0;x\\u0007se\""),
    );
    expect("escaped error", &["validate", s(&bad)], 2, &[&bad]);
    // No arguments: the usage, on stderr, exit 2.
    let out = command(&[]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("Usage"), "usage is shown");
    for (flag, value, needle) in [("--time", "-1", "seconds"), ("--seed", "-1", "whole number")] {
        let run = expect(flag, &["plan", s(&world), flag, value], 2, &[&world]);
        assert!(
            run.stderr().contains(flag) && run.stderr().contains(needle),
            "{}",
            run.stderr()
        );
    }
}
