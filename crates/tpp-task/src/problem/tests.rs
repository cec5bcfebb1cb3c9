use super::*;

fn names(k: usize) -> Vec<String> {
    (0..k).map(|i| format!("l{i}")).collect()
}

fn square(k: usize) -> CostMatrix {
    CostMatrix::from_fn(k, |i, j| (i + j) as f64).unwrap()
}

#[test]
fn validates_names() {
    assert_eq!(TaskProblem::new(vec![], square(0), "a"), Err(ProblemError::NoLandmarks));
    assert_eq!(
        TaskProblem::new(names(2), square(3), "l0"),
        Err(ProblemError::NotSquare { rows: 3, landmarks: 2 })
    );
    let dup = TaskProblem::new(vec!["a".into(), "a".into()], square(2), "a");
    assert_eq!(dup, Err(ProblemError::DuplicateLandmark { name: "a".into() }));
    let unknown = TaskProblem::new(names(2), square(2), "x").unwrap_err();
    assert_eq!(
        unknown.to_string(),
        "start names landmark \"x\", which is not in landmarks"
    );
    let mut p = TaskProblem::new(names(3), square(3), "l0").unwrap();
    assert!(p.set_goal(Some("nope")).is_err());
    p.set_goal(Some("l2")).unwrap();
    assert_eq!(p.goal(), Some(Node(2)));
    assert!(matches!(
        p.add_task("zz", "pick", 0.0),
        Err(ProblemError::UnknownLandmark { .. })
    ));
    assert_eq!(p.add_task("l1", "pick", 1.0), Ok(TaskId(0)));
    assert!(matches!(
        p.add_task("l1", "pick", 0.0),
        Err(ProblemError::DuplicateTask { .. })
    ));
    assert!(matches!(
        p.add_task("l1", "drop", -1.0),
        Err(ProblemError::BadTaskCost { .. })
    ));
    assert!(matches!(
        p.add_task("l1", "drop", f64::NAN),
        Err(ProblemError::BadTaskCost { .. })
    ));
    assert_eq!(p.add_task("l1", "drop", 0.0), Ok(TaskId(1)));
    assert_eq!(p.pending_at(Node(1)), vec![TaskId(0), TaskId(1)]);
}

#[test]
fn progress_and_temporary_landmark() {
    let mut p = TaskProblem::new(names(3), square(3), "l0").unwrap();
    let pick = p.add_task("l1", "pick", 0.0).unwrap();
    p.add_task("l2", "drop", 0.0).unwrap();
    let temp = TemporaryLandmark {
        name: "robot".into(),
        to: vec![1.0, 2.0, 3.0],
        from: vec![4.0, 5.0, 6.0],
    };
    p.set_progress(Progress {
        done: vec![pick, pick],
        at: Some(Position::Temporary(temp.clone())),
    })
    .unwrap();
    assert_eq!(p.origin(), Node(3));
    assert_eq!(p.node_count(), 4);
    assert_eq!(p.node("robot"), Some(Node(3)));
    assert_eq!(p.name(Node(3)), "robot");
    assert_eq!(p.cost(Node(3), Node(1)), 2.0);
    assert_eq!(p.cost(Node(2), Node(3)), 6.0);
    assert_eq!(p.pending_landmarks(), vec![Node(2)]);
    assert_eq!(p.progress().done, vec![pick]);

    let clash = TemporaryLandmark {
        name: "l1".into(),
        ..temp.clone()
    };
    let err = p.set_progress(Progress {
        done: vec![],
        at: Some(Position::Temporary(clash)),
    });
    assert!(matches!(err, Err(ProblemError::DuplicateLandmark { .. })));
    let short = TemporaryLandmark {
        to: vec![1.0],
        ..temp.clone()
    };
    let err = p.set_progress(Progress {
        done: vec![],
        at: Some(Position::Temporary(short)),
    });
    assert!(matches!(err, Err(ProblemError::TemporaryLength { field: "to", .. })));
    let nan = TemporaryLandmark {
        from: vec![1.0, f64::NAN, 0.0],
        ..temp
    };
    let err = p.set_progress(Progress {
        done: vec![],
        at: Some(Position::Temporary(nan)),
    });
    assert!(matches!(
        err,
        Err(ProblemError::TemporaryCost {
            field: "from",
            index: 1,
            ..
        })
    ));
    let err = p.set_progress(Progress {
        done: vec![TaskId(9)],
        at: None,
    });
    assert_eq!(err, Err(ProblemError::UnknownTask { index: 9, len: 2 }));
    let err = p.set_progress(Progress {
        done: vec![],
        at: Some(Position::Landmark(Node(7))),
    });
    assert!(matches!(err, Err(ProblemError::NodeOutOfRange { .. })));
    // A rejected progress leaves the previous one in place.
    assert_eq!(p.origin(), Node(3));
}
