//! URDF export of the two-link arm, with the inertials exactly as the dynamics use them.
//!
//! Conventions: the arm moves in the x–y plane of `base_link`, both joints are `continuous`
//! about +z, link frames sit at the proximal joints with the link along +x, and a frame
//! `end_effector` is fixed at the tip of link 2. Give the URDF tool gravity `(0, −g, 0)`
//! and it computes the same `M`, `C`, `G` and end-effector position as this crate.

use crate::PlanarTwoLink;

/// The URDF document (XML) of `arm`, named `robot_name` (any text: XML's reserved characters
/// are escaped).
pub fn to_urdf(arm: &PlanarTwoLink, robot_name: &str) -> String {
    let robot_name = escape_attribute(robot_name);
    let p = arm.params();
    let mut links = String::new();
    for (i, length) in [p.l1, p.l2].into_iter().enumerate() {
        let link = arm.link(i).expect("two links");
        // A slender rod along x: no inertia about its own axis, `inertia` about y and z.
        links.push_str(&format!(
            r#"  <link name="link{n}">
    <inertial>
      <origin xyz="{com} 0 0" rpy="0 0 0"/>
      <mass value="{m}"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/>
    </inertial>
    <visual>
      <origin xyz="{half} 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="{length}"/></geometry>
    </visual>
  </link>
"#,
            n = i + 1,
            com = link.com,
            m = link.mass,
            i = link.inertia,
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

/// `text` as the value of a double-quoted XML attribute.
fn escape_attribute(text: &str) -> String {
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
