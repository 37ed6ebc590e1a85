//! The MJCF export, read back with an XML parser (`roxmltree`): the element tree and
//! attributes the module documents, masses, link lengths (body positions), centres of mass and
//! inertias against the arm's parameters for both mass distributions, the planar `M`, `G` and
//! tip position of the parsed numbers against the crate's, and a check that rejects the export
//! of an arm with any one parameter changed. The test `paper_arm_files` writes the paper's arm for
//! `tools/urdf_check.py`, which loads it in MuJoCo.

use crate::common;

use std::path::PathBuf;

use nalgebra::Vector2;
use sea_dynamics::mjcf::{TIMESTEP, to_mjcf};
use sea_dynamics::urdf::{LINK_RADIUS, principal_moments, to_urdf};
use sea_dynamics::{Kinematics, LinkDynamics, MassDistribution, PlanarTwoLink, TwoLinkParams};

/// An XML element: name, attributes in document order, child elements (no text content).
#[derive(Debug)]
struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Element>,
}

impl Element {
    /// The attribute's value, unescaped; `None` if absent.
    fn get(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn attr(&self, key: &str) -> &str {
        self.get(key)
            .unwrap_or_else(|| panic!("<{}> has no attribute {key}", self.name))
    }

    /// The attribute as a list of numbers.
    fn numbers(&self, key: &str) -> Vec<f64> {
        self.attr(key)
            .split_whitespace()
            .map(|s| s.parse().unwrap_or_else(|_| panic!("{key}: `{s}`")))
            .collect()
    }

    /// The attribute keys, sorted.
    fn keys(&self) -> Vec<&str> {
        let mut keys: Vec<_> = self.attrs.iter().map(|(k, _)| k.as_str()).collect();
        keys.sort_unstable();
        keys
    }

    /// The one child named `name`.
    fn child(&self, name: &str) -> &Element {
        let mut found = self.children.iter().filter(|c| c.name == name);
        let first = found
            .next()
            .unwrap_or_else(|| panic!("<{}> has no <{name}>", self.name));
        assert!(found.next().is_none(), "<{}> has two <{name}>", self.name);
        first
    }

    fn child_names(&self) -> Vec<&str> {
        self.children.iter().map(|c| c.name.as_str()).collect()
    }
}

/// Reads an XML document (with `roxmltree`, which refuses malformed XML, duplicate
/// attributes and unknown entities) of elements and attributes only: text other than
/// whitespace between tags is refused. Returns its root element.
fn parse(xml: &str) -> Element {
    let doc = roxmltree::Document::parse(xml).unwrap_or_else(|e| panic!("not XML: {e}"));
    element(doc.root_element())
}

fn element(node: roxmltree::Node<'_, '_>) -> Element {
    let mut children = Vec::new();
    for child in node.children() {
        if child.is_element() {
            children.push(element(child));
        } else if let Some(text) = child.text() {
            assert!(text.trim().is_empty(), "text content {text:?}");
        }
    }
    Element {
        name: node.tag_name().name().to_owned(),
        attrs: node
            .attributes()
            .map(|a| (a.name().to_owned(), a.value().to_owned()))
            .collect(),
        children,
    }
}

/// The numbers read back from a document, after `tree_errors` found the documented tree.
struct Model {
    gravity: Vec<f64>,
    /// `pos` of `link1`, `link2` (in the parent's frame).
    body_pos: [Vec<f64>; 2],
    /// `<inertial>`: `mass`, `pos`, `diaginertia`.
    mass: [f64; 2],
    com: [Vec<f64>; 2],
    diag: [Vec<f64>; 2],
    /// The visual cylinders' `fromto` and `size`.
    fromto: [Vec<f64>; 2],
    size: [Vec<f64>; 2],
    site_pos: Vec<f64>,
}

/// Everything that departs from the element tree `sea_dynamics::mjcf` documents, and the
/// numbers of a conforming document.
fn read(root: &Element) -> (Vec<String>, Model) {
    let mut errors = Vec::new();
    let mut expect = |what: String, ok: bool| {
        if !ok {
            errors.push(what);
        }
    };
    expect(format!("root <{}>", root.name), root.name == "mujoco");
    expect(
        format!("<mujoco> children {:?}", root.child_names()),
        root.child_names() == ["compiler", "option", "worldbody"],
    );
    let compiler = root.child("compiler");
    expect(
        format!("<compiler> {:?}", compiler.attrs),
        compiler.keys() == ["angle", "inertiafromgeom"]
            && compiler.attr("angle") == "radian"
            && compiler.attr("inertiafromgeom") == "false",
    );
    let option = root.child("option");
    expect(
        format!("<option> {:?}", option.attrs),
        option.keys() == ["gravity", "integrator", "timestep"]
            && option.attr("integrator") == "RK4"
            && option.numbers("timestep") == [TIMESTEP],
    );
    let world = root.child("worldbody");
    expect(
        format!("<worldbody> children {:?}", world.child_names()),
        world.child_names() == ["body"] && world.attrs.is_empty(),
    );
    let link1 = world.child("body");
    let link2 = link1.child("body");
    for (n, (body, children)) in [
        (link1, ["joint", "inertial", "geom", "body"]),
        (link2, ["joint", "inertial", "geom", "site"]),
    ]
    .into_iter()
    .enumerate()
    {
        let n = n + 1;
        expect(
            format!(
                "body {n} {:?}, children {:?}",
                body.attrs,
                body.child_names()
            ),
            body.keys() == ["name", "pos"]
                && body.attr("name") == format!("link{n}")
                && body.child_names() == children,
        );
        let joint = body.child("joint");
        expect(
            format!("joint {n} {:?}", joint.attrs),
            joint.keys()
                == [
                    "armature",
                    "axis",
                    "damping",
                    "frictionloss",
                    "limited",
                    "name",
                    "pos",
                    "stiffness",
                    "type",
                ]
                && joint.attr("name") == format!("joint{n}")
                && joint.attr("type") == "hinge"
                && joint.numbers("axis") == [0.0, 0.0, 1.0]
                && joint.numbers("pos") == [0.0; 3]
                && joint.attr("limited") == "false"
                && ["armature", "damping", "frictionloss", "stiffness"]
                    .iter()
                    .all(|k| joint.numbers(k) == [0.0]),
        );
        let inertial = body.child("inertial");
        expect(
            format!("inertial {n} {:?}", inertial.attrs),
            inertial.keys() == ["diaginertia", "mass", "pos"],
        );
        let geom = body.child("geom");
        expect(
            format!("geom {n} {:?}", geom.attrs),
            geom.keys()
                == [
                    "conaffinity",
                    "contype",
                    "density",
                    "fromto",
                    "name",
                    "size",
                    "type",
                ]
                && geom.attr("name") == format!("link{n}_visual")
                && geom.attr("type") == "cylinder"
                && ["conaffinity", "contype", "density"]
                    .iter()
                    .all(|k| geom.numbers(k) == [0.0]),
        );
    }
    let site = link2.child("site");
    expect(
        format!("site {:?}", site.attrs),
        site.keys() == ["name", "pos", "size"] && site.attr("name") == "end_effector",
    );
    let both = |f: &dyn Fn(&Element) -> Vec<f64>| [f(link1), f(link2)];
    let model = Model {
        gravity: option.numbers("gravity"),
        body_pos: both(&|b| b.numbers("pos")),
        mass: both(&|b| b.child("inertial").numbers("mass")).map(|m| m[0]),
        com: both(&|b| b.child("inertial").numbers("pos")),
        diag: both(&|b| b.child("inertial").numbers("diaginertia")),
        fromto: both(&|b| b.child("geom").numbers("fromto")),
        size: both(&|b| b.child("geom").numbers("size")),
        site_pos: site.numbers("pos"),
    };
    (errors, model)
}

/// MuJoCo's `mjMINVAL`: it refuses a moving body whose mass or principal moment is smaller.
const MJ_MINVAL: f64 = 1e-15;

/// Every way in which the document `xml` is not the export of the arm with parameters `p`: the
/// documented tree; gravity `(0, −g, 0)`; `link2` at `(l1, 0, 0)`, the tip site at `(l2, 0, 0)`;
/// each link's mass, its centre of mass at mid-length (rods) or at the distal end (point
/// masses); the principal moments a uniform rod's `ixx = m r² / 2`, `iyy = izz = m l² / 12`, a
/// point mass's `2/5 m ρ²` with ρ = 1 µm, all above `mjMINVAL` and physically valid; the visual
/// cylinder along the link with radius 0.02 m. Numbers are compared exactly where the export
/// writes a parameter (Rust prints the shortest string that parses back to the same f64), to
/// 1e-15 relative where it writes a product.
fn mismatches(xml: &str, p: &TwoLinkParams) -> Vec<String> {
    let (mut errors, model) = read(&parse(xml));
    let mut expect = |what: String, ok: bool| {
        if !ok {
            errors.push(what);
        }
    };
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs();
    expect(
        format!("gravity {:?}, g = {}", model.gravity, p.gravity),
        model.gravity == [0.0, -p.gravity, 0.0],
    );
    expect(
        format!("link1 at {:?}", model.body_pos[0]),
        model.body_pos[0] == [0.0; 3],
    );
    expect(
        format!("link2 at {:?}, l1 = {}", model.body_pos[1], p.l1),
        model.body_pos[1] == [p.l1, 0.0, 0.0],
    );
    expect(
        format!("tip site at {:?}, l2 = {}", model.site_pos, p.l2),
        model.site_pos == [p.l2, 0.0, 0.0],
    );
    for (i, (length, mass)) in [(p.l1, p.m1), (p.l2, p.m2)].into_iter().enumerate() {
        let n = i + 1;
        expect(
            format!("link{n} mass {}, m = {mass}", model.mass[i]),
            model.mass[i] == mass,
        );
        let com = &model.com[i];
        let (com_x, expected) = match p.mass_distribution {
            MassDistribution::UniformRods => {
                let rod = mass * length * length / 12.0;
                (
                    length / 2.0,
                    [mass * LINK_RADIUS * LINK_RADIUS / 2.0, rod, rod],
                )
            }
            MassDistribution::DistalPointMasses => (length, [0.4 * mass * 1e-12; 3]),
        };
        expect(
            format!("link{n} centre of mass {com:?}, expected ({com_x}, 0, 0)"),
            com.len() == 3 && near(com[0], com_x) && com[1..] == [0.0, 0.0],
        );
        let diag = &model.diag[i];
        expect(
            format!("link{n} diaginertia {diag:?}, expected {expected:?}"),
            diag.len() == 3 && diag.iter().zip(expected).all(|(&d, e)| near(d, e)),
        );
        if let [a, b, c] = diag[..] {
            expect(
                format!("link{n} diaginertia {diag:?} not valid for MuJoCo"),
                [a, b, c].iter().all(|&d| d > MJ_MINVAL) && a <= b + c && b <= a + c && c <= a + b,
            );
        }
        expect(
            format!("link{n} visual fromto {:?}", model.fromto[i]),
            model.fromto[i] == [0.0, 0.0, 0.0, length, 0.0, 0.0],
        );
        expect(
            format!("link{n} visual size {:?}", model.size[i]),
            model.size[i] == [0.02],
        );
    }
    errors
}

#[test]
fn document_is_the_arms() {
    for arm in common::export_arms() {
        let xml = to_mjcf(&arm, "two_link");
        assert_eq!(parse(&xml).attr("model"), "two_link");
        let errors = mismatches(&xml, arm.params());
        assert!(errors.is_empty(), "{:?}: {errors:#?}", arm.params());
    }
}

/// The inertials are the URDF export's, bit for bit: the same [`principal_moments`] and the
/// crate's own `LinkInertial` masses and centres of mass.
#[test]
fn inertials_are_the_urdf_exports() {
    for arm in common::export_arms() {
        let (_, model) = read(&parse(&to_mjcf(&arm, "two_link")));
        for (i, link) in arm.links().iter().enumerate() {
            assert_eq!(model.mass[i], link.mass);
            assert_eq!(model.com[i], [link.com, 0.0, 0.0]);
            assert_eq!(
                model.diag[i],
                principal_moments(link, arm.params().mass_distribution)
            );
        }
    }
}

/// The check above fails for the export of an arm with any one parameter changed (the same
/// check, so a wrong number in the export would fail it too).
#[test]
fn a_wrong_parameter_is_caught() {
    for arm in common::export_arms() {
        let p = *arm.params();
        let xml = to_mjcf(&arm, "two_link");
        let flipped = match p.mass_distribution {
            MassDistribution::UniformRods => MassDistribution::DistalPointMasses,
            MassDistribution::DistalPointMasses => MassDistribution::UniformRods,
        };
        let bump = |x: f64| x * (1.0 + 1e-9);
        for (what, wrong) in [
            (
                "m1",
                TwoLinkParams {
                    m1: bump(p.m1),
                    ..p
                },
            ),
            (
                "m2",
                TwoLinkParams {
                    m2: bump(p.m2),
                    ..p
                },
            ),
            (
                "l1",
                TwoLinkParams {
                    l1: bump(p.l1),
                    ..p
                },
            ),
            (
                "l2",
                TwoLinkParams {
                    l2: bump(p.l2),
                    ..p
                },
            ),
            (
                "gravity",
                TwoLinkParams {
                    gravity: bump(p.gravity),
                    ..p
                },
            ),
            (
                "mass distribution",
                TwoLinkParams {
                    mass_distribution: flipped,
                    ..p
                },
            ),
        ] {
            assert!(
                !mismatches(&xml, &wrong).is_empty(),
                "{what} changed, not caught"
            );
        }
    }
}

/// The planar dynamics of the parsed numbers are the crate's: `M` and `U` (hence `G`) from the
/// test suite's own Lagrangian (`common::Reference`) on the parsed masses, lengths, centres of
/// mass and `izz`, and the tip `l1 u(q1) + l2 u(q1 + q2)`. For point masses `M` is larger by the
/// spheres' constant `2/5 m ρ²` terms only (as in the URDF export).
#[test]
fn planar_dynamics_are_the_models() {
    for arm in common::export_arms() {
        let (_, model) = read(&parse(&to_mjcf(&arm, "two_link")));
        let p = arm.params();
        let reference = common::Reference {
            m: model.mass,
            l: [model.body_pos[1][0], model.site_pos[0]],
            lc: [model.com[0][0], model.com[1][0]],
            inertia: [model.diag[0][2], model.diag[1][2]],
            g: -model.gravity[1],
        };
        let sphere_bound = match p.mass_distribution {
            MassDistribution::UniformRods => 0.0,
            MassDistribution::DistalPointMasses => 0.4 * (p.m1 + p.m2) * 1e-12,
        };
        for k in 0..40 {
            let t = f64::from(k);
            let q = Vector2::new(0.37 * t - 6.0, 5.0 - 0.29 * t);
            let terms = arm.dynamics(&q, &Vector2::zeros()).unwrap();
            let rounding = 1e-14 * (1.0 + terms.inertia.amax());
            let d = reference.inertia(&q) - terms.inertia;
            assert!(
                d.min() >= -rounding && d.amax() <= sphere_bound + rounding,
                "M offset {d}"
            );
            let du = reference.potential_energy(&q) - arm.potential_energy(&q).unwrap();
            assert!(du.abs() <= 1e-14 * (1.0 + p.gravity * (p.m1 + p.m2) * (p.l1 + p.l2)));
            let u = |a: f64| Vector2::new(a.cos(), a.sin());
            let tip = reference.l[0] * u(q[0]) + reference.l[1] * u(q[0] + q[1]);
            assert!((tip - arm.forward(&q)).norm() < 1e-14);
        }
    }
}

/// The model name is an attribute value, escaped exactly as the URDF's robot name.
#[test]
fn model_name_is_escaped_as_in_the_urdf() {
    let name = r#"arm <1> & "two" 'links'"#;
    let arm = PlanarTwoLink::paper();
    assert_eq!(parse(&to_mjcf(&arm, name)).attr("model"), name);
    let raw = |xml: &str, key: &str| {
        let start = xml.find(key).unwrap() + key.len();
        xml[start..start + xml[start..].find('"').unwrap()].to_owned()
    };
    let escaped = raw(&to_mjcf(&arm, name), "<mujoco model=\"");
    assert_eq!(escaped, raw(&to_urdf(&arm, name), "<robot name=\""));
    assert_eq!(
        escaped,
        "arm &lt;1&gt; &amp; &quot;two&quot; &apos;links&apos;"
    );
}

/// Writes the paper's arm as `sea-sim model urdf [--point-masses]` builds it (`arm.xml` for the
/// uniform rods, `arm-point.xml` for the point masses, model `planar_two_link`) into the folder
/// `SEA_DYNAMICS_MJCF_DIR`, or else `mjcf` in Cargo's scratch folder for tests;
/// `tools/urdf_check.sh` loads them in MuJoCo.
#[test]
fn paper_arm_files() {
    let dir = std::env::var_os("SEA_DYNAMICS_MJCF_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("mjcf"),
        PathBuf::from,
    );
    std::fs::create_dir_all(&dir).unwrap();
    for (file, dist) in [
        ("arm.xml", MassDistribution::UniformRods),
        ("arm-point.xml", MassDistribution::DistalPointMasses),
    ] {
        let arm = common::paper_arm(dist);
        let xml = to_mjcf(&arm, "planar_two_link");
        let errors = mismatches(&xml, arm.params());
        assert!(errors.is_empty(), "{file}: {errors:#?}");
        std::fs::write(dir.join(file), xml).unwrap();
    }
}
