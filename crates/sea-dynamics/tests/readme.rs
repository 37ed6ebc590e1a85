//! The example of README.md, compiled and run; the test also fails when the README's code block
//! and this function's body drift apart (compared line by line, indentation ignored).

#[test]
fn readme_example() {
    // --- README example start
    use nalgebra::Vector2;
    use sea_dynamics::{
        Elbow, FreeSpace, InverseKinematics, LinkDynamics, PaperPlant, PlanarTwoLink, Plant, Sea,
        SeaState, TaskSpace,
    };

    // The paper's arm at the paper's initial end-effector position, positive elbow.
    let arm = PlanarTwoLink::paper();
    let q = arm
        .inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)
        .unwrap();
    let qd = Vector2::new(0.2, -0.1);

    // Joint-space terms.
    let joint = arm.dynamics(&q, &qd).unwrap();
    assert!(joint.inertia.cholesky().is_some());

    // Task-space terms at the same state (an error, not NaNs, near a singularity).
    let task = TaskSpace::new(arm, Elbow::Positive)
        .at_joint(&q, &qd)
        .unwrap();
    assert!((task.x - Vector2::new(0.85, 0.1)).norm() < 1e-12);
    let force = task.terms.inverse_dynamics(&task.x_dot, &Vector2::zeros()); // C_x ẋ + G_x

    // The paper plant in free space, actuator point resting on the end effector.
    let plant = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: FreeSpace,
    };
    let y = SeaState {
        q,
        q_dot: qd,
        theta: task.x,
        theta_dot: Vector2::zeros(),
    };
    let ydot = plant.derivative(&y, &Vector2::zeros()).unwrap();
    assert_eq!(ydot.q, qd);
    assert!(plant.energy(&y).unwrap().is_finite() && force.norm() > 0.0);
    // --- README example end
}

#[test]
fn readme_block_is_this_example() {
    let trimmed = |s: &str| -> Vec<String> {
        s.lines()
            .map(|l| l.trim().to_owned())
            .filter(|l| !l.is_empty())
            .collect()
    };
    let readme = include_str!("../README.md");
    let start = readme.find("```rust\n").expect("a rust block") + "```rust\n".len();
    let end = start + readme[start..].find("```").unwrap();
    let source = include_str!("readme.rs");
    let (a, b) = (
        source.find("// --- README example start").unwrap(),
        source.find("// --- README example end").unwrap(),
    );
    let here = &source[a..b];
    let here = &here[here.find('\n').unwrap()..];
    assert_eq!(trimmed(&readme[start..end]), trimmed(here));
}
