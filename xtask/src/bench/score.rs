//! Scoring of every planner's plan by the same exact eq. (1) code (`tpp_geom::Space::score_path`), so the
//! tables compare like with like. A plan that breaks any rule counts as a failure, never as a score.

use tpp_geom::{LandmarkId, ObstacleSet, Point, Real, Space, World};

/// One move of a mission plan: from a landmark to a landmark along a polyline.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedMove {
    /// Where the move starts.
    pub from: LandmarkId,
    /// Where it ends.
    pub to: LandmarkId,
    /// Robot centres from `from`'s point to `to`'s point.
    pub path: Vec<Point>,
}

/// The verdict on a plan.
#[derive(Clone, Debug, PartialEq)]
pub enum Score {
    /// Every rule holds: the exact total cost and length.
    Valid {
        /// Sum of the moves' exact eq. (1) costs.
        cost: Real,
        /// Sum of their lengths.
        length: Real,
    },
    /// Some rule is broken; the reason.
    Invalid(String),
}

/// Scores `moves` as a mission of `world`: the first move starts at the mission start, consecutive moves
/// chain, every path runs between its landmarks' points and is valid against the known obstacles, every task
/// landmark is visited, and the last move ends at the goal when there is one.
pub fn score_mission(world: &World, space: &Space, moves: &[PlannedMove]) -> Score {
    let mut at = world.mission.start;
    let mut visited = vec![false; world.landmarks.len()];
    visited[at.index()] = true;
    let (mut cost, mut length) = (0.0, 0.0);
    for (k, m) in moves.iter().enumerate() {
        if m.from != at {
            return Score::Invalid(format!("move {k} starts at {} but the robot is at {}", m.from, at));
        }
        let (Some(first), Some(last)) = (m.path.first(), m.path.last()) else {
            return Score::Invalid(format!("move {k} has an empty path"));
        };
        if *first != world.landmark(m.from).at || *last != world.landmark(m.to).at {
            return Score::Invalid(format!("move {k} does not run between its landmarks' points"));
        }
        let s = space.score_path(&m.path);
        if !s.valid || !s.cost.is_finite() {
            return Score::Invalid(format!(
                "move {k} ({} -> {}) is not valid against the known obstacles",
                m.from, m.to
            ));
        }
        cost += s.cost;
        length += s.length;
        at = m.to;
        visited[at.index()] = true;
    }
    for (i, l) in world.landmarks.iter().enumerate() {
        if !l.tasks.is_empty() && !visited[i] {
            return Score::Invalid(format!("task landmark {:?} is never visited", l.name));
        }
    }
    if let Some(goal) = world.mission.goal {
        if at != goal {
            return Score::Invalid(format!("the plan ends at {at}, not at the goal {goal}"));
        }
    }
    Score::Valid { cost, length }
}

/// The space every plan of `world` is scored in: its known obstacles, exact clearance.
pub fn scoring_space(world: &World) -> Space {
    Space::from_world(world, ObstacleSet::Known)
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, Landmark, Mission, Obstacle, ObstacleSource, Shape};

    fn world() -> World {
        World {
            name: "t".into(),
            bounds: Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            robot: Default::default(),
            cost: Default::default(),
            planner: Default::default(),
            obstacles: vec![Obstacle::fixed(
                Shape::Rect {
                    min: point(9.0, 0.0),
                    max: point(11.0, 12.0),
                },
                true,
                ObstacleSource::Generated,
            )],
            landmarks: vec![
                Landmark {
                    name: "base".into(),
                    at: point(3.0, 3.0),
                    tasks: vec![],
                },
                Landmark {
                    name: "a".into(),
                    at: point(17.0, 3.0),
                    tasks: vec!["pick".into()],
                },
            ],
            mission: Mission {
                start: LandmarkId(0),
                goal: Some(LandmarkId(0)),
                start_heading: None,
            },
        }
    }

    #[test]
    fn valid_round_trip_scores_and_shortcuts_fail() {
        let w = world();
        let space = scoring_space(&w);
        let around = vec![point(3.0, 3.0), point(8.0, 15.0), point(12.0, 15.0), point(17.0, 3.0)];
        let mut back = around.clone();
        back.reverse();
        let moves = vec![
            PlannedMove {
                from: LandmarkId(0),
                to: LandmarkId(1),
                path: around.clone(),
            },
            PlannedMove {
                from: LandmarkId(1),
                to: LandmarkId(0),
                path: back,
            },
        ];
        let Score::Valid { cost, length } = score_mission(&w, &space, &moves) else {
            panic!("valid plan")
        };
        let one = space.score_path(&around);
        assert!((cost - 2.0 * one.cost).abs() < 1e-9 * cost);
        assert!((length - 2.0 * one.length).abs() < 1e-9);

        let through = vec![point(3.0, 3.0), point(17.0, 3.0)];
        let bad = vec![
            PlannedMove {
                from: LandmarkId(0),
                to: LandmarkId(1),
                path: through.clone(),
            },
            PlannedMove {
                from: LandmarkId(1),
                to: LandmarkId(0),
                path: through.into_iter().rev().collect(),
            },
        ];
        assert!(matches!(score_mission(&w, &space, &bad), Score::Invalid(_)));
        assert!(matches!(score_mission(&w, &space, &moves[..1]), Score::Invalid(r) if r.contains("goal")));
        assert!(matches!(score_mission(&w, &space, &[]), Score::Invalid(r) if r.contains("never visited")));
    }
}
