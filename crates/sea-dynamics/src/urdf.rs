//! URDF export of the two-link arm, with the inertials the dynamics use.
//!
//! Conventions: the arm moves in the x–y plane of `base_link`, both joints are `continuous`
//! about +z, link frames sit at the proximal joints with the link along +x, and a frame
//! `end_effector` is fixed at the tip of link 2. Give the URDF tool gravity `(0, −g, 0)`
//! and it computes the same `M`, `C`, `G` and end-effector position as this crate.
//!
//! Every inertia tensor is positive-definite and physically valid (each principal moment at
//! most the sum of the other two), as MuJoCo, for one, demands; the motion about z, the only
//! one a planar arm has, sees exactly the crate's inertia `izz` where the model has one:
//!
//! | mass distribution | `ixx` (about the link) | `iyy` = `izz` |
//! |---|---|---|
//! | uniform rods | `m r² / 2`, a solid cylinder of the visual's radius [`LINK_RADIUS`] | `m l² / 12`, the slender rod of the dynamics |
//! | point masses | `2/5 m ρ²`, a sphere of radius [`POINT_MASS_RADIUS`] | the same sphere's `2/5 m ρ²` |
//!
//! A rod's `iyy` and `izz` leave out the cylinder's `m r² / 4` (so that `izz` is the model's;
//! for the paper's arm that is 0.08 % of link 2's); the slender rod's zero inertia about its
//! axis becomes the cylinder's. A point mass has no inertia in the model: the sphere's
//! `2/5 m ρ²` (8·10⁻¹³ kg m² for the paper's link 1) is the only difference between the
//! export's planar dynamics and the crate's, `M` larger by at most `2/5 (m1 + m2) ρ²` in each
//! entry. MuJoCo wants every moment above 10⁻¹⁵ kg m², which this meets for masses above
//! 2.5 g.

use alloc::format;
use alloc::string::String;

use crate::{LinkInertial, MassDistribution, PlanarTwoLink};

/// Radius of the links' visual cylinders (m); a uniform rod's inertia about its own axis is a
/// solid cylinder's of this radius.
pub const LINK_RADIUS: f64 = 0.02;

/// Radius of the sphere that stands for a point mass in the export (m).
pub const POINT_MASS_RADIUS: f64 = 1e-6;

/// The principal moments `[ixx, iyy, izz]` (kg m², about the centre of mass, `x` along the
/// link) that the export writes for `link` (module docs).
pub fn principal_moments(link: &LinkInertial, distribution: MassDistribution) -> [f64; 3] {
    match distribution {
        MassDistribution::UniformRods => {
            let axial = 0.5 * link.mass * LINK_RADIUS * LINK_RADIUS;
            [axial, link.inertia, link.inertia]
        }
        MassDistribution::DistalPointMasses => {
            let sphere = 0.4 * link.mass * POINT_MASS_RADIUS * POINT_MASS_RADIUS;
            [sphere; 3]
        }
    }
}

/// The URDF document (XML) of `arm`, named `robot_name` (any text: XML's reserved characters
/// are escaped).
pub fn to_urdf(arm: &PlanarTwoLink, robot_name: &str) -> String {
    let robot_name = escape_attribute(robot_name);
    let p = arm.params();
    let mut links = String::new();
    for (i, (length, link)) in [p.l1, p.l2].into_iter().zip(arm.links()).enumerate() {
        let [ixx, iyy, izz] = principal_moments(link, p.mass_distribution);
        links.push_str(&format!(
            r#"  <link name="link{n}">
    <inertial>
      <origin xyz="{com} 0 0" rpy="0 0 0"/>
      <mass value="{m}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/>
    </inertial>
    <visual>
      <origin xyz="{half} 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="{LINK_RADIUS}" length="{length}"/></geometry>
    </visual>
  </link>
"#,
            n = i + 1,
            com = link.com,
            m = link.mass,
            half = 0.5 * length,
        ));
    }
    format!(
        r#"<?xml version="1.0"?>
<!-- Planar two-link arm: m1={m1} kg, m2={m2} kg, l1={l1} m, l2={l2} m, {dist:?}.
     Moves in the x-y plane; joints about +z; gravity along -y (use (0, -{g}, 0)). -->
<robot name="{robot_name}">
  <link name="base_link"/>
{links}  <link name="end_effector"/>
  <joint name="joint1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="{l1} 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="end_effector_joint" type="fixed">
    <parent link="link2"/>
    <child link="end_effector"/>
    <origin xyz="{l2} 0 0" rpy="0 0 0"/>
  </joint>
</robot>
"#,
        m1 = p.m1,
        m2 = p.m2,
        l1 = p.l1,
        l2 = p.l2,
        g = p.gravity,
        dist = p.mass_distribution,
    )
}

/// `text` as the value of a double-quoted XML attribute (also the MJCF export's model name).
pub(crate) fn escape_attribute(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}
