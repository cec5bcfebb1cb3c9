//! Parsers for the plans LPG-td, ENHSP and Metric-FF print (formats and traps: `INTEROP.md` section 2).
//!
//! Every parser returns plain [`RawAction`]s (lower-cased name and arguments) or says the planner reported
//! no plan; mapping names back and checking the plan is [`crate::pddl::decode()`]'s job. Exit statuses are not
//! trusted: the outcome is read from the text.

use thiserror::Error;

/// One ground action of a plan, lower-cased.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawAction {
    /// The action's name (`move`).
    pub name: String,
    /// Its arguments (`["l-base", "l-a"]`).
    pub args: Vec<String>,
}

impl RawAction {
    fn from_tokens<'a>(mut tokens: impl Iterator<Item = &'a str>) -> Option<Self> {
        let name = tokens.next()?.to_ascii_lowercase();
        Some(Self {
            name,
            args: tokens.map(str::to_ascii_lowercase).collect(),
        })
    }
}

/// What a planner's output says.
#[derive(Debug, Clone, PartialEq)]
pub enum PlannerOutput {
    /// A plan (possibly empty, when the goal already holds).
    Plan(Vec<RawAction>),
    /// The planner says no plan exists.
    Unsolvable,
}

/// Output that fits no known format.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{what}: {reason}")]
pub struct ParseError {
    /// What was being read (`LPG-td plan file`, `ENHSP output`).
    pub what: &'static str,
    /// What is wrong, with the line when there is one.
    pub reason: String,
}

fn err(what: &'static str, reason: impl Into<String>) -> ParseError {
    ParseError {
        what,
        reason: reason.into(),
    }
}

/// Parses `(name arg ...)` from the start of `text`, returning the action and the rest of the text.
fn parenthesised(text: &str) -> Option<(RawAction, &str)> {
    let inner = text.trim_start().strip_prefix('(')?;
    let close = inner.find(')')?;
    if inner[..close].contains('(') {
        return None;
    }
    let action = RawAction::from_tokens(inner[..close].split_whitespace())?;
    Some((action, &inner[close + 1..]))
}

/// Splits `"<number>: rest"`, returning the number and the rest.
fn timed(line: &str) -> Option<(f64, &str)> {
    let (time, rest) = line.trim_start().split_once(':')?;
    let t: f64 = time.trim_end().parse().ok()?;
    t.is_finite().then_some((t, rest))
}

/// An LPG-td plan file (`F.SOL` of `-quality`/`-speed`, `F_k.SOL` of `-n`): `;` comment lines, then lines
/// `t:   (ACTION ARGS) [duration]`, sorted by start time (parallel actions share one). A file with the header
/// and no action is an empty plan; LPG-td writes `no solution` into it when it proves the problem unsolvable.
///
/// # Errors
/// [`ParseError`] for a line that is neither comment, action nor `no solution`.
///
/// # Example
/// ```
/// use tpp_task::pddl::parse::{parse_lpg_plan, PlannerOutput};
/// let text = "; Version LPG-td-1.4\n; MetricValue 6.00\n\n0:   (MOVE L-BASE L-A) [1]\n1:   (DO-TASKS L-A) [1]\n";
/// let PlannerOutput::Plan(plan) = parse_lpg_plan(text).unwrap() else { panic!() };
/// assert_eq!(plan[0].name, "move");
/// assert_eq!(plan[0].args, vec!["l-base", "l-a"]);
/// ```
pub fn parse_lpg_plan(text: &str) -> Result<PlannerOutput, ParseError> {
    const WHAT: &str = "LPG-td plan file";
    let mut steps: Vec<(f64, RawAction)> = Vec::new();
    for (no, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with(';') {
            continue;
        }
        if trimmed.eq_ignore_ascii_case("no solution") {
            return Ok(PlannerOutput::Unsolvable);
        }
        let parsed = timed(trimmed).and_then(|(t, rest)| {
            let (action, after) = parenthesised(rest)?;
            let after = after.trim();
            let after = match after.strip_prefix('[') {
                Some(a) => a.split_once(']').map(|(_, r)| r.trim())?,
                None => after,
            };
            (after.is_empty() || after.starts_with(';')).then_some((t, action))
        });
        steps.push(parsed.ok_or_else(|| err(WHAT, format!("line {} is not an action: {trimmed:?}", no + 1)))?);
    }
    steps.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(PlannerOutput::Plan(steps.into_iter().map(|(_, a)| a).collect()))
}

/// True when LPG-td's standard output says the problem is unsolvable.
pub fn lpg_says_unsolvable(stdout: &str) -> bool {
    stdout.contains("The problem is unsolvable")
}

/// ENHSP's standard output. The plan sits between `Found Plan:` and `Plan-Length:` as `t: (action args)`
/// lines; an anytime run prints several blocks, and the last one is the best. `Problem unsolvable` with no
/// block means no plan exists (after an anytime run it only means no cheaper plan was found).
///
/// # Errors
/// [`ParseError`] when there is neither a plan block nor the unsolvable marker, or a block line is malformed.
pub fn parse_enhsp_stdout(stdout: &str) -> Result<PlannerOutput, ParseError> {
    const WHAT: &str = "ENHSP output";
    let mut last: Option<Vec<RawAction>> = None;
    let mut current: Option<Vec<RawAction>> = None;
    for (no, line) in stdout.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.starts_with("Found Plan:") {
            current = Some(Vec::new());
        } else if let Some(block) = current.as_mut() {
            if trimmed.starts_with("Plan-Length:") {
                last = current.take();
            } else if trimmed.is_empty() || trimmed.contains("-----waiting----") {
                continue;
            } else {
                let action = timed(trimmed).and_then(|(_, rest)| {
                    let (a, after) = parenthesised(rest)?;
                    after.trim().is_empty().then_some(a)
                });
                block
                    .push(action.ok_or_else(|| err(WHAT, format!("line {} is not a plan step: {trimmed:?}", no + 1)))?);
            }
        }
    }
    if current.is_some() {
        return Err(err(WHAT, "a plan block has no closing Plan-Length line"));
    }
    match last {
        Some(plan) => Ok(PlannerOutput::Plan(plan)),
        None if stdout.contains("Problem unsolvable") => Ok(PlannerOutput::Unsolvable),
        None => Err(err(WHAT, "no \"Found Plan:\" block and no \"Problem unsolvable\" line")),
    }
}

/// A bare plan file (ENHSP's `-sp FILE`): one `(action args)` per line.
///
/// # Errors
/// [`ParseError`] for a line that is not an action.
pub fn parse_bare_plan(text: &str) -> Result<Vec<RawAction>, ParseError> {
    const WHAT: &str = "plan file";
    let mut plan = Vec::new();
    for (no, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with(';') {
            continue;
        }
        let action = parenthesised(trimmed).and_then(|(a, rest)| rest.trim().is_empty().then_some(a));
        plan.push(action.ok_or_else(|| err(WHAT, format!("line {} is not an action: {trimmed:?}", no + 1)))?);
    }
    Ok(plan)
}

/// Metric-FF's standard output (2.1 and 1.0). After `found legal plan as follows`, steps print as
/// `step    0: MOVE L0 L1` then `        1: DO-TASK L1` (1.0 puts a blank line first); the plan ends at the first
/// line that is not a step (`plan cost:` must never be read as an action). `goal can be simplified to TRUE`
/// is the empty plan; `goal can be simplified to FALSE` and the `search space empty` / `problem proven
/// unsolvable` lines mean no plan exists.
///
/// # Errors
/// [`ParseError`] when none of these markers is present.
pub fn parse_metric_ff_stdout(stdout: &str) -> Result<PlannerOutput, ParseError> {
    const WHAT: &str = "Metric-FF output";
    if let Some(at) = stdout.find("found legal plan as follows") {
        let mut plan = Vec::new();
        let body = &stdout[at..];
        for line in body.lines().skip(1) {
            let trimmed = line.trim();
            if trimmed.is_empty() {
                if plan.is_empty() {
                    continue;
                }
                break;
            }
            let step = trimmed.strip_prefix("step").unwrap_or(trimmed).trim_start();
            let Some((index, rest)) = step.split_once(':') else {
                break;
            };
            if index.is_empty() || !index.bytes().all(|b| b.is_ascii_digit()) {
                break;
            }
            let action = RawAction::from_tokens(rest.split_whitespace())
                .ok_or_else(|| err(WHAT, format!("step {index} names no action")))?;
            plan.push(action);
        }
        return Ok(PlannerOutput::Plan(plan));
    }
    if stdout.contains("goal can be simplified to TRUE") {
        return Ok(PlannerOutput::Plan(Vec::new()));
    }
    let unsolvable = [
        "goal can be simplified to FALSE",
        "problem proven unsolvable",
        "search space empty",
    ];
    if unsolvable.iter().any(|m| stdout.contains(m)) {
        return Ok(PlannerOutput::Unsolvable);
    }
    Err(err(WHAT, "no \"found legal plan\" line and no unsolvable marker"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lpg_lines() {
        let text =
            "; c\n0.0003: (move l0 l3) [D:1.0000; C:36.9490]\n4: (DO-TASK T-C L-C) [1]\n4: (DO-TASK T-D L-C) [1]\n";
        let PlannerOutput::Plan(p) = parse_lpg_plan(text).unwrap() else {
            panic!()
        };
        assert_eq!(p.len(), 3);
        assert_eq!(p[1].args, vec!["t-c", "l-c"]);
        assert!(parse_lpg_plan("0: MOVE A B\n").is_err());
        assert!(parse_lpg_plan("x: (MOVE A B) [1]\n").is_err());
        assert_eq!(parse_lpg_plan("; header only\n").unwrap(), PlannerOutput::Plan(vec![]));
    }

    #[test]
    fn enhsp_blocks() {
        let out = "Found Plan:\n0.0: (move a b)\n1.0: -----waiting---- [2.0]\n\nPlan-Length:1\nFound Plan:\n0.0: (move a c)\nPlan-Length:1\nProblem unsolvable\n";
        let PlannerOutput::Plan(p) = parse_enhsp_stdout(out).unwrap() else {
            panic!()
        };
        assert_eq!(
            p,
            vec![RawAction {
                name: "move".into(),
                args: vec!["a".into(), "c".into()]
            }]
        );
        assert_eq!(
            parse_enhsp_stdout("Problem unsolvable\n").unwrap(),
            PlannerOutput::Unsolvable
        );
        assert!(parse_enhsp_stdout("Found Plan:\n0.0: (move a b)\n").is_err());
        assert!(parse_enhsp_stdout("hello\n").is_err());
        assert!(parse_enhsp_stdout("Found Plan:\nmove a b\nPlan-Length:1\n").is_err());
    }

    #[test]
    fn metric_ff_stops_at_the_first_non_step() {
        let out = "ff: found legal plan as follows\nstep    0: MOVE L0 L1\n       10: DO-TASK L1\nplan cost: 4.0\n";
        let PlannerOutput::Plan(p) = parse_metric_ff_stdout(out).unwrap() else {
            panic!()
        };
        assert_eq!(p.len(), 2);
        assert_eq!(p[1].name, "do-task");
        assert_eq!(
            parse_metric_ff_stdout("ff: goal can be simplified to TRUE. The empty plan solves it\n").unwrap(),
            PlannerOutput::Plan(vec![])
        );
        assert!(parse_metric_ff_stdout("garbage").is_err());
    }

    #[test]
    fn bare_plans() {
        assert_eq!(parse_bare_plan("(move a b)\n\n(do-tasks b)\n").unwrap().len(), 2);
        assert!(parse_bare_plan("(move a b) x\n").is_err());
    }
}
