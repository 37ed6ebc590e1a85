//! `sea-sim simulate`: open loop from a command CSV.

use crate::common::sea_sim;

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

/// `--theta0`/`--thetad0` set the SEA plants' initial actuator state: the first trace row is
/// exactly what was given, and the stretched springs move the arm under zero command (a run
/// with the springs relaxed stays on the arm's own fall). `--plant rigid` refuses them.
#[test]
fn theta0_round_trips_and_rigid_refuses_it() {
    let dir = tempfile::tempdir().unwrap();
    let torques = dir.path().join("u.csv");
    std::fs::write(&torques, "t,u1,u2\n0,0,0\n0.05,0,0\n").unwrap();
    let simulate = |plant: &str, extra: &[&str], out: &std::path::Path| {
        let mut args = vec![
            "simulate",
            "--plant",
            plant,
            "--torques",
            torques.to_str().unwrap(),
            "--q0",
            "-0.5,1.2",
            "--no-wall",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        sea_sim(&args)
    };
    let rows = |path: &std::path::Path| -> Vec<Vec<f64>> {
        std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    for plant in ["joint-sea", "paper"] {
        let set = dir.path().join(format!("{plant}-set.csv"));
        let o = simulate(
            plant,
            &["--theta0", "0.25,-1.5", "--thetad0", "0.5,-0.125"],
            &set,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let relaxed = dir.path().join(format!("{plant}-relaxed.csv"));
        assert!(simulate(plant, &[], &relaxed).status.success());
        let (set, relaxed) = (rows(&set), rows(&relaxed));
        // t, q1, q2, qd1, qd2, theta1, theta2, thetad1, thetad2
        assert_eq!(
            set[0],
            vec![0.0, -0.5, 1.2, 0.0, 0.0, 0.25, -1.5, 0.5, -0.125],
            "{plant}"
        );
        assert_eq!(relaxed[0][7..], [0.0, 0.0], "{plant}");
        assert_ne!(relaxed[0][5..7], [0.25, -1.5], "{plant}");
        assert_ne!(set[1][1..5], relaxed[1][1..5], "{plant}: the spring acts");
    }
    let out = dir.path().join("rigid.csv");
    let o = simulate("rigid", &["--theta0", "0.25,-1.5"], &out);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("--theta0") && err.contains("rigid"), "{err}");
    assert!(!out.exists());
    let o = simulate("joint-sea", &["--theta0", "0.25"], &out);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("--theta0"), "{err}");
}
