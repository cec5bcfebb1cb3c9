//! Writing a [`World`] back to the TOML of `CONTRACTS.md` section 1.
//!
//! Every section is written in full (defaults included), numbers in Rust's shortest round-trip form, so
//! [`crate::io::parse_world`] reads back an equal world. Obstacles from occupancy maps (and generated
//! ones) are written as plain `[[obstacles]]` entries: the re-read world has the same shapes in the same
//! order, each with source [`ObstacleSource::Listed`] of its position (see [`as_written`]).

use std::fmt::Write as _;

use crate::math::{Point, Real};
use crate::shape::Shape;
use crate::world::{Obstacle, ObstacleSource, World};

/// The world as TOML text, which [`crate::io::parse_world`] reads back to [`as_written`]`(world)`.
///
/// `world` should keep the rules of `CONTRACTS.md` section 1 (as every parsed world does); a world that
/// breaks one (say, a landmark inside an obstacle) is written as it is, and reading it back reports the
/// broken rule. Seeds above `i64::MAX` are written as plain integers: this module reads them back, though
/// the TOML specification limits integers to 64-bit signed values.
pub fn world_to_toml(world: &World) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail; the results of `writeln!` are ignored for that reason.
    let _ = writeln!(out, "name = {}", quote(&world.name));
    let _ = writeln!(
        out,
        "\n[bounds]\nmin = {}\nmax = {}",
        pair(world.bounds.min),
        pair(world.bounds.max)
    );
    let r = &world.robot;
    let _ = writeln!(
        out,
        "\n[robot]\nradius = {}\nspeed = {}\nsensor_range = {}\nsensor_rays = {}\nscan_rate = {}\nbraking = {}",
        num(r.radius),
        num(r.speed),
        num(r.sensor_range),
        r.sensor_rays,
        num(r.scan_rate),
        num(r.braking)
    );
    let _ = writeln!(
        out,
        "sensor_cell = {}\nsensor_noise = {}",
        num(r.sensor_cell),
        num(r.sensor_noise)
    );
    // The body's keys only when they differ from a point body's defaults (older files stay as they were).
    let d = crate::world::Robot::default();
    if r.kinematics != d.kinematics || r.max_turn_rate != d.max_turn_rate || r.control_rate != d.control_rate {
        let _ = writeln!(
            out,
            "kinematics = {}\nmax_turn_rate = {}\ncontrol_rate = {}",
            quote(r.kinematics.name()),
            num(r.max_turn_rate),
            num(r.control_rate)
        );
    }
    if r.accel != r.braking {
        let _ = writeln!(out, "accel = {}", num(r.accel));
    }
    let c = &world.cost;
    let _ = writeln!(
        out,
        "\n[cost]\nw_a = {}\nw_b = {}\nresolution = {}",
        num(c.w_a),
        num(c.w_b),
        num(c.resolution)
    );
    let p = &world.planner;
    let _ = writeln!(
        out,
        "\n[planner]\nseed = {}\neta_a = {}\neta_d = {}",
        p.seed,
        num(p.eta_a),
        num(p.eta_d)
    );
    for o in &world.obstacles {
        write_obstacle(&mut out, o);
    }
    for l in &world.landmarks {
        let _ = writeln!(out, "\n[[landmarks]]\nname = {}\nat = {}", quote(&l.name), pair(l.at));
        if !l.tasks.is_empty() {
            let tasks: Vec<String> = l.tasks.iter().map(|t| quote(t)).collect();
            let _ = writeln!(out, "tasks = [{}]", tasks.join(", "));
        }
    }
    out.push_str("\n[mission]\n");
    // A world names its own landmarks; an out-of-range id would be a broken World, written as is.
    let name_of = |id: crate::ids::LandmarkId| world.landmarks.get(id.index()).map_or("", |l| l.name.as_str());
    let _ = writeln!(out, "start = {}", quote(name_of(world.mission.start)));
    if let Some(goal) = world.mission.goal {
        let _ = writeln!(out, "goal = {}", quote(name_of(goal)));
    }
    if let Some(h) = world.mission.start_heading {
        let _ = writeln!(out, "start_heading = {}", num(h));
    }
    out
}

/// One `[[obstacles]]` table.
fn write_obstacle(out: &mut String, o: &Obstacle) {
    out.push_str("\n[[obstacles]]\n");
    match &o.shape {
        Shape::Rect { min, max } => {
            let _ = writeln!(out, "shape = \"rect\"\nmin = {}\nmax = {}", pair(*min), pair(*max));
        }
        Shape::Circle { center, radius } => {
            let _ = writeln!(
                out,
                "shape = \"circle\"\ncenter = {}\nradius = {}",
                pair(*center),
                num(*radius)
            );
        }
        Shape::Polygon { points } => {
            let pts: Vec<String> = points.iter().map(|q| pair(*q)).collect();
            let _ = writeln!(out, "shape = \"polygon\"\npoints = [{}]", pts.join(", "));
        }
    }
    if !o.known {
        out.push_str("known = false\n");
    }
    write_motion(out, o);
}

/// The `present`, `route` and `speed` keys of an obstacle, when it has them.
fn write_motion(out: &mut String, o: &Obstacle) {
    if let Some(p) = o.present {
        match p.until {
            Some(u) => {
                let _ = writeln!(out, "present = [{}, {}]", num(p.from), num(u));
            }
            None => {
                let _ = writeln!(out, "present = [{}]", num(p.from));
            }
        }
    }
    if let Some(r) = &o.route {
        let pts: Vec<String> = r.points.iter().map(|q| pair(*q)).collect();
        let _ = writeln!(out, "route = [{}]\nspeed = {}", pts.join(", "), num(r.speed));
    }
}

/// `world` as [`world_to_toml`] writes it and [`crate::io::parse_world`] reads it back: every obstacle's
/// source becomes [`ObstacleSource::Listed`] of its position. For a world read from a file without
/// occupancy maps this is the world itself.
pub fn as_written(world: &World) -> World {
    let mut w = world.clone();
    for (i, o) in w.obstacles.iter_mut().enumerate() {
        *o = Obstacle {
            source: ObstacleSource::Listed(i),
            ..o.clone()
        };
    }
    w
}

/// A float in a form TOML reads back to the same bits: Rust's `Debug` is the shortest round-trip form
/// and always has a `.` or an exponent (`1.0`, `0.1`, `1e-7`, `-0.0`).
fn num(x: Real) -> String {
    format!("{x:?}")
}

fn pair(p: Point) -> String {
    format!("[{}, {}]", num(p.x), num(p.y))
}

/// A TOML basic string.
fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_keep_their_bits() {
        for x in [0.1, 1.0, -0.0, 1e-7, 123456.789, f64::MIN_POSITIVE, 1e6, 2.0f64.sqrt()] {
            let text = format!("v = {}", num(x));
            let back: toml::Table = toml::from_str(&text).unwrap();
            assert_eq!(back["v"].as_float().unwrap().to_bits(), x.to_bits(), "{text}");
        }
    }

    #[test]
    fn strings_are_escaped() {
        let s = "a \"quoted\" \\ name\twith\u{1} control";
        let text = format!("v = {}", quote(s));
        let back: toml::Table = toml::from_str(&text).unwrap();
        assert_eq!(back["v"].as_str().unwrap(), s);
    }
}
