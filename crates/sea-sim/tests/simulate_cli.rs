//! `sea-sim simulate`: open loop from a command CSV.

mod common;

use common::sea_sim;

#[test]
fn simulates_every_plant() {
    let dir = tempfile::tempdir().unwrap();
    let torques = dir.path().join("u.csv");
    std::fs::write(&torques, "t,u1,u2\n0,0,0\n0.05,1,-1\n0.1,0,0\n").unwrap();
    for (plant, header) in [
        ("rigid", "t,q1,q2,qd1,qd2\n"),
        ("paper", "t,q1,q2,qd1,qd2,theta1,theta2,thetad1,thetad2\n"),
        (
            "joint-sea",
            "t,q1,q2,qd1,qd2,theta1,theta2,thetad1,thetad2\n",
        ),
    ] {
        let out = dir.path().join(format!("{plant}.csv"));
        let o = sea_sim(&[
            "simulate",
            "--plant",
            plant,
            "--torques",
            torques.to_str().unwrap(),
            "--q0",
            "-0.5,1.2",
            "--qd0",
            "0,0.1",
            "--no-wall",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(
            o.status.success(),
            "{plant}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.starts_with(header), "{plant}: {text}");
        assert_eq!(text.lines().count(), 4);
    }
}

#[test]
fn bad_torque_file_names_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let torques = dir.path().join("u.csv");
    std::fs::write(&torques, "t,u1,u2\n0,0,x\n").unwrap();
    let out = dir.path().join("o.csv");
    let o = sea_sim(&[
        "simulate",
        "--plant",
        "rigid",
        "--torques",
        torques.to_str().unwrap(),
        "--q0",
        "0,1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("u.csv") && err.contains("line 2"), "{err}");
    assert!(!out.exists());
}
