//! Property tests of the readers on hostile input: random bytes and random structure fed to the world
//! TOML reader, the map YAML reader and the PGM and PNG decoders. Each must answer `Ok` or an error
//! whose message starts with the file it is about, never panic, and stay fast. 12,000 cases in all
//! (4 x 3,000), at a fixed seed so that CI runs the same cases every time.

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use tpp_geom::io::parse_world;
use tpp_geom::io::ros::{decode, parse_metadata, Semantics};

fn config() -> Config {
    Config {
        cases: 3000,
        rng_seed: RngSeed::Fixed(14),
        failure_persistence: None,
        ..Config::default()
    }
}

const WORLD: &str = "name = \"w\"\n[bounds]\nmin = [0, 0]\nmax = [20, 20]\n[robot]\nradius = 0.5\n\
                     [[obstacles]]\nshape = \"polygon\"\npoints = [[5, 5], [9, 5], [7, 9]]\n\
                     [[landmarks]]\nname = \"a\"\nat = [2, 2]\ntasks = [\"pick\"]\n\
                     [[landmarks]]\nname = \"b\"\nat = [18, 18]\n[mission]\nstart = \"a\"\ngoal = \"b\"\n";

const YAML: &str = "image: m.pgm\nresolution: 0.05\norigin: [-1.0, -1.0, 0.0]\nnegate: 0\n\
                    occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";

/// Pieces of the world and YAML grammars, to splice in at random places.
const TOKENS: &[&str] = &[
    "[",
    "]",
    "{",
    "}",
    "\"",
    "=",
    ",",
    "\n",
    "[[obstacles]]\n",
    "[[landmarks]]\n",
    "1e400",
    "-0",
    "nan",
    "inf",
    "shape = \"circle\"",
    "points = [",
    "at = [",
    "tasks = [",
    ": ",
    "- ",
    "&a ",
    "*a",
    "!!str ",
    "#",
    "\u{1b}",
    "\0",
    "999999999999999999999",
];

/// `base` with `edits` applied: each (position, token) inserts a token, each (position, None) deletes a byte.
fn mutate(base: &str, edits: &[(usize, Option<usize>)]) -> Vec<u8> {
    let mut bytes = base.as_bytes().to_vec();
    for &(at, token) in edits {
        let at = at % (bytes.len() + 1);
        match token {
            Some(t) => {
                let t = TOKENS[t % TOKENS.len()].as_bytes();
                bytes.splice(at..at, t.iter().copied());
            }
            None if at < bytes.len() => {
                bytes.remove(at);
            }
            None => {}
        }
    }
    bytes
}

fn edits() -> impl Strategy<Value = Vec<(usize, Option<usize>)>> {
    prop::collection::vec((0usize..4096, prop::option::of(0usize..64)), 1..8)
}

/// A small valid binary PGM or PNG, the base of image mutations.
fn image(png: bool) -> Vec<u8> {
    let pixels: Vec<u8> = (0..12u8).map(|k| k * 20).collect();
    if !png {
        let mut out = b"P5\n4 3\n255\n".to_vec();
        out.extend(&pixels);
        return out;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, 4, 3);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().unwrap();
        writer.write_image_data(&pixels).unwrap();
    }
    out
}

fn check_world(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    if let Err(e) = parse_world(&text, Path::new("fuzz.toml")) {
        let msg = e.to_string();
        assert!(msg.starts_with("fuzz.toml"), "{msg}");
        assert!(!msg.contains('\n') || text.contains('\n'), "{msg}");
    }
}

fn check_yaml(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    if let Err(e) = parse_metadata(&text, Path::new("fuzz.yaml"), Semantics::Ros1) {
        assert!(e.to_string().starts_with("fuzz.yaml"), "{e}");
    }
}

fn check_image(bytes: &[u8]) {
    if let Err(e) = decode(bytes, Path::new("fuzz.img")) {
        assert!(e.to_string().starts_with("fuzz.img"), "{e}");
    }
}

proptest! {
    #![proptest_config(config())]

    /// World TOML: random bytes half the time, a mutated valid world the other half.
    #[test]
    fn world_reader_never_panics(raw in prop::collection::vec(any::<u8>(), 0..256), e in edits(), pick in any::<bool>()) {
        let bytes = if pick { raw } else { mutate(WORLD, &e) };
        check_world(&bytes);
    }

    /// Map YAML: random bytes or a mutated map_server YAML.
    #[test]
    fn map_yaml_reader_never_panics(raw in prop::collection::vec(any::<u8>(), 0..256), e in edits(), pick in any::<bool>()) {
        let bytes = if pick { raw } else { mutate(YAML, &e) };
        check_yaml(&bytes);
    }

    /// PGM: random bytes behind a PGM magic, or a valid PGM with bytes flipped or cut.
    #[test]
    fn pgm_decoder_never_panics(raw in prop::collection::vec(any::<u8>(), 0..64), flips in prop::collection::vec((0usize..64, any::<u8>()), 0..6), cut in 0usize..64, pick in any::<bool>()) {
        let bytes = if pick {
            let mut b = if raw.first() == Some(&0) { b"P2 ".to_vec() } else { b"P5 ".to_vec() };
            b.extend(raw);
            b
        } else {
            let mut b = image(false);
            for (at, v) in flips { let n = b.len(); b[at % n] = v; }
            b.truncate(b.len().saturating_sub(cut % 8));
            b
        };
        check_image(&bytes);
    }

    /// PNG: a valid PNG with bytes flipped or cut (the header's CRC stops most flips early, so some
    /// flips land past it, in the data).
    #[test]
    fn png_decoder_never_panics(flips in prop::collection::vec((0usize..128, any::<u8>()), 1..6), cut in 0usize..32) {
        let mut b = image(true);
        for (at, v) in flips { let n = b.len(); b[at % n] = v; }
        b.truncate(b.len().saturating_sub(cut));
        check_image(&b);
    }
}
