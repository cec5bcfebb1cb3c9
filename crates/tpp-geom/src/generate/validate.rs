//! Checks of a [`GeneratorConfig`] before any work: every field in range, the structured and posts
//! dimensions passable by the robot, room for the landmarks, and a bounded obstacle count.

use super::{defaults, GenerateError, GeneratorConfig, WorldKind};
use crate::math::Real;

/// The error for `field` holding `value`, allowed `allowed`.
fn invalid(field: &'static str, value: impl std::fmt::Display, allowed: impl Into<String>) -> GenerateError {
    GenerateError::InvalidConfig {
        field,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// Checks `value` is finite and in `[lo, hi]`.
fn check_range(field: &'static str, value: Real, lo: Real, hi: Real) -> Result<(), GenerateError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(invalid(field, value, format!("a number in [{lo}, {hi}]")))
    }
}

/// Checks `value` is finite and more than `lo`.
fn check_above(field: &'static str, value: Real, lo: Real) -> Result<(), GenerateError> {
    if value.is_finite() && value > lo {
        Ok(())
    } else {
        Err(invalid(field, value, format!("a number more than {lo}")))
    }
}

/// Checks a `[min, max]` range field.
fn check_pair(field: &'static str, pair: [Real; 2], lo: Real, hi: Real) -> Result<(), GenerateError> {
    let ok = pair.iter().all(|v| v.is_finite()) && pair[0] > lo && pair[0] <= pair[1] && pair[1] <= hi;
    if ok {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("[{}, {}]", pair[0], pair[1]),
            format!("[min, max] with {lo} < min <= max <= {hi}"),
        ))
    }
}

/// Rejects configurations that cannot work before any work is done.
pub(super) fn validate(c: &GeneratorConfig) -> Result<(), GenerateError> {
    check_range("size", c.size, defaults::SIZE_MIN, defaults::SIZE_MAX)?;
    if c.landmarks < 1 || c.landmarks > defaults::LANDMARKS_MAX {
        return Err(invalid(
            "landmarks",
            c.landmarks,
            format!("a whole number in [1, {}]", defaults::LANDMARKS_MAX),
        ));
    }
    if !(c.obstacle_density.is_finite() && c.obstacle_density >= 0.0 && c.obstacle_density < defaults::DENSITY_LIMIT) {
        return Err(invalid(
            "obstacle_density",
            c.obstacle_density,
            format!("a number in [0, {})", defaults::DENSITY_LIMIT),
        ));
    }
    let [small, large] = c.obstacle_size;
    if !(small.is_finite() && large.is_finite() && small >= 0.1 && small <= large && large <= 0.5 * c.size) {
        let allowed = format!("[min, max] with 0.1 <= min <= max <= size / 2 = {}", 0.5 * c.size);
        return Err(invalid("obstacle_size", format!("[{small}, {large}]"), allowed));
    }
    check_range("unknown_fraction", c.unknown_fraction, 0.0, 1.0)?;
    check_range("movers", c.movers as Real, 0.0, 10_000.0)?;
    check_range("transients", c.transients as Real, 0.0, 10_000.0)?;
    check_above("robot.radius", c.robot.radius, 0.0)?;
    if c.robot.radius > 0.125 * c.size {
        return Err(invalid(
            "robot.radius",
            c.robot.radius,
            format!("at most size / 8 = {}", 0.125 * c.size),
        ));
    }
    check_above("robot.speed", c.robot.speed, 0.0)?;
    check_above("robot.sensor_range", c.robot.sensor_range, 0.0)?;
    if c.robot.sensor_rays < 1 {
        return Err(invalid(
            "robot.sensor_rays",
            c.robot.sensor_rays,
            "a whole number of at least 1",
        ));
    }
    check_range("landmark_clearance", c.landmark_clearance, 0.0, 0.25 * c.size)?;
    if let Some(s) = c.landmark_spacing {
        check_range("landmark_spacing", s, 0.0, c.size * std::f64::consts::SQRT_2)?;
    }
    if c.max_attempts < 1 {
        return Err(invalid("max_attempts", c.max_attempts, "a whole number of at least 1"));
    }
    if c.task.trim().is_empty() {
        return Err(invalid("task", format!("{:?}", c.task), "a non-empty name"));
    }
    if c.name.as_deref().is_some_and(|n| n.trim().is_empty()) {
        return Err(invalid("name", "empty", "a non-empty name or none"));
    }
    validate_structure(c)?;
    validate_posts(c)?;
    check_landmark_room(c)?;
    check_obstacle_count(c)
}

/// The structured dimensions must let the robot through doorways, corridors and streets.
fn validate_structure(c: &GeneratorConfig) -> Result<(), GenerateError> {
    if !matches!(c.kind, WorldKind::Structured(_)) {
        return Ok(());
    }
    let s = &c.structure;
    let passage = 2.0 * c.robot.radius + defaults::REACH_CELL;
    check_above("structure.wall_thickness", s.wall_thickness, 0.0)?;
    check_above("structure.door_width", s.door_width, passage)?;
    check_above("structure.corridor_width", s.corridor_width, passage)?;
    check_above("structure.building_size", s.building_size, 0.0)?;
    check_pair("structure.room_size", s.room_size, s.door_width + 0.6, c.size)?;
    check_pair("structure.block_size", s.block_size, 0.0, c.size)?;
    check_pair("structure.street_width", s.street_width, passage, c.size)
}

/// The posts must be thin and their passages wide enough for the reachability grid to prove them.
fn validate_posts(c: &GeneratorConfig) -> Result<(), GenerateError> {
    if c.kind != WorldKind::Posts {
        return Ok(());
    }
    check_range("posts.radius", c.posts.radius, 1e-3, 1.0)?;
    // The grid sees a passage only where a band of cells clears both posts by `robot.radius + cell / 2`.
    let least = (2.0 * c.robot.radius + 2.0 * defaults::POSTS_REACH_CELL) / (2.0 * c.robot.radius);
    check_pair("posts.passage", c.posts.passage, least, defaults::POST_PASSAGE_MAX)
}

/// A necessary condition for the landmarks to keep their spacing: points `d` apart in a square of side `L`
/// number at most about `1.155 (L / d + 1)^2` (hexagonal packing); beyond 1.2 times that, no layout works.
fn check_landmark_room(c: &GeneratorConfig) -> Result<(), GenerateError> {
    let spacing = c.effective_landmark_spacing();
    let side = c.size - 2.0 * (c.robot.radius + c.landmark_clearance);
    let too_many = if side <= 0.0 {
        true
    } else {
        spacing > 0.0 && c.landmarks as Real > 1.2 * 1.155 * (side / spacing + 1.0).powi(2)
    };
    if too_many {
        return Err(GenerateError::TooManyLandmarks {
            landmarks: c.landmarks,
            spacing,
            size: c.size,
        });
    }
    Ok(())
}

/// Rejects densities that would need more than [`defaults::OBSTACLES_MAX`] obstacles.
fn check_obstacle_count(c: &GeneratorConfig) -> Result<(), GenerateError> {
    let mean = 0.5 * (c.obstacle_size[0] + c.obstacle_size[1]);
    if c.kind == WorldKind::Posts {
        let most = c.posts.most_posts(c.size, c.robot.radius);
        if most > defaults::OBSTACLES_MAX as Real {
            let allowed = format!(
                "a side whose posts stay below {} (this one could hold {}); widen posts.passage or shrink the world",
                defaults::OBSTACLES_MAX,
                most.round()
            );
            return Err(invalid("size", c.size, allowed));
        }
        return Ok(());
    }
    // Half the square of the mean extent is below the mean area of every kind drawn.
    let estimate = c.obstacle_density * c.size * c.size / (0.5 * mean * mean);
    if estimate > defaults::OBSTACLES_MAX as Real {
        return Err(GenerateError::TooManyObstacles {
            density: c.obstacle_density,
            min_size: c.obstacle_size[0],
            estimate: estimate.round() as usize,
            limit: defaults::OBSTACLES_MAX,
        });
    }
    Ok(())
}
