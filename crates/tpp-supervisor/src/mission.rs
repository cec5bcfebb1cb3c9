//! From paths to tasks and back: the task problem of a mission built from the best pair paths and the
//! progress so far, and the task planner's order expanded into the action-motion sequence with real paths.
//!
//! Tasks are numbered in world order (every task of landmark 0, then of landmark 1, ...): that number is the
//! [`tpp_task::TaskId`] of the problem. The robot is either at a landmark or, after a global re-plan, at a
//! temporary landmark with a path to every landmark ([`RobotAt::Temporary`]); moves back into the temporary
//! landmark do not exist, so routes only leave it.
//!
//! The order the task planner returns lists direct moves only (a move that passes other landmarks is
//! expanded by `tpp-task` into the direct moves it stands for); every direct move becomes one [`Move`] with
//! the pair's real path, oriented and re-scored exactly.

use tpp_geom::{LandmarkId, Point, Real, Space, World};
use tpp_task::{CostMatrix, Node, Position, ProblemError, Progress, TaskId, TaskPlan, TaskProblem, TemporaryLandmark};
use tpp_trrt::PlannedPath;

use crate::plan::{Action, ActionSequence, Move, Place, TaskAction};

/// The best known path of every unordered pair of landmarks, with exact costs.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PairPaths {
    n: usize,
    /// Slot `j * (j - 1) / 2 + i` for `i < j`: the path from landmark `i` to landmark `j`.
    paths: Vec<Option<PlannedPath>>,
}

fn slot(i: usize, j: usize) -> usize {
    j * (j - 1) / 2 + i
}

impl PairPaths {
    /// No path between any of `n` landmarks.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            paths: vec![None; n * n.saturating_sub(1) / 2],
        }
    }

    /// Number of landmarks.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when there are no landmarks.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Sets the path of pair `(a, b)`; `path` runs from `a` to `b`. Ignores `a == b` and landmarks out of range.
    pub fn set(&mut self, a: usize, b: usize, path: Option<PlannedPath>) {
        if a == b || a >= self.n || b >= self.n {
            return;
        }
        let path = match path {
            Some(mut p) if a > b => {
                p.points.reverse();
                Some(p)
            }
            other => other,
        };
        self.paths[slot(a.min(b), a.max(b))] = path;
    }

    /// The stored path of pair `(a, b)` as stored (from the lower landmark to the higher).
    pub fn stored(&self, a: usize, b: usize) -> Option<&PlannedPath> {
        if a == b || a >= self.n || b >= self.n {
            return None;
        }
        self.paths[slot(a.min(b), a.max(b))].as_ref()
    }

    /// The cost of moving between `a` and `b`: 0 for `a == b`, `+inf` when no path is known.
    pub fn cost(&self, a: usize, b: usize) -> Real {
        if a == b {
            return 0.0;
        }
        self.stored(a, b).map_or(Real::INFINITY, |p| p.cost)
    }

    /// The points of the path from `a` to `b`, oriented that way.
    pub fn points(&self, a: usize, b: usize) -> Option<Vec<Point>> {
        let p = self.stored(a, b)?;
        let mut points = p.points.clone();
        if a > b {
            points.reverse();
        }
        Some(points)
    }
}

/// Where the robot is when tasks are planned.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotAt {
    /// At a landmark.
    Landmark(LandmarkId),
    /// Between landmarks, with a path (or none) from its position to every landmark.
    Temporary {
        /// Name of the temporary landmark (distinct from every landmark's).
        name: String,
        /// The robot's position.
        at: Point,
        /// `paths[i]`: the path from the robot to landmark `i`, with its exact cost.
        paths: Vec<Option<PlannedPath>>,
    },
}

impl RobotAt {
    /// The place it stands for.
    pub fn place(&self) -> Place {
        match self {
            RobotAt::Landmark(id) => Place::Landmark(*id),
            RobotAt::Temporary { name, at, .. } => Place::Temporary {
                name: name.clone(),
                at: *at,
            },
        }
    }
}

/// The tasks of a world, numbered in world order, and which are done.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TaskBook {
    /// `(landmark, index among its tasks)` of task `k`.
    tasks: Vec<(LandmarkId, usize)>,
    done: Vec<bool>,
}

impl TaskBook {
    /// Every task of `world`, none done.
    pub fn new(world: &World) -> Self {
        let tasks: Vec<(LandmarkId, usize)> = world
            .landmark_ids()
            .flat_map(|id| (0..world.landmark(id).tasks.len()).map(move |k| (id, k)))
            .collect();
        let done = vec![false; tasks.len()];
        Self { tasks, done }
    }

    /// Number of tasks.
    pub fn len(&self) -> usize {
        self.tasks.len()
    }

    /// True when the world has no task.
    pub fn is_empty(&self) -> bool {
        self.tasks.is_empty()
    }

    /// The number of the task `index` of landmark `at`.
    pub fn id(&self, at: LandmarkId, index: usize) -> Option<TaskId> {
        self.tasks
            .iter()
            .position(|&t| t == (at, index))
            .map(|k| TaskId(k as u32))
    }

    /// Marks the task done.
    pub fn mark_done(&mut self, at: LandmarkId, index: usize) {
        if let Some(k) = self.tasks.iter().position(|&t| t == (at, index)) {
            self.done[k] = true;
        }
    }

    /// True when the task is done.
    pub fn is_done(&self, at: LandmarkId, index: usize) -> bool {
        self.tasks
            .iter()
            .position(|&t| t == (at, index))
            .is_some_and(|k| self.done[k])
    }

    /// Tasks done so far.
    pub fn done_count(&self) -> usize {
        self.done.iter().filter(|&&d| d).count()
    }

    /// The tasks still to do at `at`, by index among its tasks.
    pub fn pending_at(&self, at: LandmarkId) -> Vec<usize> {
        self.tasks
            .iter()
            .zip(&self.done)
            .filter(|((l, _), d)| *l == at && !**d)
            .map(|((_, k), _)| *k)
            .collect()
    }

    fn done_ids(&self) -> Vec<TaskId> {
        (0..self.tasks.len())
            .filter(|&k| self.done[k])
            .map(|k| TaskId(k as u32))
            .collect()
    }

    fn task(&self, id: TaskId) -> Option<(LandmarkId, usize)> {
        self.tasks.get(id.index()).copied()
    }
}

/// The task problem of `world`'s mission over the pair costs of `pairs`, from the progress `book` with the
/// robot at `at`.
///
/// # Errors
/// A [`ProblemError`] when the world and the costs do not make a well-formed problem (a temporary name that
/// clashes with a landmark's, a path table of the wrong size).
pub fn task_problem(
    world: &World,
    pairs: &PairPaths,
    book: &TaskBook,
    at: &RobotAt,
) -> Result<TaskProblem, ProblemError> {
    let n = world.landmarks.len();
    let names: Vec<String> = world.landmarks.iter().map(|l| l.name.clone()).collect();
    let costs = CostMatrix::from_fn(n, |i, j| pairs.cost(i, j))?;
    let start = &world.landmark(world.mission.start).name;
    let mut problem = TaskProblem::new(names, costs, start)?;
    problem.set_goal(world.mission.goal.map(|g| world.landmark(g).name.as_str()))?;
    for &(id, k) in &book.tasks {
        problem.add_task_at(Node(id.0), &world.landmark(id).tasks[k], 0.0)?;
    }
    let position = match at {
        RobotAt::Landmark(id) => Position::Landmark(Node(id.0)),
        RobotAt::Temporary { name, paths, .. } => {
            let to: Vec<Real> = (0..n)
                .map(|i| paths.get(i).and_then(|p| p.as_ref()).map_or(Real::INFINITY, |p| p.cost))
                .collect();
            // Routes only leave the temporary landmark: no move leads back to it.
            let from = vec![Real::INFINITY; n];
            Position::Temporary(TemporaryLandmark {
                name: name.clone(),
                to,
                from,
            })
        }
    };
    problem.set_progress(Progress {
        done: book.done_ids(),
        at: Some(position),
    })?;
    Ok(problem)
}

/// A name for the temporary landmark that no landmark of `world` has: `base`, else `base-2`, `base-3`, ...
pub fn temporary_name(world: &World, base: &str) -> String {
    let taken = |name: &str| world.landmarks.iter().any(|l| l.name == name);
    if !taken(base) {
        return base.to_string();
    }
    (2u64..)
        .map(|k| format!("{base}-{k}"))
        .find(|name| !taken(name))
        .unwrap_or_else(|| base.to_string())
}

/// Why a task plan could not be turned into moves.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExpandError {
    /// The plan moves between two places with no known path.
    #[error("the task plan moves from \"{from}\" to \"{to}\", but no path between them is known")]
    NoPath {
        /// Where the move starts.
        from: String,
        /// Where it ends.
        to: String,
    },
    /// The plan refers to a node or task the mission does not have.
    #[error("the task plan refers to node {node}, which is not a landmark of the world")]
    UnknownNode {
        /// The node.
        node: u32,
    },
}

/// The action-motion sequence of `plan`: one [`Move`] per direct move of its order, with the real path
/// (from `pairs`, or from the robot's temporary paths for the first move), re-scored exactly in `exact`,
/// and the tasks where the plan does them.
///
/// # Errors
/// An [`ExpandError`] when the plan uses a move without a known path.
pub fn expand(
    world: &World,
    plan: &TaskPlan,
    pairs: &PairPaths,
    book: &TaskBook,
    at: &RobotAt,
    exact: &Space,
) -> Result<ActionSequence, ExpandError> {
    let n = world.landmarks.len();
    let landmark = |node: Node| -> Result<LandmarkId, ExpandError> {
        if node.index() < n {
            Ok(LandmarkId(node.0))
        } else {
            Err(ExpandError::UnknownNode { node: node.0 })
        }
    };
    let mut steps = Vec::new();
    let mut visits = plan.visits.iter().peekable();
    let mut push_tasks = |index: usize, steps: &mut Vec<Action>| {
        while let Some(v) = visits.next_if(|v| v.index <= index) {
            for &t in &v.tasks {
                if let Some((lm, k)) = book.task(t) {
                    steps.push(Action::Task(TaskAction {
                        name: world.landmark(lm).tasks[k].clone(),
                        at: lm,
                        index: k,
                    }));
                }
            }
        }
    };
    push_tasks(0, &mut steps);
    for (k, pair) in plan.order.windows(2).enumerate() {
        let to = landmark(pair[1])?;
        let (from, points) = match (pair[0].index() < n, at) {
            (true, _) => {
                let from = landmark(pair[0])?;
                (Place::Landmark(from), pairs.points(from.index(), to.index()))
            }
            (false, RobotAt::Temporary { name, at, paths }) => (
                Place::Temporary {
                    name: name.clone(),
                    at: *at,
                },
                paths.get(to.index()).and_then(|p| p.as_ref()).map(|p| p.points.clone()),
            ),
            (false, RobotAt::Landmark(_)) => return Err(ExpandError::UnknownNode { node: pair[0].0 }),
        };
        let Some(points) = points else {
            return Err(ExpandError::NoPath {
                from: from.name(world).to_string(),
                to: world.landmark(to).name.clone(),
            });
        };
        steps.push(Action::Move(Move::scored(from, to, points, exact)));
        push_tasks(k + 1, &mut steps);
    }
    let mut unreachable: Vec<LandmarkId> = plan
        .unreachable
        .iter()
        .filter(|u| u.index() < n)
        .map(|u| LandmarkId(u.0))
        .collect();
    unreachable.sort_unstable();
    Ok(ActionSequence {
        steps,
        unreachable,
        solver: plan.solver.clone(),
        optimal: plan.optimal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Landmark, Mission, PlannerParams, Robot};
    use tpp_task::{Auto, Budget, TaskPlanner};

    fn world() -> World {
        let lm = |name: &str, x: Real, tasks: &[&str]| Landmark {
            name: name.into(),
            at: point(x, 5.0),
            tasks: tasks.iter().map(|t| t.to_string()).collect(),
        };
        World {
            name: "line".into(),
            bounds: Bounds::new(point(0.0, 0.0), point(40.0, 10.0)),
            robot: Robot::default(),
            cost: CostParams::default(),
            planner: PlannerParams::default(),
            obstacles: vec![],
            landmarks: vec![
                lm("base", 5.0, &["charge"]),
                lm("a", 15.0, &["pick"]),
                lm("b", 25.0, &["drop", "scan"]),
            ],
            mission: Mission {
                start: LandmarkId(0),
                goal: Some(LandmarkId(0)),
                start_heading: None,
            },
        }
    }

    fn straight(world: &World, space: &Space, i: usize, j: usize) -> Option<PlannedPath> {
        PlannedPath::score(vec![world.landmarks[i].at, world.landmarks[j].at], space)
    }

    #[test]
    fn pair_paths_orient_and_cost() {
        let w = world();
        let space = Space::from_world(&w, tpp_geom::ObstacleSet::Known);
        let mut pairs = PairPaths::new(3);
        pairs.set(2, 0, straight(&w, &space, 2, 0));
        assert_eq!(pairs.points(0, 2).unwrap()[0], w.landmarks[0].at);
        assert_eq!(pairs.points(2, 0).unwrap()[0], w.landmarks[2].at);
        assert!(pairs.cost(0, 2).is_finite());
        assert_eq!(pairs.cost(0, 1), Real::INFINITY);
        assert_eq!(pairs.cost(1, 1), 0.0);
    }

    #[test]
    fn plans_expand_into_moves_and_tasks_in_order() {
        let w = world();
        let space = Space::from_world(&w, tpp_geom::ObstacleSet::Known);
        let mut pairs = PairPaths::new(3);
        pairs.set(0, 1, straight(&w, &space, 0, 1));
        pairs.set(1, 2, straight(&w, &space, 1, 2));
        let book = TaskBook::new(&w);
        let at = RobotAt::Landmark(LandmarkId(0));
        let problem = task_problem(&w, &pairs, &book, &at).unwrap();
        let plan = Auto::default().solve(&problem, &Budget::unlimited()).unwrap();
        let seq = expand(&w, &plan, &pairs, &book, &at, &space).unwrap();
        let names: Vec<String> = seq
            .steps
            .iter()
            .map(|s| match s {
                Action::Move(m) => format!("{}>{}", m.from.name(&w), w.landmark(m.to).name),
                Action::Task(t) => t.name.clone(),
            })
            .collect();
        assert_eq!(
            names,
            ["charge", "base>a", "pick", "a>b", "drop", "scan", "b>a", "a>base"]
        );
        for m in seq.moves() {
            assert_eq!(m.path[0], m.from.point(&w));
            assert_eq!(*m.path.last().unwrap(), w.landmark(m.to).at);
            assert_eq!(m.cost, space.score_path(&m.path).cost);
        }
        assert!(seq.is_feasible());
    }

    #[test]
    fn progress_and_temporary_landmark() {
        let w = world();
        let space = Space::from_world(&w, tpp_geom::ObstacleSet::Known);
        let mut pairs = PairPaths::new(3);
        pairs.set(0, 1, straight(&w, &space, 0, 1));
        pairs.set(1, 2, straight(&w, &space, 1, 2));
        let mut book = TaskBook::new(&w);
        book.mark_done(LandmarkId(0), 0);
        book.mark_done(LandmarkId(1), 0);
        assert_eq!(book.done_count(), 2);
        let q = point(20.0, 5.0);
        let paths = (0..3)
            .map(|i| PlannedPath::score(vec![q, w.landmarks[i].at], &space))
            .collect();
        let at = RobotAt::Temporary {
            name: temporary_name(&w, "robot"),
            at: q,
            paths,
        };
        let problem = task_problem(&w, &pairs, &book, &at).unwrap();
        let plan = Auto::default().solve(&problem, &Budget::unlimited()).unwrap();
        let seq = expand(&w, &plan, &pairs, &book, &at, &space).unwrap();
        let first = seq.moves().next().unwrap();
        assert_eq!(
            first.from,
            Place::Temporary {
                name: "robot".into(),
                at: q
            }
        );
        assert_eq!(first.to, LandmarkId(2));
        let tasks: Vec<&str> = seq
            .steps
            .iter()
            .filter_map(|s| match s {
                Action::Task(t) => Some(t.name.as_str()),
                Action::Move(_) => None,
            })
            .collect();
        assert_eq!(tasks, ["drop", "scan"]);
        assert_eq!(w.landmark(seq.moves().last().unwrap().to).name, "base");
    }

    #[test]
    fn temporary_names_avoid_landmarks() {
        let mut w = world();
        assert_eq!(temporary_name(&w, "robot"), "robot");
        assert_eq!(temporary_name(&w, "base"), "base-2");
        w.landmarks[1].name = "base-2".into();
        assert_eq!(temporary_name(&w, "base"), "base-3");
    }
}
