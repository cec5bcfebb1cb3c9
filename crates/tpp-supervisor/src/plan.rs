//! The action-motion sequence (the paper's output of Fig. 1) and its JSON face, `da-tpp plan --json`
//! (`CONTRACTS.md` section 3).
//!
//! [`ActionSequence`] is what the supervisor works with: moves between places with their real paths and
//! exact costs, and tasks. [`PlanJson`] is what leaves the program; [`PlanJson::new`] builds it from a
//! sequence and serialises the fields in the contract's order, adding a few optional ones
//! (`task_planner_note`, `task_solver`, `task_optimal`, `iterations`, `vertices`).

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use tpp_geom::{LandmarkId, Point, Real, Space, World};

/// Where a move starts: a landmark, or the robot's own position (the temporary landmark of a global re-plan).
#[derive(Clone, Debug, PartialEq)]
pub enum Place {
    /// A landmark of the world.
    Landmark(LandmarkId),
    /// A temporary landmark: the robot's position when a global re-plan happened.
    Temporary {
        /// Its name, distinct from every landmark's.
        name: String,
        /// Where it is.
        at: Point,
    },
}

impl Place {
    /// The place's name in `world`.
    pub fn name<'a>(&'a self, world: &'a World) -> &'a str {
        match self {
            Place::Landmark(id) => &world.landmark(*id).name,
            Place::Temporary { name, .. } => name,
        }
    }

    /// The place's position in `world`.
    pub fn point(&self, world: &World) -> Point {
        match self {
            Place::Landmark(id) => world.landmark(*id).at,
            Place::Temporary { at, .. } => *at,
        }
    }
}

/// A move along a real path.
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// Where it starts.
    pub from: Place,
    /// The landmark it ends at.
    pub to: LandmarkId,
    /// The polyline of robot centres, from `from`'s point to `to`'s point exactly.
    pub path: Vec<Point>,
    /// Exact section-1 cost of `path` in the space it was planned in.
    pub cost: Real,
    /// Length of `path`, metres.
    pub length: Real,
}

impl Move {
    /// A move along `points`, scored exactly in `exact`.
    pub fn scored(from: Place, to: LandmarkId, points: Vec<Point>, exact: &Space) -> Self {
        let score = exact.score_path(&points);
        Self {
            from,
            to,
            path: points,
            cost: score.cost,
            length: score.length,
        }
    }
}

/// A task done where the robot is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TaskAction {
    /// The task's name (the action's name in the plan).
    pub name: String,
    /// The landmark it is done at.
    pub at: LandmarkId,
    /// Its position among the tasks of that landmark in the world file.
    pub index: usize,
}

/// One step of an action-motion sequence.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Drive along a path.
    Move(Move),
    /// Do a task.
    Task(TaskAction),
}

/// An action-motion sequence with what the task planner said about it.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ActionSequence {
    /// The steps in order.
    pub steps: Vec<Action>,
    /// Task landmarks (and the goal) that no path reaches; their tasks are left out.
    pub unreachable: Vec<LandmarkId>,
    /// The task planner's name for the solver that produced the order (`native-exact`, `lpg`, ...).
    pub solver: String,
    /// True when that solver proved the order optimal for the costs it was given.
    pub optimal: bool,
}

impl ActionSequence {
    /// The sum of the moves' costs.
    pub fn total_cost(&self) -> Real {
        // `+ 0.0` turns the -0.0 of an empty sum into 0.0.
        self.moves().map(|m| m.cost).sum::<Real>() + 0.0
    }

    /// The sum of the moves' lengths.
    pub fn total_length(&self) -> Real {
        self.moves().map(|m| m.length).sum::<Real>() + 0.0
    }

    /// The moves, in order.
    pub fn moves(&self) -> impl Iterator<Item = &Move> + '_ {
        self.steps.iter().filter_map(|s| match s {
            Action::Move(m) => Some(m),
            Action::Task(_) => None,
        })
    }

    /// True when every task landmark is served and the goal reached.
    pub fn is_feasible(&self) -> bool {
        self.unreachable.is_empty()
    }

    /// The places visited in order: the first move's start, then every move's end (the start alone when
    /// there is no move).
    pub fn order_names(&self, world: &World, start: &Place) -> Vec<String> {
        let mut names = vec![start.name(world).to_string()];
        names.extend(self.moves().map(|m| world.landmark(m.to).name.clone()));
        names
    }
}

/// The figures of a base-planner run that go into the JSON beside the sequence.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanMeta {
    /// The seed used.
    pub seed: u64,
    /// The planner that produced the order, by its command-line name (`native`, `lpg`, `enhsp`, `metric-ff`).
    pub task_planner: String,
    /// Why the requested planner did not produce the order, when it failed.
    pub task_planner_note: Option<String>,
    /// Measured wall time of the whole planning, seconds.
    pub planning_time_s: Real,
    /// Multi-tree iterations run.
    pub iterations: u64,
    /// Vertices over all trees.
    pub vertices: usize,
    /// Required landmarks not served and not proven unreachable: not connected within the budget (a subset
    /// of the sequence's `unreachable`).
    pub unconnected: Vec<LandmarkId>,
}

/// `da-tpp plan --json`: the JSON of `CONTRACTS.md` section 3.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanJson {
    /// World name.
    pub world: String,
    /// Seed used.
    pub seed: u64,
    /// The planner that produced the task order (`native`, `lpg`, `enhsp`, `metric-ff`).
    pub task_planner: String,
    /// Present when the requested planner failed and another produced the order: why.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub task_planner_note: Option<String>,
    /// The solver inside the planner (`native-exact`, `native-heuristic`, `lpg`, ...).
    pub task_solver: String,
    /// True when the task order is proven optimal for the path costs found.
    pub task_optimal: bool,
    /// Measured wall time of the planning, seconds (a time field: not reproducible).
    pub planning_time_s: Real,
    /// Multi-tree iterations run.
    pub iterations: u64,
    /// Vertices over all trees.
    pub vertices: usize,
    /// True when every task landmark is reached (and the goal, if set).
    pub feasible: bool,
    /// Names of the required landmarks proven unreachable (no path exists), in world order.
    pub unreachable: Vec<String>,
    /// Names of the required landmarks neither reached nor proven unreachable within the budget.
    pub unconnected: Vec<String>,
    /// Sum of the moves' costs.
    pub total_cost: Real,
    /// Sum of the moves' lengths.
    pub total_length: Real,
    /// The action-motion sequence.
    pub steps: Vec<StepJson>,
}

/// One step of [`PlanJson`]: `{"action": "move", "from", "to", "cost", "length", "path"}` or
/// `{"action": TASK, "at"}`.
#[derive(Clone, Debug, PartialEq)]
pub enum StepJson {
    /// A move.
    Move {
        /// Name of the place it starts at.
        from: String,
        /// Name of the landmark it ends at.
        to: String,
        /// Section-1 cost of the path.
        cost: Real,
        /// Length of the path.
        length: Real,
        /// The path, `[x, y]` per point.
        path: Vec<[Real; 2]>,
    },
    /// A task.
    Task {
        /// The task's name.
        action: String,
        /// The landmark.
        at: String,
    },
}

impl Serialize for StepJson {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            StepJson::Move {
                from,
                to,
                cost,
                length,
                path,
            } => {
                let mut map = serializer.serialize_map(Some(6))?;
                map.serialize_entry("action", "move")?;
                map.serialize_entry("from", from)?;
                map.serialize_entry("to", to)?;
                map.serialize_entry("cost", cost)?;
                map.serialize_entry("length", length)?;
                map.serialize_entry("path", path)?;
                map.end()
            }
            StepJson::Task { action, at } => {
                let mut map = serializer.serialize_map(Some(2))?;
                map.serialize_entry("action", action)?;
                map.serialize_entry("at", at)?;
                map.end()
            }
        }
    }
}

/// The steps of `sequence` in JSON form, names taken from `world`.
pub fn steps_json(sequence: &ActionSequence, world: &World) -> Vec<StepJson> {
    sequence
        .steps
        .iter()
        .map(|s| match s {
            Action::Move(m) => StepJson::Move {
                from: m.from.name(world).to_string(),
                to: world.landmark(m.to).name.clone(),
                cost: m.cost,
                length: m.length,
                path: m.path.iter().map(|p| [p.x, p.y]).collect(),
            },
            Action::Task(t) => StepJson::Task {
                action: t.name.clone(),
                at: world.landmark(t.at).name.clone(),
            },
        })
        .collect()
}

impl PlanJson {
    /// The JSON of `sequence` planned in `world`.
    pub fn new(world: &World, sequence: &ActionSequence, meta: &PlanMeta) -> Self {
        let mut unreachable = sequence.unreachable.clone();
        unreachable.sort_unstable();
        unreachable.dedup();
        let mut unconnected = meta.unconnected.clone();
        unconnected.sort_unstable();
        unconnected.dedup();
        unreachable.retain(|id| !unconnected.contains(id));
        let names = |ids: &[LandmarkId]| ids.iter().map(|&id| world.landmark(id).name.clone()).collect();
        Self {
            world: world.name.clone(),
            seed: meta.seed,
            task_planner: meta.task_planner.clone(),
            task_planner_note: meta.task_planner_note.clone(),
            task_solver: sequence.solver.clone(),
            task_optimal: sequence.optimal,
            planning_time_s: meta.planning_time_s,
            iterations: meta.iterations,
            vertices: meta.vertices,
            feasible: sequence.is_feasible(),
            unreachable: names(&unreachable),
            unconnected: names(&unconnected),
            total_cost: sequence.total_cost(),
            total_length: sequence.total_length(),
            steps: steps_json(sequence, world),
        }
    }

    /// The JSON text, pretty-printed, with a final newline.
    pub fn to_json_string(&self) -> String {
        // Serialising plain strings, numbers and vectors into a String cannot fail.
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    #[test]
    fn steps_serialise_in_contract_order() {
        let step = StepJson::Move {
            from: "base".into(),
            to: "a".into(),
            cost: 2.5,
            length: 2.0,
            path: vec![[0.0, 0.0], [2.0, 0.0]],
        };
        let text = serde_json::to_string(&step).unwrap();
        assert_eq!(
            text,
            r#"{"action":"move","from":"base","to":"a","cost":2.5,"length":2.0,"path":[[0.0,0.0],[2.0,0.0]]}"#
        );
        let task = StepJson::Task {
            action: "pick".into(),
            at: "a".into(),
        };
        assert_eq!(serde_json::to_string(&task).unwrap(), r#"{"action":"pick","at":"a"}"#);
    }

    #[test]
    fn totals_sum_the_moves() {
        let m = |c: Real, l: Real| {
            Action::Move(Move {
                from: Place::Landmark(LandmarkId(0)),
                to: LandmarkId(1),
                path: vec![point(0.0, 0.0), point(1.0, 0.0)],
                cost: c,
                length: l,
            })
        };
        let task = Action::Task(TaskAction {
            name: "pick".into(),
            at: LandmarkId(1),
            index: 0,
        });
        let seq = ActionSequence {
            steps: vec![m(2.0, 1.0), task, m(3.5, 2.0)],
            unreachable: vec![],
            solver: "native-exact".into(),
            optimal: true,
        };
        assert_eq!(seq.total_cost(), 5.5);
        assert_eq!(seq.total_length(), 3.0);
        assert_eq!(seq.moves().count(), 2);
        assert!(seq.is_feasible());
    }
}
