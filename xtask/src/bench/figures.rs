//! The paper's figures: Fig. 3 (planning time and plan cost by size and planner), Fig. 4 (total plan cost
//! against time for the anytime planner, marking where the task order changed) and Fig. 5 (a dynamic run).

use std::time::Instant;

use anyhow::{anyhow, Result};
use tpp_geom::World;
use tpp_supervisor::anytime::AnytimeMonitor;
use tpp_supervisor::base::{self, BaseConfig, PlanBudget};
use tpp_supervisor::mission::{expand, task_problem, RobotAt, TaskBook};
use tpp_supervisor::sim::trace::EventKind;
use tpp_supervisor::sim::{simulate, SimConfig};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

use super::plots::{grouped_bars, step_line, Bar};
use super::report::{median_iqr, Trial};
use super::run::PLANNERS;

/// Fig. 3 (a) and (b): medians with IQR by size (kinds pooled, as the paper plots them) and planner.
pub fn fig3(trials: &[Trial]) -> (String, String) {
    let mut sizes: Vec<u32> = trials.iter().map(|t| t.size).collect();
    sizes.sort_unstable();
    sizes.dedup();
    let labels: Vec<String> = sizes.iter().map(|s| format!("{s} x {s}")).collect();
    let series = |value: &dyn Fn(&Trial) -> Option<f64>| -> Vec<(String, Vec<Bar>)> {
        PLANNERS
            .iter()
            .map(|p| {
                let bars = sizes
                    .iter()
                    .map(|s| {
                        let v: Vec<f64> = trials
                            .iter()
                            .filter(|t| t.size == *s && t.planner == *p)
                            .filter_map(value)
                            .collect();
                        median_iqr(&v)
                    })
                    .collect();
                ((*p).to_owned(), bars)
            })
            .collect()
    };
    let time = grouped_bars(
        "Fig. 3 (a): planning time",
        "planning time, s (log)",
        &labels,
        &series(&|t: &Trial| Some(t.planning_time_s)),
        true,
    );
    let cost = grouped_bars(
        "Fig. 3 (b): plan cost (valid plans, eq. 1)",
        "plan cost",
        &labels,
        &series(&|t: &Trial| t.cost),
        false,
    );
    (time, cost)
}

/// One sample of the anytime run.
#[derive(Clone, Debug, PartialEq)]
pub struct AnytimeSample {
    /// Wall-clock seconds since planning started.
    pub t: f64,
    /// Multi-tree iterations so far.
    pub iterations: u64,
    /// Exact total cost of the current plan.
    pub cost: f64,
    /// True when a task re-plan at this sample changed the order of visits.
    pub order_changed: bool,
}

/// Fig. 4: the base planner until its first plan, then the trees keep growing in `steps` chunks of `chunk`
/// iterations; every chunk the current plan's cost is re-read with the improved paths, and eq. (2) with
/// `eta_a` decides whether the task planner runs again.
pub fn anytime_run(
    world: &World,
    seed: u64,
    budget: u64,
    chunk: u64,
    steps: usize,
    eta_a: f64,
) -> Result<Vec<AnytimeSample>> {
    anytime_run_gated(world, seed, budget, chunk, steps, eta_a, true)
}

/// [`anytime_run`] with the anytime loop's search-cost gate on or off (`ALGORITHMS.md` section 7), to measure
/// what the gate changes.
pub fn anytime_run_gated(
    world: &World,
    seed: u64,
    budget: u64,
    chunk: u64,
    steps: usize,
    eta_a: f64,
    search_gate: bool,
) -> Result<Vec<AnytimeSample>> {
    let t0 = Instant::now();
    let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
    let mut plan = base::plan(
        world,
        &BaseConfig {
            budget: PlanBudget::Iterations(budget),
            seed,
        },
        &solver,
    )?;
    let at = RobotAt::Landmark(world.mission.start);
    let book = TaskBook::new(world);
    let mut order = plan.task_plan.order.clone();
    let mut samples = vec![AnytimeSample {
        t: t0.elapsed().as_secs_f64(),
        iterations: plan.meta.iterations,
        cost: plan.sequence.total_cost(),
        order_changed: false,
    }];
    let mut monitor = AnytimeMonitor::new(&plan.pairs, &mut plan.layer, eta_a);
    monitor.set_search_gate(search_gate);
    let mut iterations = plan.meta.iterations;
    for _ in 0..steps {
        plan.layer.grow(chunk);
        iterations += chunk;
        let triggers = monitor.look(&mut plan.layer, &mut plan.pairs);
        let mut changed = false;
        if !triggers.is_empty() {
            let problem = task_problem(world, &plan.pairs, &book, &at)?;
            let solved = solver.solve(&problem, Some(&order))?;
            changed = solved.plan.order != order;
            order = solved.plan.order.clone();
            plan.task_plan = solved.plan;
            monitor.reset(&plan.pairs, &mut plan.layer);
        }
        // The current order's cost with the best paths known now (small path improvements show here even
        // when eq. 2 does not call the task planner).
        let sequence = expand(world, &plan.task_plan, &plan.pairs, &book, &at, &plan.layer.space)?;
        samples.push(AnytimeSample {
            t: t0.elapsed().as_secs_f64(),
            iterations,
            cost: sequence.total_cost(),
            order_changed: changed,
        });
    }
    Ok(samples)
}

/// Fig. 4 as SVG.
pub fn fig4(samples: &[AnytimeSample]) -> String {
    let points: Vec<(f64, f64)> = samples.iter().map(|s| (s.t, s.cost)).collect();
    let marks: Vec<f64> = samples.iter().filter(|s| s.order_changed).map(|s| s.t).collect();
    step_line(
        "Fig. 4: anytime planning (eta_a = 0.03)",
        "planning time, s",
        "total plan cost",
        &points,
        &marks,
    )
}

/// Fig. 5: a full DA-TPP simulation of `world` (eta_d and the laser as the world file sets them), drawn as
/// the supervisor's run SVG. Returns the SVG and a one-line summary.
pub fn fig5(world: &World, seed: u64, budget: u64) -> Result<(String, String)> {
    let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
    let config = SimConfig::new(BaseConfig {
        budget: PlanBudget::Iterations(budget),
        seed,
    });
    let out = simulate(world, &config, &solver).map_err(|e| anyhow!("{e}"))?;
    let svg = tpp_supervisor::cli::simulate::run_svg(world, &out);
    let t = &out.trace;
    let count = |k: EventKind| t.events_of(k).count();
    let summary = format!(
        "completed {}, collisions {}, executed cost {:.1}, {} obstacles detected, {} local corrections, {} global re-plans, {} task re-plans",
        t.completed,
        t.collisions,
        t.executed_cost,
        count(EventKind::ObstacleDetected),
        count(EventKind::LocalCorrection),
        count(EventKind::GlobalReplan),
        count(EventKind::TaskReplan),
    );
    Ok((svg, summary))
}
