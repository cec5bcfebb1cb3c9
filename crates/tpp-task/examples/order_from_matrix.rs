//! A task order from a cost matrix alone, no geometry: four landmarks, tasks at two of them, a move that
//! does not exist (`inf`), and a direct move dearer than going through a third landmark. The default solver
//! ([`Auto`]: exact Held-Karp when it fits) finds the cheapest order, and the plan lists direct moves only.
//!
//! Run it with `cargo run -p tpp-task --example order_from_matrix`.

use tpp_task::{Auto, Budget, CostMatrix, TaskPlanner, TaskProblem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let inf = f64::INFINITY;
    let costs = CostMatrix::from_rows(vec![
        vec![0.0, 3.0, inf, 4.0],
        vec![3.0, 0.0, 2.0, 5.0],
        vec![inf, 2.0, 0.0, 1.0],
        vec![4.0, 5.0, 1.0, 0.0],
    ])?;
    let names = ["base", "a", "b", "c"].map(String::from).to_vec();
    let mut problem = TaskProblem::new(names, costs, "base")?;
    problem.set_goal(Some("base"))?;
    problem.add_task("a", "pick", 0.0)?;
    problem.add_task("c", "drop", 0.0)?;
    let plan = Auto::default().solve(&problem, &Budget::unlimited())?;
    plan.check(&problem)?;
    let names = ["base", "a", "b", "c"];
    let order: Vec<&str> = plan.order.iter().map(|n| names[n.0 as usize]).collect();
    // a -> c is cheaper through b (2 + 1) than direct (5), so b is on the way.
    println!(
        "order {}: move cost {}, proven optimal: {}",
        order.join(" -> "),
        plan.move_cost,
        plan.optimal
    );
    Ok(())
}
