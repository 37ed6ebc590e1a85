//! The URDF export, read by `urdf-rs`: the tree and origins the crate documents, masses,
//! lengths and positive-definite inertias consistent with the visual geometry, the crate's
//! planar `M`, `C`, `G` (the test suite's own Lagrangian on the parsed numbers) and — read back
//! by a small planar-chain evaluator written here — the same `M`, `G` and tip position as the
//! crate, with gravity (0, −g, 0).

use crate::common;

use std::collections::HashMap;

use nalgebra::{Matrix2, RowVector2, Vector2};
use sea_dynamics::urdf::to_urdf;
use sea_dynamics::{Kinematics, LinkDynamics, MassDistribution, PlanarTwoLink};

/// A link's `<inertial>` (all zero for a link without one) and its visual cylinder.
struct Inertial {
    mass: f64,
    /// Origin `xyz` of the inertial frame: the centre of mass in the link frame.
    com: Vec<f64>,
    /// `ixx, iyy, izz`.
    diag: [f64; 3],
    /// `ixy, ixz, iyz`.
    off: [f64; 3],
    /// `(radius, length)` of the visual cylinder, if the link has one.
    cylinder: Option<(f64, f64)>,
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
    name: String,
    inertials: HashMap<String, Inertial>,
    joints: HashMap<String, Joint>,
}

/// The document read by `urdf-rs`, a URDF parser written independently of this crate.
fn parse(xml: &str) -> Parsed {
    let robot = urdf_rs::read_from_string(xml).expect("a URDF document");
    let mut inertials = HashMap::new();
    let mut joints = HashMap::new();
    for link in &robot.links {
        let i = &link.inertial;
        assert_eq!(
            i.origin.rpy.0, [0.0; 3],
            "inertial frame aligned with the link"
        );
        let cylinder = link.visual.iter().find_map(|v| match v.geometry {
            urdf_rs::Geometry::Cylinder { radius, length } => Some((radius, length)),
            _ => None,
        });
        inertials.insert(
            link.name.clone(),
            Inertial {
                mass: i.mass.value,
                com: i.origin.xyz.0.to_vec(),
                diag: [i.inertia.ixx, i.inertia.iyy, i.inertia.izz],
                off: [i.inertia.ixy, i.inertia.ixz, i.inertia.iyz],
                cylinder,
            },
        );
    }
    for joint in &robot.joints {
        assert_eq!(joint.origin.rpy.0, [0.0; 3]);
        let kind = match joint.joint_type {
            urdf_rs::JointType::Continuous => "continuous",
            urdf_rs::JointType::Revolute => "revolute",
            urdf_rs::JointType::Fixed => "fixed",
            ref other => panic!("unexpected joint type {other:?}"),
        };
        if kind != "fixed" {
            assert_eq!(joint.axis.xyz.0, [0.0, 0.0, 1.0]);
        }
        joints.insert(
            joint.child.link.clone(),
            Joint {
                name: joint.name.clone(),
                kind: kind.to_owned(),
                parent: joint.parent.link.clone(),
                xyz: joint.origin.xyz.0.to_vec(),
            },
        );
    }
    Parsed {
        name: robot.name,
        inertials,
        joints,
    }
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
            let mut jv = Matrix2::zeros();
            let mut jw = RowVector2::zeros();
            for i in 0..2 {
                let e = if i == 0 { Vector2::x() } else { Vector2::y() };
                let (pp, tp) = com_at(&(q + h * e));
                let (pm, tm) = com_at(&(q - h * e));
                jv.set_column(i, &((pp - pm) / (2.0 * h)));
                jw[(0, i)] = (tp - tm) / (2.0 * h);
            }
            m += *mass * jv.transpose() * jv + diag[2] * jw.transpose() * jw;
            grav += *mass * g * Vector2::new(jv[(1, 0)], jv[(1, 1)]);
        }
        (m, grav)
    }
}

#[test]
fn document_has_the_documented_tree() {
    for arm in common::export_arms() {
        let parsed = parse(&to_urdf(&arm, "two_link"));
        assert_eq!(parsed.name, "two_link");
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

/// MuJoCo's `mjMINVAL`: it refuses a moving body whose mass or principal moment is smaller.
const MJ_MINVAL: f64 = 1e-15;

/// Masses and centres of mass are the model's (exactly: Rust prints the shortest string that
/// parses back to the same f64); each visual cylinder is the link (its length) with a 0.02 m
/// radius; the inertia tensors are diagonal, positive-definite and physically valid, with the
/// values the module documents: a uniform rod's `ixx` the visual cylinder's `m r² / 2` and
/// `iyy = izz = m l² / 12`; a point mass a sphere of radius 1 µm, `2/5 m ρ²` about every axis.
#[test]
fn masses_lengths_and_inertias() {
    for arm in common::export_arms() {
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
                cylinder,
            } = &parsed.inertials[name];
            assert_eq!(*m, mass);
            assert_eq!(*m, model.mass);
            assert_eq!(com, &[model.com, 0.0, 0.0]);
            let (radius, visual_length) = cylinder.expect("a visual cylinder");
            assert_eq!((radius, visual_length), (0.02, length));
            assert_eq!(off, &[0.0; 3]);
            let expected = match p.mass_distribution {
                MassDistribution::UniformRods => {
                    assert!((com[0] - length / 2.0).abs() < 1e-15);
                    let rod = mass * length * length / 12.0;
                    [mass * radius * radius / 2.0, rod, rod]
                }
                MassDistribution::DistalPointMasses => {
                    assert_eq!(com[0], length);
                    [0.4 * mass * 1e-12; 3]
                }
            };
            for (got, want) in diag.iter().zip(expected) {
                assert!(
                    (got - want).abs() <= 1e-15 * want,
                    "{name}: {diag:?} vs {expected:?}"
                );
            }
            assert!(diag.iter().all(|&d| d > MJ_MINVAL), "{name}: {diag:?}");
            let [a, b, c] = *diag;
            assert!(a <= b + c && b <= a + c && c <= a + b, "{name}: {diag:?}");
        }
    }
}

/// The planar dynamics of the export are the crate's: `M`, `C` and `G` about z, computed from
/// the URDF's masses, centres of mass, `izz` and joint offsets by the test suite's own
/// Lagrangian (`common::Reference`, kinetic energy of the link centres of mass), match the
/// crate's `M`, `C`, `G`. For point masses, `M` is larger by the spheres' constant
/// `2/5 m ρ²` terms and nothing else: `M_urdf − M` is the same at every `q`, so `Ṁ`, hence `C`,
/// is unchanged; `U`, hence `G`, is unchanged exactly.
#[test]
fn planar_dynamics_are_the_models() {
    let qs: Vec<Vector2<f64>> = (0..40)
        .map(|k| {
            let t = f64::from(k);
            Vector2::new(0.37 * t - 6.0, 5.0 - 0.29 * t)
        })
        .collect();
    for arm in common::export_arms() {
        let parsed = parse(&to_urdf(&arm, "two_link"));
        let p = arm.params();
        let link = |n: &str| &parsed.inertials[n];
        let reference = common::Reference {
            m: [link("link1").mass, link("link2").mass],
            l: [
                parsed.joints["link2"].xyz[0],
                parsed.joints["end_effector"].xyz[0],
            ],
            lc: [link("link1").com[0], link("link2").com[0]],
            inertia: [link("link1").diag[2], link("link2").diag[2]],
            g: p.gravity,
        };
        let sphere_bound = match p.mass_distribution {
            MassDistribution::UniformRods => 0.0,
            MassDistribution::DistalPointMasses => 0.4 * (p.m1 + p.m2) * 1e-12,
        };
        let offset = |q: &Vector2<f64>| {
            reference.inertia(q) - arm.dynamics(q, &Vector2::zeros()).unwrap().inertia
        };
        let first = offset(&qs[0]);
        for q in &qs {
            let t = arm.dynamics(q, &Vector2::zeros()).unwrap();
            let rounding = 1e-14 * (1.0 + t.inertia.amax());
            let d = offset(q);
            assert!(d.amax() <= sphere_bound + rounding, "M offset {d}");
            assert!(
                (d - first).amax() <= rounding,
                "M offset varies with q: {d} vs {first}"
            );
            let du = reference.potential_energy(q) - arm.potential_energy(q).unwrap();
            assert!(du.abs() <= 1e-14 * (1.0 + p.gravity * (p.m1 + p.m2) * (p.l1 + p.l2)));
        }
        if sphere_bound > 0.0 {
            // The spheres are there (MuJoCo needs them), and they are all that differs.
            assert!(first.amax() > 0.5 * 0.4 * p.m2 * 1e-12, "{first}");
        }
    }
}

/// Loading the URDF with gravity (0, −g, 0) gives the crate's `M`, `G` and tip position, by a
/// chain evaluator that differentiates the parsed link poses.
#[test]
fn reloaded_chain_gives_the_same_dynamics() {
    let qs = [
        Vector2::new(0.0, 0.0),
        Vector2::new(0.3, 1.1),
        Vector2::new(-2.0, -0.7),
        Vector2::new(2.9, 3.0),
    ];
    for arm in common::export_arms() {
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
    let parsed = parse(&to_urdf(&PlanarTwoLink::paper(), name));
    assert_eq!(parsed.name, name);
}
