//! `simulate --html`: the replay page in a real browser (headless Chromium), checked against the trace:
//! `#t=` opens the page at that time, `output#robot` holds the interpolated position and `output#events` the
//! number of events so far; a screenshot is not blank; the page asks for nothing over the network; bad
//! output paths exit 2 before the run.

mod views_support;

use views_support::{da_tpp, executed, headless, page_url, robot_at, run, s};

/// The attribute `name` of the first `<output id="ID" ...>` of a dumped DOM.
fn output_attr(dom: &str, id: &str, name: &str) -> String {
    let start = dom
        .find(&format!("<output id=\"{id}\""))
        .unwrap_or_else(|| panic!("no output#{id} in the DOM"));
    let tag = &dom[start..start + dom[start..].find('>').unwrap()];
    let key = format!("{name}=\"");
    let at = tag
        .find(&key)
        .unwrap_or_else(|| panic!("output#{id} has no {name}: {tag}"))
        + key.len();
    tag[at..at + tag[at..].find('"').unwrap()].to_string()
}

/// The text of `<output id="ID">`.
fn output_text(dom: &str, id: &str) -> String {
    let start = dom.find(&format!("<output id=\"{id}\"")).unwrap();
    let open = start + dom[start..].find('>').unwrap() + 1;
    dom[open..open + dom[open..].find("</output>").unwrap()].to_string()
}

#[test]
fn the_page_at_fragment_times_agrees_with_the_trace() {
    let run = run();
    let path = executed(&run.trace);
    let events = run.trace["events"].as_array().unwrap();
    let end = path.last().unwrap()[0];
    assert!(end > 10.0, "the mission is long enough to test: {end} s");
    // Include the time of an event exactly (count includes it) and times between points.
    let at_event = events
        .iter()
        .map(|e| e["t"].as_f64().unwrap())
        .find(|&t| t > 1.0)
        .unwrap();
    for t in [0.0, 1.234, end * 0.25, at_event, end * 0.5 + 0.05, end * 0.9, end] {
        let url = page_url(&run.html, &format!("#t={t}"));
        let out = headless(&url, &["--virtual-time-budget=3000", "--dump-dom"]);
        let dom = String::from_utf8_lossy(&out.stdout);
        let shown_t: f64 = output_attr(&dom, "robot", "data-t").parse().unwrap();
        assert!((shown_t - t).abs() < 1e-9, "data-t {shown_t} for #t={t}");
        let x: f64 = output_attr(&dom, "robot", "data-x").parse().unwrap();
        let y: f64 = output_attr(&dom, "robot", "data-y").parse().unwrap();
        let (ex, ey) = robot_at(&path, t);
        assert!(
            (x - ex).abs() < 1e-3 && (y - ey).abs() < 1e-3,
            "robot at t={t}: page ({x}, {y}), trace ({ex}, {ey})"
        );
        let count: usize = output_attr(&dom, "events", "data-count").parse().unwrap();
        let expected: Vec<&serde_json::Value> = events.iter().filter(|e| e["t"].as_f64().unwrap() <= t).collect();
        assert_eq!(count, expected.len(), "events at t={t}");
        let last_kind = expected.last().map_or("", |e| e["kind"].as_str().unwrap());
        assert_eq!(output_text(&dom, "events"), last_kind, "last event named at t={t}");
    }
}

#[test]
fn a_screenshot_of_the_page_is_not_blank() {
    let run = run();
    let end = executed(&run.trace).last().unwrap()[0];
    let shot = run.dir.path().join(format!("shot-{}.png", std::process::id()));
    let url = page_url(&run.html, &format!("#t={}", end * 0.4));
    headless(
        &url,
        &[
            "--virtual-time-budget=3000",
            "--window-size=1100,700",
            &format!("--screenshot={}", s(&shot)),
        ],
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&shot).expect("a screenshot"),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1100, 700));
    let channels = info.color_type.samples();
    let mut colours: Vec<&[u8]> = buf[..info.buffer_size()].chunks(channels).collect();
    colours.sort_unstable();
    colours.dedup();
    // A blank or failed page has one or two colours; world, robot, legend and text give many more.
    assert!(
        colours.len() >= 50,
        "only {} distinct colours in the screenshot",
        colours.len()
    );
    // Keep a copy for the README picture when asked.
    if let Ok(dest) = std::env::var("DA_TPP_SCREENSHOT") {
        std::fs::copy(&shot, dest).unwrap();
    }
}

#[test]
fn the_page_is_self_contained() {
    let page = std::fs::read_to_string(&run().html).unwrap();
    for needle in [
        "http://",
        "https://",
        " src=",
        " href=",
        "fetch(",
        "XMLHttpRequest",
        "import(",
        "@import",
    ] {
        assert!(!page.contains(needle), "the page contains {needle:?}");
    }
    assert!(page.contains("<output id=\"robot\"") && page.contains("<output id=\"events\""));
}

#[test]
fn bad_output_paths_exit_2_before_the_run() {
    let run = run();
    let folder = run.dir.path();
    let missing = folder.join("no/such/dir/out.html");
    for (flag, target) in [
        ("--html", folder.to_path_buf()),
        ("--mcap", missing),
        ("--html", run.world.clone()),
    ] {
        let out = da_tpp(&["simulate", s(&run.world), "--time", "0.05", flag, s(&target)]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag} {}: {err}", target.display());
        assert_eq!(err.trim_end().lines().count(), 1, "one sentence: {err}");
        assert!(err.contains(s(&target)), "names the path: {err}");
        assert!(out.stdout.is_empty(), "no run happened");
    }
    let world = std::fs::read_to_string(&run.world).unwrap();
    assert_eq!(world, views_support::WORLD, "the world file is untouched");
}

#[test]
fn progress_bars_show_on_a_terminal_only() {
    let run = run();
    let world = s(&run.world);
    let piped = da_tpp(&["plan", world, "--time", "0.05"]);
    assert_eq!(piped.status.code(), Some(0));
    assert!(
        piped.stderr.is_empty(),
        "stderr is not a terminal, yet: {}",
        String::from_utf8_lossy(&piped.stderr)
    );
    // `script` (util-linux) runs the command on a pseudo-terminal and copies what it drew to stdout.
    let command = format!("{} plan {world} --time 0.05 >/dev/null", env!("CARGO_BIN_EXE_da-tpp"));
    let out = std::process::Command::new("script")
        .args(["-qec", &command, "/dev/null"])
        .output()
        .expect("this test needs `script` from util-linux to give the command a terminal");
    assert!(out.status.success(), "script: {}", String::from_utf8_lossy(&out.stderr));
    let drawn = String::from_utf8_lossy(&out.stdout);
    assert!(
        drawn.contains("plan [") && drawn.contains("of 0.05 s"),
        "no bar on the terminal: {drawn:?}"
    );
}
