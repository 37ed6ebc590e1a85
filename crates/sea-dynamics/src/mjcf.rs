//! MJCF (MuJoCo's XML model format) export of the two-link arm, with the inertials the
//! dynamics use and the gravity of its parameters.
//!
//! The model is the URDF export's ([`crate::urdf`]) in MuJoCo's own terms, with the same
//! conventions as that export and as the crate ("Conventions" in the README):
//!
//! - the arm moves in the x–y plane of the world frame, which is vertical: gravity is
//!   `(0, −g, 0)`, written in `<option gravity=…>`, so that MuJoCo needs no setting of its own
//!   (its default is `(0, 0, −9.81)`);
//! - body `link1` sits at the world origin and body `link2` at `(l1, 0, 0)` in `link1`'s frame:
//!   each body frame is at the link's proximal joint with the link along +x, as the URDF's link
//!   frames are;
//! - the hinges `joint1` and `joint2` turn about +z at their body's origin, positive
//!   counter-clockwise seen from +z; at `qpos = 0` both links lie along +x. So `qpos` is the
//!   crate's `q`: `q1` from +x, `q2` relative to link 1;
//! - the site `end_effector` is the tip of link 2, `(l2, 0, 0)` in `link2`'s frame, where
//!   `Kinematics::forward` puts the end effector.
//!
//! Each body's `<inertial>` gives its mass, centre of mass and principal moments explicitly,
//! the values [`principal_moments`] gives and the URDF writes: positive-definite, physically
//! valid and above MuJoCo's `mjMINVAL`, so MuJoCo accepts them, and with the crate's inertia
//! about z (exactly so for uniform rods; the URDF module says by how little a point mass's
//! sphere differs). `<compiler inertiafromgeom="false">` keeps MuJoCo from computing
//! inertials from the geoms, and the visual geoms have `density="0"` and no contacts
//! (`contype="0" conaffinity="0"`), so the geometry adds neither mass nor forces. The joints
//! have no damping, armature, friction loss, stiffness or limits: `M(q) q̈ + C(q, q̇) q̇ + G(q)
//! = τ` of the crate is the model's whole dynamics, MuJoCo's `qM` being `M` and its
//! `qfrc_bias` `C q̇ + G`.

use alloc::format;
use alloc::string::String;

use crate::urdf::{LINK_RADIUS, escape_attribute, principal_moments};
use crate::{LinkInertial, PlanarTwoLink};

/// MuJoCo's time step in the export (s): the control period of `sea-sim`'s paper scenario
/// (`control_rate = 1000` Hz; `sea-sim` itself integrates that scenario with RK4 at 10 substeps
/// per period, so use `timestep` 1e-4 to step as it does).
pub const TIMESTEP: f64 = 1e-3;

/// The MJCF document (XML) of `arm`, named `model_name` (any text: XML's reserved characters
/// are escaped as in [`crate::urdf::to_urdf`]).
///
/// The elements, outermost first:
///
/// | element | what it says |
/// |---|---|
/// | `<mujoco model=…>` | the model, named `model_name` |
/// | `<compiler angle="radian" inertiafromgeom="false"/>` | angles in radians (MuJoCo's default is degrees); inertials only from `<inertial>` |
/// | `<option integrator="RK4" timestep=… gravity="0 −g 0"/>` | the classic fourth-order Runge–Kutta method, as `sea-sim`'s `rk4` integrator, at [`TIMESTEP`]; the arm's gravity along −y |
/// | `<body name="link1">`, `<body name="link2" pos="l1 0 0">` | the links, `link2` inside `link1`; frames at the proximal joints, link along +x |
/// | `<joint type="hinge" axis="0 0 1" …/>` | `joint1`, `joint2`, about +z at the body origin, no damping, armature, friction loss, stiffness or limits |
/// | `<inertial pos="c 0 0" mass=… diaginertia="ixx iyy izz"/>` | the link's mass, centre of mass `c` (the model's `LinkInertial::com`) and [`principal_moments`], axes along the body's |
/// | `<geom type="cylinder" …/>` | the link drawn as the URDF's visual cylinder (radius [`LINK_RADIUS`]), massless and without contacts |
/// | `<site name="end_effector" pos="l2 0 0"/>` | the end effector, at the tip of link 2 |
pub fn to_mjcf(arm: &PlanarTwoLink, model_name: &str) -> String {
    let model_name = escape_attribute(model_name);
    let p = arm.params();
    // A link's joint, inertial and visual geom, the lines of its `<body>` before the child body.
    let body = |n: u8, length: f64, link: &LinkInertial, indent: &str| {
        let [ixx, iyy, izz] = principal_moments(link, p.mass_distribution);
        format!(
            r#"{indent}<joint name="joint{n}" type="hinge" pos="0 0 0" axis="0 0 1" limited="false" damping="0" armature="0" frictionloss="0" stiffness="0"/>
{indent}<inertial pos="{com} 0 0" mass="{m}" diaginertia="{ixx} {iyy} {izz}"/>
{indent}<geom name="link{n}_visual" type="cylinder" fromto="0 0 0 {length} 0 0" size="{LINK_RADIUS}" density="0" contype="0" conaffinity="0"/>
"#,
            com = link.com,
            m = link.mass,
        )
    };
    let [link1, link2] = arm.links();
    format!(
        r#"<?xml version="1.0"?>
<!-- Planar two-link arm: m1={m1} kg, m2={m2} kg, l1={l1} m, l2={l2} m, {dist:?}.
     Moves in the x-y plane; joints about +z; gravity along -y, set in <option>. -->
<mujoco model="{model_name}">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option integrator="RK4" timestep="{TIMESTEP}" gravity="0 {minus_g} 0"/>
  <worldbody>
    <body name="link1" pos="0 0 0">
{body1}      <body name="link2" pos="{l1} 0 0">
{body2}        <site name="end_effector" pos="{l2} 0 0" size="0.01"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"#,
        m1 = p.m1,
        m2 = p.m2,
        l1 = p.l1,
        l2 = p.l2,
        dist = p.mass_distribution,
        // `0 − g`, not `−g`: no "-0" for a model without gravity.
        minus_g = 0.0 - p.gravity,
        body1 = body(1, p.l1, link1, "      "),
        body2 = body(2, p.l2, link2, "        "),
    )
}
