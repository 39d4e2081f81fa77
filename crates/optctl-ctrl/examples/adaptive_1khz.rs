//! Run the self-optimizing adaptive law (48)-(49) of Johansson (1990) in your own 1 kHz
//! loop: the paper's two-link arm carries a 10 kg load the controller starts out knowing
//! nothing about (thetahat(0) = 0 for `link2.m`); the law is sampled every 1 ms and held
//! (zero-order hold), the plant is integrated with 10 RK4 substeps per sample, and the
//! caller integrates thetahat itself (explicit Euler over the sample, as the law returns
//! thetahat' = -K_theta^-1 psi' z1).
//!
//!     cargo run -p optctl-ctrl --example adaptive_1khz

use nalgebra::DMatrix;
use optctl_core::synthesize;
use optctl_ctrl::{AdaptiveLaw, ControlInput, ControlOutput, RefSample};
use optctl_dyn::{CoriolisVariant, Dynamics, TwoLinkArm};

/// qdd of the plant under a held torque.
fn accel(
    plant: &mut TwoLinkArm,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<[f64; 2], optctl_dyn::DynError> {
    let mut qdd = [0.0; 2];
    plant.forward_dynamics(q, qd, tau, &mut qdd)?;
    Ok(qdd)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The paper's weights (Q = 100 I, R = 0.02 I): T11 = T12 = sqrt(2) I, K = 100 I.
    let design = synthesize(
        &(DMatrix::identity(4, 4) * 100.0),
        &(DMatrix::identity(2, 2) * 0.02),
        None,
    )?;
    let mut plant = TwoLinkArm::paper(CoriolisVariant::Exact);
    let model = TwoLinkArm::paper(CoriolisVariant::Exact);
    let unknown = ["link2.m"];
    let mut law = AdaptiveLaw::new(&design, model, &unknown, DMatrix::identity(1, 1) * 0.05)?;

    let (dt, substeps) = (1e-3, 10);
    let h = dt / substeps as f64;
    let (mut q, mut qd) = ([0.5, -0.3], [0.0, 0.0]);
    let mut thetahat = [0.0];
    let r = RefSample::zeros(2);
    let (mut tau, mut dthetahat) = ([0.0; 2], [0.0; 1]);
    for k in 0..10_000 {
        // Reference: hold the origin (q_r = qd_r = qdd_r = 0).
        let t = k as f64 * dt;
        law.step(
            &ControlInput::new(&q, &qd, &r).with_thetahat(&thetahat),
            ControlOutput::new(&mut tau, &mut dthetahat),
        )?;
        for (th, d) in thetahat.iter_mut().zip(&dthetahat) {
            *th += dt * d;
        }
        for _ in 0..substeps {
            let k1 = accel(&mut plant, &q, &qd, &tau)?;
            let (q2, qd2) = (
                [q[0] + 0.5 * h * qd[0], q[1] + 0.5 * h * qd[1]],
                [qd[0] + 0.5 * h * k1[0], qd[1] + 0.5 * h * k1[1]],
            );
            let k2 = accel(&mut plant, &q2, &qd2, &tau)?;
            let (q3, qd3) = (
                [q[0] + 0.5 * h * qd2[0], q[1] + 0.5 * h * qd2[1]],
                [qd[0] + 0.5 * h * k2[0], qd[1] + 0.5 * h * k2[1]],
            );
            let k3 = accel(&mut plant, &q3, &qd3, &tau)?;
            let (q4, qd4) = (
                [q[0] + h * qd3[0], q[1] + h * qd3[1]],
                [qd[0] + h * k3[0], qd[1] + h * k3[1]],
            );
            let k4 = accel(&mut plant, &q4, &qd4, &tau)?;
            for i in 0..2 {
                q[i] += h / 6.0 * (qd[i] + 2.0 * qd2[i] + 2.0 * qd3[i] + qd4[i]);
                qd[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        if k % 2000 == 0 {
            println!(
                "t = {t:4.1} s  q = [{:+.5}, {:+.5}]  thetahat(link2.m) = {:.4} kg",
                q[0], q[1], thetahat[0]
            );
        }
    }
    println!(
        "t = 10.0 s  |q - q_r|_max = {:.2e} rad, thetahat(link2.m) = {:.4} kg (true 10)",
        q[0].abs().max(q[1].abs()),
        thetahat[0]
    );
    Ok(())
}
