//! The mission model: graphs with events as transitions, the set view, diffs.

use perform::mission::{END, START, diff};
use perform::{Mission, MissionNode, PerformError, Task, TaskKind, Transition};

/// Case Study V's tasks and events (section 8.3): surveys in order, any survey may end early
/// on a battery warning and send the vehicle home.
fn case_study_5() -> Mission {
    let tasks = vec![
        Task::new("transit-to-region-1", TaskKind::Transit),
        Task::new("survey-region-1", TaskKind::Survey),
        Task::new("transit-to-region-2", TaskKind::Transit),
        Task::new("survey-region-2", TaskKind::Survey),
        Task::new("transit-to-region-3", TaskKind::Transit),
        Task::new("survey-region-3", TaskKind::Survey),
        Task::new("transit-to-recovery-point", TaskKind::Transit),
    ];
    let mut tr = vec![
        Transition::new(START, "launch", "transit-to-region-1"),
        Transition::new(
            "transit-to-region-1",
            "arrive-survey-region-1",
            "survey-region-1",
        ),
        Transition::new("survey-region-1", "finish-survey", "transit-to-region-2"),
        Transition::new(
            "transit-to-region-2",
            "arrive-survey-region-2",
            "survey-region-2",
        ),
        Transition::new("survey-region-2", "finish-survey", "transit-to-region-3"),
        Transition::new(
            "transit-to-region-3",
            "arrive-survey-region-3",
            "survey-region-3",
        ),
        Transition::new(
            "survey-region-3",
            "finish-survey",
            "transit-to-recovery-point",
        ),
        Transition::new("transit-to-recovery-point", "arrive-recovery-point", END),
    ];
    for s in ["survey-region-1", "survey-region-2", "survey-region-3"] {
        tr.push(Transition::new(
            s,
            "detect-battery-charge-warning",
            "transit-to-recovery-point",
        ));
    }
    Mission::new("case-study-5", tasks, tr).unwrap()
}

#[test]
fn events_are_the_edges_between_tasks() {
    let m = case_study_5();
    assert_eq!(m.first_task(), Some(0));
    assert_eq!(m.tasks().len(), 7);
    assert_eq!(m.graph().node_count(), 9); // 7 tasks + start + end
    assert_eq!(m.graph().edge_count(), 11);
    assert_eq!(
        m.next(MissionNode::Task(3), "detect-battery-charge-warning"),
        Some(MissionNode::Task(6))
    );
    assert_eq!(
        m.next(MissionNode::Task(3), "finish-survey"),
        Some(MissionNode::Task(4))
    );
    assert_eq!(m.next(MissionNode::Task(3), "launch"), None);
    assert_eq!(
        m.next(MissionNode::Task(6), "arrive-recovery-point"),
        Some(MissionNode::End)
    );
    assert!(!m.is_cyclic());
    assert!(m.events().contains("detect-battery-charge-warning"));
    assert_eq!(m.events().len(), 7);
}

#[test]
fn paths_enumerate_the_task_and_event_flows() {
    // Full success, or a battery warning during survey 1, 2 or 3: four flows (figure 4.8).
    let m = case_study_5();
    let paths = m.paths(100);
    assert_eq!(paths.len(), 4);
    let shortest = paths.iter().min_by_key(|(_, t)| t.len()).unwrap();
    assert_eq!(shortest.1, vec![0, 1, 6]);
    assert_eq!(
        shortest.0,
        vec![
            "launch",
            "arrive-survey-region-1",
            "detect-battery-charge-warning",
            "arrive-recovery-point"
        ]
    );
    let longest = paths.iter().max_by_key(|(_, t)| t.len()).unwrap();
    assert_eq!(longest.1, (0..7).collect::<Vec<_>>());
    assert_eq!(m.paths(2).len(), 2);
}

#[test]
fn no_transitions_means_the_tasks_in_order() {
    let m = Mission::new(
        "m",
        vec![
            Task::new("a", TaskKind::Transit),
            Task::new("b", TaskKind::Survey),
        ],
        vec![],
    )
    .unwrap();
    assert_eq!(m.transitions().len(), 3);
    assert_eq!(
        m.paths(10),
        vec![(
            vec![
                "launch".to_string(),
                "task-complete".into(),
                "task-complete".into()
            ],
            vec![0, 1]
        )]
    );
}

#[test]
fn case_study_4_return_transit_is_redundant() {
    let avoid = ["avoid-known-obstacle", "avoid-new-obstacle"];
    let m = Mission::new(
        "case-study-4",
        vec![
            Task::new("transit-1", TaskKind::Transit).with_behaviours(avoid),
            Task::new("survey", TaskKind::Survey),
            Task::new("transit-2", TaskKind::Transit).with_behaviours(avoid),
        ],
        vec![],
    )
    .unwrap();
    assert_eq!(m.redundant_tasks(), vec![vec!["transit-1", "transit-2"]]);
    assert_eq!(m.task_set().len(), 2);

    // Against Case Study I (one transit with the same behaviours): both transits of IV are
    // already tested by I; only the survey is new.
    let c1 = Mission::new(
        "case-study-1",
        vec![Task::new("transit", TaskKind::Transit).with_behaviours(avoid)],
        vec![],
    )
    .unwrap();
    let d = diff(&c1, &m);
    assert_eq!(
        d.shared_kinds.iter().collect::<Vec<_>>(),
        vec![&TaskKind::Transit]
    );
    assert!(d.kinds_only_in_a.is_empty());
    assert_eq!(
        d.kinds_only_in_b.iter().collect::<Vec<_>>(),
        vec![&TaskKind::Survey]
    );
    assert_eq!(d.redundant_in_b, vec!["transit-1", "transit-2"]);
    assert_eq!(d.shared_behaviours.len(), 2);
}

#[test]
fn behaviours_and_platform_distinguish_signatures() {
    let a = Mission::new(
        "a",
        vec![Task::new("t", TaskKind::Transit).on_platform("asv")],
        vec![],
    )
    .unwrap();
    let b = Mission::new(
        "b",
        vec![
            Task::new("t", TaskKind::Transit).on_platform("auv"),
            Task::new("u", TaskKind::Transit)
                .on_platform("asv")
                .with_behaviours(["avoid-new-obstacle"]),
        ],
        vec![],
    )
    .unwrap();
    let d = diff(&a, &b);
    assert_eq!(d.shared_kinds.len(), 1);
    assert!(d.shared_tasks.is_empty());
    assert_eq!(d.tasks_only_in_b.len(), 2);
    assert!(d.redundant_in_b.is_empty());
    assert_eq!(a.tasks()[0].signature().to_string(), "asv:transit");
}

#[test]
fn malformed_missions_give_specific_errors() {
    let t = |n: &str| Task::new(n, TaskKind::Transit);
    assert!(matches!(
        Mission::new("m", vec![], vec![]),
        Err(PerformError::InvalidMission { .. })
    ));
    assert!(matches!(
        Mission::new("m", vec![t("a"), t("a")], vec![]),
        Err(PerformError::DuplicateName { what: "task", .. })
    ));
    assert!(matches!(
        Mission::new("m", vec![t("end")], vec![]),
        Err(PerformError::InvalidMission { .. })
    ));
    let e = Mission::new(
        "m",
        vec![t("a"), t("b")],
        vec![
            Transition::new(START, "launch", "a"),
            Transition::new("a", "done", "c"),
        ],
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, PerformError::UnknownName { .. }));
    assert!(
        msg.contains("\"c\"") && msg.contains("known: a, b, start, end"),
        "{msg}"
    );
    let e = Mission::new(
        "m",
        vec![t("a"), t("b")],
        vec![
            Transition::new(START, "launch", "a"),
            Transition::new("a", "done", END),
        ],
    )
    .unwrap_err();
    assert!(e.to_string().contains("\"b\" cannot be reached"), "{e}");
    let e = Mission::new(
        "m",
        vec![t("a"), t("b")],
        vec![
            Transition::new(START, "launch", "a"),
            Transition::new("a", "done", "b"),
            Transition::new("a", "done", END),
        ],
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("two transitions on event \"done\""),
        "{e}"
    );
}

#[test]
fn retry_loops_are_allowed_and_paths_terminate() {
    let t = |n: &str| Task::new(n, TaskKind::Dock);
    let m = Mission::new(
        "m",
        vec![t("approach"), t("dock")],
        vec![
            Transition::new(START, "launch", "approach"),
            Transition::new("approach", "in-range", "dock"),
            Transition::new("dock", "missed", "approach"),
            Transition::new("dock", "docked", END),
        ],
    )
    .unwrap();
    assert!(m.is_cyclic());
    assert_eq!(m.paths(10).len(), 1);
}

#[test]
fn task_kinds_round_trip_through_serde() {
    let t: Task =
        toml::from_str("name = \"x\"\nkind = \"station-keep\"\nbehaviours = [\"hold\"]").unwrap();
    assert_eq!(t.kind, TaskKind::StationKeep);
    let c: Task = toml::from_str("name = \"x\"\nkind = \"payload-off\"").unwrap();
    assert_eq!(c.kind, TaskKind::Custom("payload-off".into()));
    assert!(toml::from_str::<Task>("name = \"x\"\nkind = \"transit\"\nspeed = 1").is_err());
}
