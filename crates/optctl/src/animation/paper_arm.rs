//! The paper's analytic two-link arm (Fig. 2) drawn in 3D: a URDF written for the page only
//! (the link lengths of the scenario, rods and point masses as visuals), and the paper's
//! absolute angles mapped to that URDF's relative joint angles.
//!
//! The arm moves in the x-z plane about y, angles from the upward vertical (as
//! fixtures/paper_two_link.urdf): link 1 at angle `q1`, link 2 at the absolute angle `q2`
//! of eqs (53)-(56), so the URDF's second joint turns by `q2 - q1`.

use std::fmt::Write as _;

use optctl_dyn::TwoLinkParams;

/// File name of the generated URDF in a run folder.
pub const URDF: &str = "paper_two_link.urdf";

/// The URDF of the arm with link lengths `p.l1`, `p.l2`: each link a rod along its z axis
/// with the point mass at its end drawn as a sphere (radius growing with the cube root of
/// the mass), the inertial data those of the paper's point masses.
pub fn urdf(p: &TwoLinkParams) -> String {
    let scale = p.l1 + p.l2;
    let m_max = p.m1.max(p.m2).max(f64::MIN_POSITIVE);
    let link = |name: &str, m: f64, l: f64, color: &str| {
        let r = 0.06 * scale * (m / m_max).cbrt().max(0.3);
        format!(
            "  <link name=\"{name}\">\n\
             \x20   <inertial><origin xyz=\"0 0 {l:?}\"/><mass value=\"{m:?}\"/>\
             <inertia ixx=\"1e-12\" ixy=\"0\" ixz=\"0\" iyy=\"1e-12\" iyz=\"0\" izz=\"1e-12\"/></inertial>\n\
             \x20   <visual><origin xyz=\"0 0 {half:?}\"/><geometry><cylinder radius=\"{rod:?}\" \
             length=\"{l:?}\"/></geometry><material name=\"{name}_rod\"><color rgba=\"{color}\"/></material></visual>\n\
             \x20   <visual><origin xyz=\"0 0 {l:?}\"/><geometry><sphere radius=\"{r:?}\"/></geometry>\
             <material name=\"{name}_mass\"><color rgba=\"0.2 0.2 0.2 1\"/></material></visual>\n\
             \x20 </link>\n",
            half = 0.5 * l,
            rod = 0.015 * scale,
        )
    };
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<!-- The paper's two-link arm (Fig. 2), written by optctl \
         simulate for animation.html. -->\n<robot name=\"paper_two_link\">\n  <link name=\"base\">\n",
    );
    let _ = writeln!(
        s,
        "    <visual><geometry><box size=\"{b:?} {b:?} {b:?}\"/></geometry>\
         <material name=\"base\"><color rgba=\"0.5 0.5 0.5 1\"/></material></visual>\n  </link>",
        b = 0.08 * scale
    );
    s += &link("link1", p.m1, p.l1, "0.12 0.47 0.71 1");
    s += &link("link2", p.m2, p.l2, "1.0 0.5 0.05 1");
    let _ = write!(
        s,
        "  <joint name=\"q1\" type=\"continuous\"><parent link=\"base\"/><child link=\"link1\"/>\
         <axis xyz=\"0 1 0\"/></joint>\n\
         \x20 <joint name=\"q2\" type=\"continuous\"><parent link=\"link1\"/><child link=\"link2\"/>\
         <origin xyz=\"0 0 {l1:?}\"/><axis xyz=\"0 1 0\"/></joint>\n</robot>\n",
        l1 = p.l1
    );
    s
}

/// The paper's absolute angles `(q1, q2)` per frame (row-major, 2 per frame) as the
/// URDF's joint angles `(q1, q2 - q1)`.
pub fn relative_angles(q: &[f64]) -> Vec<f64> {
    q.chunks_exact(2)
        .flat_map(|a| [a[0], a[1] - a[0]])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use optctl_dyn::Model;
    use optctl_dyn::forward_kinematics::{LinkFrames, LinkPoses, link_poses};
    use optctl_dyn::{Data, urdf_geometry::read_geometry};

    /// Link 2's frame sits at the end of link 1, `l1 (sin q1, 0, cos q1)`, turned about y
    /// by the absolute angle q2; the tip (the mass of link 2) at `+ l2 (sin q2, 0, cos q2)`.
    #[test]
    fn poses_follow_the_paper_geometry() {
        let p = TwoLinkParams {
            l1: 0.7,
            l2: 1.3,
            ..TwoLinkParams::paper()
        };
        let text = urdf(&p);
        let model = Model::from_urdf_str(&text).unwrap();
        assert!(model.warnings().is_empty(), "{:?}", model.warnings());
        let frames = LinkFrames::from_urdf_str(&model, &text, "paper").unwrap();
        let mut data = Data::new(&model);
        let mut poses = LinkPoses::new(&frames);
        let (q1, q2) = (0.4, -1.1);
        let rel = relative_angles(&[q1, q2]);
        let x = link_poses(&model, &frames, &mut data, &mut poses, &rel);
        let l2 = &x[frames.index("link2").unwrap()];
        let at = [p.l1 * q1.sin(), 0.0, p.l1 * q1.cos()];
        for k in 0..3 {
            assert!((l2.trans[k] - at[k]).abs() < 1e-15, "{k}: {}", l2.trans[k]);
        }
        let tip = l2.trans + l2.rot * nalgebra::Vector3::new(0.0, 0.0, p.l2);
        let want = [at[0] + p.l2 * q2.sin(), 0.0, at[2] + p.l2 * q2.cos()];
        for k in 0..3 {
            assert!((tip[k] - want[k]).abs() < 1e-15, "{k}: {}", tip[k]);
        }
        // Two visuals per link (rod and mass) and the base box.
        let g = read_geometry(&text, "paper").unwrap();
        let visuals: Vec<usize> = g.iter().map(|l| l.visuals.len()).collect();
        assert_eq!(visuals, [1, 2, 2], "{g:?}");
    }
}
