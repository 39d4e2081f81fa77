//! Uses each layer alone from outside the workspace: a model built from a URDF string
//! (optctl-dyn), a design (optctl-core), the optimal law (optctl-ctrl) and the paper's
//! Fig. 3 scenario (optctl-sim, without its plot feature). Exits non-zero when a number
//! is off.

use optctl_sim::{PAPER_FIG3, Scenario, simulate};

const ARM: &str = r#"<robot name="pendulum"><link name="base"/>
<link name="bob"><inertial><origin xyz="0 0 -1"/><mass value="2"/>
<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="swing" type="continuous"><parent link="base"/><child link="bob"/>
<axis xyz="0 1 0"/></joint></robot>"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    use optctl_dyn::Dynamics;
    let mut pendulum = optctl_dyn::UrdfDynamics::from_urdf_str(ARM)?;
    let mut m = optctl_dyn::nalgebra::DMatrix::zeros(1, 1);
    pendulum.mass_matrix(&[0.3], &mut m);
    // 2 kg at 1 m with 0.001 kg m^2 about its centre: M = I + m l^2 = 2.001.
    assert!((m[(0, 0)] - 2.001).abs() < 1e-12, "M = {m}");

    let scenario = Scenario::parse(PAPER_FIG3, "paper-fig3.toml")?;
    let mut prep = scenario.prepare(std::path::Path::new("."), "paper-fig3.toml")?;
    let run = simulate(&mut prep.closed_loop, &prep.x0, &prep.options, None)?;
    let ratio = run.summary.j_final / run.summary.v0;
    println!("consumer: M(pendulum) = {}, Fig. 3 J/V0 = {ratio:.9}", m[(0, 0)]);
    // Eq (27): J(inf) = V(x~(0)); after 10 s the remainder is below 1e-6.
    assert!((ratio - 1.0).abs() < 1e-6, "J/V0 = {ratio}");
    Ok(())
}
