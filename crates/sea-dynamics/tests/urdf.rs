//! The URDF export: well-formed XML, the tree and origins the crate documents, inertials equal
//! to the model's `LinkInertial` values, and — read back by a small planar-chain evaluator
//! written here — the same `M`, `G` and tip position as the crate, with gravity (0, −g, 0).

mod common;

use std::collections::HashMap;

use nalgebra::{DMatrix, Matrix2, Vector2};
use sea_dynamics::urdf::to_urdf;
use sea_dynamics::{Kinematics, LinkDynamics, MassDistribution, PlanarTwoLink, TwoLinkParams};

fn arms() -> Vec<PlanarTwoLink> {
    let mut out = Vec::new();
    for dist in [
        MassDistribution::UniformRods,
        MassDistribution::DistalPointMasses,
    ] {
        out.push(common::paper_arm(dist));
        out.push(
            PlanarTwoLink::new(TwoLinkParams {
                m1: 3.7,
                m2: 0.123,
                l1: 0.45,
                l2: 1.9,
                gravity: 1.62,
                mass_distribution: dist,
            })
            .unwrap(),
        );
    }
    out
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|t| t.parse().unwrap()).collect()
}

fn attr<'a>(node: roxmltree::Node<'a, '_>, child: &str, name: &str) -> &'a str {
    node.children()
        .find(|n| n.has_tag_name(child))
        .unwrap_or_else(|| panic!("<{child}> missing in <{}>", node.tag_name().name()))
        .attribute(name)
        .unwrap_or_else(|| panic!("{child}@{name} missing"))
}

/// A link's `<inertial>` (all zero for a link without one).
struct Inertial {
    mass: f64,
    /// Origin `xyz` of the inertial frame: the centre of mass in the link frame.
    com: Vec<f64>,
    /// `ixx, iyy, izz`.
    diag: [f64; 3],
    /// `ixy, ixz, iyz`.
    off: [f64; 3],
}

/// A `<joint>`, keyed by its child link.
struct Joint {
    name: String,
    kind: String,
    parent: String,
    /// Origin `xyz` in the parent's frame.
    xyz: Vec<f64>,
}

/// What the test reads back from the document.
struct Parsed {
    inertials: HashMap<String, Inertial>,
    joints: HashMap<String, Joint>,
}

fn parse(xml: &str) -> Parsed {
    let doc = roxmltree::Document::parse(xml).expect("well-formed XML");
    let robot = doc.root_element();
    assert!(robot.has_tag_name("robot"));
    let mut inertials = HashMap::new();
    let mut joints = HashMap::new();
    for link in robot.children().filter(|n| n.has_tag_name("link")) {
        let name = link.attribute("name").unwrap().to_owned();
        if let Some(inertial) = link.children().find(|n| n.has_tag_name("inertial")) {
            assert_eq!(numbers(attr(inertial, "origin", "rpy")), [0.0, 0.0, 0.0]);
            let inertia = inertial
                .children()
                .find(|n| n.has_tag_name("inertia"))
                .unwrap();
            let get = |a: &str| inertia.attribute(a).unwrap().parse::<f64>().unwrap();
            inertials.insert(
                name,
                Inertial {
                    mass: attr(inertial, "mass", "value").parse().unwrap(),
                    com: numbers(attr(inertial, "origin", "xyz")),
                    diag: [get("ixx"), get("iyy"), get("izz")],
                    off: [get("ixy"), get("ixz"), get("iyz")],
                },
            );
        } else {
            let none = Inertial {
                mass: 0.0,
                com: vec![0.0; 3],
                diag: [0.0; 3],
                off: [0.0; 3],
            };
            inertials.insert(name, none);
        }
    }
    for joint in robot.children().filter(|n| n.has_tag_name("joint")) {
        let kind = joint.attribute("type").unwrap().to_owned();
        assert_eq!(numbers(attr(joint, "origin", "rpy")), [0.0, 0.0, 0.0]);
        if kind != "fixed" {
            assert_eq!(numbers(attr(joint, "axis", "xyz")), [0.0, 0.0, 1.0]);
        }
        joints.insert(
            attr(joint, "child", "link").to_owned(),
            Joint {
                name: joint.attribute("name").unwrap().to_owned(),
                kind,
                parent: attr(joint, "parent", "link").to_owned(),
                xyz: numbers(attr(joint, "origin", "xyz")),
            },
        );
    }
    Parsed { inertials, joints }
}

impl Parsed {
    /// Pose (position in the x–y plane, heading about z) of `link`'s frame at `q`, where the
    /// movable joints are taken in the order `joint1`, `joint2`.
    fn pose(&self, link: &str, q: &Vector2<f64>) -> (Vector2<f64>, f64) {
        let Some(Joint {
            name,
            kind,
            parent,
            xyz,
        }) = self.joints.get(link)
        else {
            assert_eq!(link, "base_link");
            return (Vector2::zeros(), 0.0);
        };
        assert_eq!(xyz[2], 0.0, "planar arm");
        let (p, th) = self.pose(parent, q);
        let rot = nalgebra::Rotation2::new(th);
        let angle = match (kind.as_str(), name.as_str()) {
            ("fixed", _) => 0.0,
            ("continuous" | "revolute", "joint1") => q[0],
            ("continuous" | "revolute", "joint2") => q[1],
            other => panic!("unexpected joint {other:?}"),
        };
        (p + rot * Vector2::new(xyz[0], xyz[1]), th + angle)
    }

    /// `(M, G)` from the parsed inertials: `M = Σ m Jvᵀ Jv + Izz Jωᵀ Jω` and `G = Σ m g Jvᵀ ŷ`,
    /// with the COM Jacobians by central differences of the chain's poses.
    fn dynamics(&self, q: &Vector2<f64>, g: f64) -> (Matrix2<f64>, Vector2<f64>) {
        let h = 1e-6;
        let mut m = Matrix2::zeros();
        let mut grav = Vector2::zeros();
        for (
            link,
            Inertial {
                mass, com, diag, ..
            },
        ) in &self.inertials
        {
            let com_at = |q: &Vector2<f64>| {
                let (p, th) = self.pose(link, q);
                (
                    p + nalgebra::Rotation2::new(th) * Vector2::new(com[0], com[1]),
                    th,
                )
            };
            let mut jv = DMatrix::zeros(2, 2);
            let mut jw = DMatrix::zeros(1, 2);
            for i in 0..2 {
                let e = if i == 0 { Vector2::x() } else { Vector2::y() };
                let (pp, tp) = com_at(&(q + h * e));
                let (pm, tm) = com_at(&(q - h * e));
                jv.set_column(i, &((pp - pm) / (2.0 * h)));
                jw[(0, i)] = (tp - tm) / (2.0 * h);
            }
            let contrib = *mass * jv.transpose() * &jv + diag[2] * jw.transpose() * &jw;
            m += Matrix2::from_iterator(contrib.iter().copied());
            grav += *mass * g * Vector2::new(jv[(1, 0)], jv[(1, 1)]);
        }
        (m, grav)
    }
}

#[test]
fn document_is_well_formed_with_the_documented_tree() {
    for arm in arms() {
        let xml = to_urdf(&arm, "two_link");
        let parsed = parse(&xml);
        let doc = roxmltree::Document::parse(&xml).unwrap();
        assert_eq!(doc.root_element().attribute("name"), Some("two_link"));
        let mut links: Vec<_> = parsed.inertials.keys().cloned().collect();
        links.sort();
        assert_eq!(links, ["base_link", "end_effector", "link1", "link2"]);
        let p = arm.params();
        let j = |child: &str| {
            let j = &parsed.joints[child];
            (
                j.name.as_str(),
                j.kind.as_str(),
                j.parent.as_str(),
                j.xyz.clone(),
            )
        };
        assert_eq!(
            j("link1"),
            ("joint1", "continuous", "base_link", vec![0.0; 3])
        );
        assert_eq!(
            j("link2"),
            ("joint2", "continuous", "link1", vec![p.l1, 0.0, 0.0])
        );
        let ee = j("end_effector");
        assert_eq!((ee.1, ee.2, ee.3), ("fixed", "link2", vec![p.l2, 0.0, 0.0]));
    }
}

/// The numbers in the document are the model's own (exactly: Rust prints the shortest string
/// that parses back to the same f64), and they are what the mass distribution prescribes.
#[test]
fn inertials_match_the_model() {
    for arm in arms() {
        let parsed = parse(&to_urdf(&arm, "two_link"));
        let p = arm.params();
        for (i, (name, length, mass)) in [("link1", p.l1, p.m1), ("link2", p.l2, p.m2)]
            .into_iter()
            .enumerate()
        {
            let model = arm.link(i).unwrap();
            let Inertial {
                mass: m,
                com,
                diag,
                off,
            } = &parsed.inertials[name];
            assert_eq!(*m, model.mass);
            assert_eq!(com, &[model.com, 0.0, 0.0]);
            assert_eq!(
                diag,
                &[0.0, model.inertia, model.inertia],
                "slender rod along x"
            );
            assert_eq!(off, &[0.0; 3]);
            let (com_expected, izz_expected) = match p.mass_distribution {
                MassDistribution::UniformRods => (length / 2.0, mass * length * length / 12.0),
                MassDistribution::DistalPointMasses => (length, 0.0),
            };
            assert_eq!(*m, mass);
            assert!((com[0] - com_expected).abs() < 1e-15);
            assert!((diag[2] - izz_expected).abs() < 1e-15 * (1.0 + izz_expected));
        }
    }
}

/// Loading the URDF with gravity (0, −g, 0) gives the crate's `M`, `G` and tip position.
#[test]
fn reloaded_chain_gives_the_same_dynamics() {
    let qs = [
        Vector2::new(0.0, 0.0),
        Vector2::new(0.3, 1.1),
        Vector2::new(-2.0, -0.7),
        Vector2::new(2.9, 3.0),
    ];
    for arm in arms() {
        let parsed = parse(&to_urdf(&arm, "two_link"));
        for q in qs {
            let t = arm.dynamics(&q, &Vector2::zeros()).unwrap();
            let (m, g) = parsed.dynamics(&q, arm.params().gravity);
            assert!(
                common::close(&m, &t.inertia, 1e-8),
                "M {m} vs {}",
                t.inertia
            );
            assert!(
                common::close(&g, &t.gravity, 1e-8),
                "G {g} vs {}",
                t.gravity
            );
            let (tip, _) = parsed.pose("end_effector", &q);
            assert!((tip - arm.forward(&q)).norm() < 1e-14);
        }
    }
}

/// The robot name is an attribute value: characters that XML reserves must be escaped.
#[test]
fn robot_name_is_escaped() {
    let name = r#"arm <1> & "two" 'links'"#;
    let xml = to_urdf(&PlanarTwoLink::paper(), name);
    let doc = roxmltree::Document::parse(&xml).expect("well-formed XML");
    assert_eq!(doc.root_element().attribute("name"), Some(name));
}
