//! Every path `optctl bench` times, and the closed-loop right-hand side with the
//! integrator steps, runs without touching the heap once warmed up: a counting global
//! allocator (per thread, so that tests running in parallel do not disturb each other)
//! must see no allocation over many calls at varying states on the Panda arm (and on the
//! paper's two-link arm for the closed loop of Figs. 3 and 4).

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;

use common::repo;
use nalgebra::DMatrix;
use optctl::rng::{Rng64, SplitMix64};
use optctl_core::synthesize;
use optctl_ctrl::{AdaptiveLaw, ControlInput, ControlOutput, Controller, OptimalLaw, RefSample};
use optctl_dyn::algorithms::{
    RneaMdotAdjoint, bias, coriolis_matrix, crba, forward_dynamics, gravity,
    mass_matrix_derivative, rnea, rnea_mdot,
};
use optctl_dyn::regressor::{regressor_paper, regressor_slotine_li, regressor_standard};
use optctl_dyn::{Dynamics, LinearInParameters, RneaMdotInput, UrdfDynamics};
use optctl_sim::auto::Auto;
use optctl_sim::{
    AdaptiveMethod, ClosedLoop, Dopri5, OdeSystem, PAPER_FIG3, PAPER_FIG4, Radau5, Rk4, Scenario,
    Tolerances,
};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: the allocator also runs while thread-locals are torn down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards every request unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// Calls per checked path after the warm-up.
const CALLS: usize = 200;

/// Collects the paths that allocate, so one run names all of them.
#[derive(Default)]
struct Audit(Vec<String>);

impl Audit {
    /// Warms `f` up (two calls), then counts the allocations of `CALLS` calls; `f` gets
    /// the call number (to vary the state).
    fn check(&mut self, name: &str, mut f: impl FnMut(usize)) {
        f(0);
        f(1);
        let before = allocations();
        for k in 0..CALLS {
            f(k);
        }
        let n = allocations() - before;
        if n > 0 {
            self.0
                .push(format!("{name}: {n} allocations in {CALLS} calls"));
        }
    }
    fn finish(self) {
        assert!(
            self.0.is_empty(),
            "allocating paths:\n  {}",
            self.0.join("\n  ")
        );
    }
}

fn panda() -> UrdfDynamics {
    UrdfDynamics::from_urdf_file(repo("fixtures/panda_arm.urdf")).expect("panda loads")
}

/// Deterministic pseudo-random states: `(q, qd, qdd, v, a)` per index.
struct States(Vec<[Vec<f64>; 5]>);

impl States {
    fn new(n: usize, count: usize) -> Self {
        let mut rng = SplitMix64::new(0x2545_f491_4f6c_dd1d);
        let mut v = || rng.vector(n, -2.0, 2.0);
        States((0..count).map(|_| [v(), v(), v(), v(), v()]).collect())
    }
    fn get(&self, k: usize) -> &[Vec<f64>; 5] {
        &self.0[k % self.0.len()]
    }

    /// State `k` as the operator's input `(q, qd, a, z)`.
    fn operator(&self, k: usize) -> RneaMdotInput<'_> {
        let s = self.get(k);
        RneaMdotInput {
            q: &s[0],
            qd: &s[1],
            a: &s[2],
            z: &s[3],
        }
    }
}

/// The weights `optctl bench` uses: `Q = diag(10 I, 1000 I)`, `R = 0.1 I` (T11 = I).
fn design(n: usize) -> optctl_core::Design {
    let q = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i == j, i < n) {
        (true, true) => 10.0,
        (true, false) => 1000.0,
        _ => 0.0,
    });
    synthesize(&q, &(DMatrix::identity(n, n) * 0.1), None).expect("design")
}

fn reference(s: &[Vec<f64>; 5]) -> RefSample {
    RefSample {
        q: s[0].iter().map(|x| x * 0.9).collect(),
        qd: s[3].clone(),
        qdd: s[4].clone(),
    }
}

#[test]
fn the_counter_sees_allocations() {
    let mut audit = Audit::default();
    audit.check("a Vec per call", |k| {
        std::hint::black_box(vec![k; 3]);
    });
    assert_eq!(audit.0.len(), 1, "{:?}", audit.0);
}

#[test]
fn dynamics_algorithms_do_not_allocate() {
    let mut dynamics = panda();
    let n = dynamics.dof();
    let st = States::new(n, 17);
    let tau: Vec<Vec<f64>> = (0..17)
        .map(|k| {
            let s = st.get(k);
            let (model, data) = dynamics.parts_mut();
            rnea(model, data, &s[0], &s[1], &s[2]).to_vec()
        })
        .collect();
    let mut audit = Audit::default();
    let (model, data) = dynamics.parts_mut();
    audit.check("algorithms::rnea", |k| {
        let s = st.get(k);
        rnea(model, data, &s[0], &s[1], &s[2]);
    });
    audit.check("algorithms::crba", |k| {
        crba(model, data, &st.get(k)[0]);
    });
    audit.check("algorithms::coriolis_matrix", |k| {
        let s = st.get(k);
        coriolis_matrix(model, data, &s[0], &s[1]);
    });
    audit.check("algorithms::gravity", |k| {
        gravity(model, data, &st.get(k)[0]);
    });
    audit.check("algorithms::mass_matrix_derivative", |k| {
        let s = st.get(k);
        mass_matrix_derivative(model, data, &s[0], &s[1]);
    });
    audit.check("algorithms::bias", |k| {
        let s = st.get(k);
        bias(model, data, &s[0], &s[1]);
    });
    audit.check("algorithms::rnea_mdot", |k| {
        let s = st.get(k);
        rnea_mdot(model, data, &s[0], &s[1], &s[2], &s[3]);
    });
    let adapted = [3, 10 * n - 1, 10 * n - 4, 25];
    let theta = [0.5, -0.1, 0.02, 0.3];
    let mut grad = [0.0; 4];
    let mut adapted_model = model.clone();
    audit.check("Model::set_param_values", |_| {
        adapted_model
            .set_param_values(&adapted, &theta)
            .expect("valid override");
    });
    audit.check("algorithms::RneaMdotAdjoint::new + adjoint", |k| {
        let pass = RneaMdotAdjoint::new(&adapted_model, data, &st.operator(k));
        pass.adjoint(&adapted, &mut grad).expect("valid columns");
    });
    audit.check("algorithms::forward_dynamics", |k| {
        let s = st.get(k);
        forward_dynamics(model, data, &s[0], &s[1], &tau[k % tau.len()]).expect("M > 0");
    });

    // The same through the Dynamics trait (what the laws and the simulator call).
    let mut m = DMatrix::zeros(n, n);
    let mut v = vec![0.0; n];
    audit.check("Dynamics::inverse_dynamics", |k| {
        let s = st.get(k);
        dynamics.inverse_dynamics(&s[0], &s[1], &s[2], &mut v);
    });
    audit.check("Dynamics::mass_matrix", |k| {
        dynamics.mass_matrix(&st.get(k)[0], &mut m);
    });
    audit.check("Dynamics::coriolis_matrix", |k| {
        let s = st.get(k);
        dynamics.coriolis_matrix(&s[0], &s[1], &mut m);
    });
    audit.check("Dynamics::gravity", |k| {
        dynamics.gravity(&st.get(k)[0], &mut v);
    });
    audit.check("Dynamics::mass_matrix_derivative", |k| {
        let s = st.get(k);
        dynamics.mass_matrix_derivative(&s[0], &s[1], &mut m);
    });
    audit.check("Dynamics::bias", |k| {
        let s = st.get(k);
        dynamics.bias(&s[0], &s[1], &mut v);
    });
    audit.check("Dynamics::inverse_dynamics_mdot", |k| {
        dynamics.inverse_dynamics_mdot(&st.operator(k), &mut v);
    });
    let last: Vec<usize> = (10 * (n - 1)..10 * n).collect();
    let mut grad_last = vec![0.0; last.len()];
    // The override is not physical: on a copy, so the other checks keep a valid model.
    let mut overridden = dynamics.clone();
    audit.check("LinearInParameters::set_param_values", |_| {
        overridden
            .set_param_values(&adapted, &theta)
            .expect("valid override");
    });
    audit.check(
        "LinearInParameters::inverse_dynamics_mdot_adjoint (last body)",
        |k| {
            dynamics
                .inverse_dynamics_mdot_adjoint(&st.operator(k), &last, &mut v, &mut grad_last)
                .expect("valid columns");
        },
    );
    audit.check(
        "LinearInParameters::inverse_dynamics_mdot_adjoint (scattered)",
        |k| {
            dynamics
                .inverse_dynamics_mdot_adjoint(&st.operator(k), &adapted, &mut v, &mut grad)
                .expect("valid columns");
        },
    );
    audit.check("Dynamics::forward_dynamics", |k| {
        let s = st.get(k);
        assert!(
            dynamics
                .forward_dynamics(&s[0], &s[1], &tau[k % tau.len()], &mut v)
                .is_ok()
        );
    });
    audit.finish();
}

#[test]
fn regressors_do_not_allocate() {
    let mut dynamics = panda();
    let n = dynamics.dof();
    let np = dynamics.num_params();
    let st = States::new(n, 13);
    let mut y = DMatrix::zeros(n, np);
    let mut audit = Audit::default();
    {
        let (model, data) = dynamics.parts_mut();
        audit.check("regressor::regressor_standard", |k| {
            let s = st.get(k);
            regressor_standard(model, data, &s[0], &s[1], &s[2], &mut y);
        });
        audit.check("regressor::regressor_slotine_li", |k| {
            let s = st.get(k);
            regressor_slotine_li(model, data, &s[0], &s[1], &s[3], &s[4], &mut y);
        });
        audit.check("regressor::regressor_paper", |k| {
            let s = st.get(k);
            regressor_paper(model, data, &s[0], &s[1], &s[3], &s[4], 1.0, &mut y);
        });
    }
    audit.check("LinearInParameters::regressor_standard", |k| {
        let s = st.get(k);
        dynamics.regressor_standard(&s[0], &s[1], &s[2], &mut y);
    });
    audit.check("LinearInParameters::regressor_slotine_li", |k| {
        let s = st.get(k);
        dynamics.regressor_slotine_li(&s[0], &s[1], &s[3], &s[4], &mut y);
    });
    audit.check("LinearInParameters::regressor_paper", |k| {
        let s = st.get(k);
        dynamics.regressor_paper(
            &RneaMdotInput {
                q: &s[0],
                qd: &s[1],
                a: &s[3],
                z: &s[4],
            },
            1.0,
            &mut y,
        );
    });
    audit.finish();
}

#[test]
fn control_laws_do_not_allocate() {
    let dynamics = panda();
    let n = dynamics.dof();
    let st = States::new(n, 11);
    let refs: Vec<RefSample> = (0..11).map(|k| reference(st.get(k))).collect();
    let d = design(n);
    assert_eq!(d.scalar_t11, Some(1.0));
    let mut tau = vec![0.0; n];
    let mut audit = Audit::default();

    let mut law = OptimalLaw::new(&d, dynamics.clone()).expect("optimal law");
    audit.check("OptimalLaw::torque (37)", |k| {
        let s = st.get(k);
        assert!(
            law.torque(
                &ControlInput::new(&s[0], &s[1], &refs[k % refs.len()]),
                &mut tau
            )
            .is_ok()
        );
    });
    let mut general = OptimalLaw::new(&d, dynamics.clone())
        .expect("optimal law")
        .force_general();
    audit.check("OptimalLaw::torque (36)", |k| {
        let s = st.get(k);
        assert!(
            general
                .torque(
                    &ControlInput::new(&s[0], &s[1], &refs[k % refs.len()]),
                    &mut tau
                )
                .is_ok()
        );
    });

    let last = dynamics.body_names().last().cloned().expect("a body");
    let mut adaptive = AdaptiveLaw::new(&d, dynamics.clone(), &[last], DMatrix::identity(10, 10))
        .expect("adaptive law");
    let np = dynamics.num_params();
    let thetahat = dynamics.params()[np - 10..].to_vec();
    let mut dth = vec![0.0; 10];
    audit.check("AdaptiveLaw via Controller::control", |k| {
        let s = st.get(k);
        assert!(
            adaptive
                .control(
                    &ControlInput::new(&s[0], &s[1], &refs[k % refs.len()])
                        .with_thetahat(&thetahat),
                    ControlOutput::new(&mut tau, &mut dth)
                )
                .is_ok()
        );
    });
    // Rotor armatures among the unknowns (indices p + c), mixed with inertial ones.
    let unknown = [
        "panda_joint2.armature",
        "panda_link7.m",
        "panda_joint7.armature",
    ];
    let mut geared = AdaptiveLaw::new(&d, dynamics.clone(), &unknown, DMatrix::identity(3, 3))
        .expect("adaptive law with armature");
    let thetahat = [0.1, dynamics.params()[np - 10], 0.05];
    let mut dth = vec![0.0; 3];
    audit.check("AdaptiveLaw with armature unknowns", |k| {
        let s = st.get(k);
        assert!(
            geared
                .control(
                    &ControlInput::new(&s[0], &s[1], &refs[k % refs.len()])
                        .with_thetahat(&thetahat),
                    ControlOutput::new(&mut tau, &mut dth)
                )
                .is_ok()
        );
    });
    audit.finish();
}

/// A Panda scenario with the optimal law (the adaptive one is the payload fixture).
const PANDA_OPTIMAL: &str = r#"
name = "panda-optimal"
duration = 1.0
[plant]
model = "urdf"
urdf = "panda_arm.urdf"
[controller]
law = "optimal"
[weights]
Q = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]
R = 0.1
[reference]
type = "sine"
offset = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
amplitude = [0.4, 0.3, 0.4, 0.3, 0.5, 0.4, 0.5]
freq_hz = [0.25, 0.2, 0.3, 0.25, 0.35, 0.3, 0.4]
[initial]
q = [0.1, -0.7, 0.1, -2.3, 0.1, 1.5, 0.8]
qd = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
"#;

fn closed_loop(text: &str, name: &str, base: &Path) -> (ClosedLoop, Vec<f64>) {
    let scenario = Scenario::parse(text, name).expect("scenario parses");
    let prep = scenario.prepare(base, name).expect("scenario prepares");
    (prep.closed_loop, prep.x0)
}

#[test]
fn closed_loop_and_integrator_steps_do_not_allocate() {
    let fixtures = repo("fixtures");
    let payload =
        std::fs::read_to_string(fixtures.join("panda-sine-payload.toml")).expect("fixture");
    let cases = [
        ("panda optimal", PANDA_OPTIMAL.to_string()),
        ("panda adaptive (panda-sine-payload)", payload.clone()),
        // Joint friction and rotor armature in the plant and (by default) the law's model;
        // in the adaptive case in the plant alone.
        (
            "panda optimal, friction and armature",
            PANDA_OPTIMAL.replace(
                "urdf = \"panda_arm.urdf\"",
                "urdf = \"panda_arm.urdf\"\nfriction = \"urdf\"\narmature = 0.1",
            ),
        ),
        (
            "panda adaptive, plant friction and armature",
            payload.replacen(
                "urdf = \"panda_arm.urdf\"",
                "urdf = \"panda_arm.urdf\"\nfriction = \"urdf\"\narmature = 0.1",
                1,
            ),
        ),
        // The armature adapted: plant armature, a controller model without it.
        (
            "panda adaptive, armature adapted",
            payload
                .replacen(
                    "urdf = \"panda_arm.urdf\"",
                    "urdf = \"panda_arm.urdf\"\narmature = 0.1",
                    1,
                )
                .replace(
                    "unknown = [\"panda_link7\"]",
                    "unknown = [\"panda_link7\", \"panda_joint1.armature\", \"panda_joint5.armature\"]",
                )
                .replace("50.0, 50.0]", "50.0, 50.0, 0.1, 0.1]")
                .replace("[controller.model]", "[controller.model]\narmature = 0.0"),
        ),
        ("paper Fig. 3", PAPER_FIG3.to_string()),
        ("paper Fig. 4", PAPER_FIG4.to_string()),
    ];
    let mut audit = Audit::default();
    for (name, text) in &cases {
        let (mut cl, x0) = closed_loop(text, name, &fixtures);
        let dim = cl.dim();
        let mut dx = vec![0.0; dim];
        let mut x = x0.clone();
        audit.check(&format!("{name}: ClosedLoop::deriv"), |k| {
            cl.deriv(1e-3 * k as f64, &x, &mut dx).expect("deriv");
        });
        let mut rk4 = Rk4::new(dim);
        let mut t = 0.0;
        audit.check(&format!("{name}: Rk4::step"), |_| {
            rk4.step(&mut cl, t, 1e-3, &mut x).expect("rk4 step");
            t += 1e-3;
        });
        let mut dopri = Dopri5::new(dim, Tolerances::default());
        let mut x = x0.clone();
        let mut t = 0.0;
        audit.check(&format!("{name}: Dopri5::adaptive_step"), |_| {
            dopri
                .adaptive_step(&mut cl, &mut t, &mut x, 1e3)
                .expect("dopri5 step");
        });
        let mut out = vec![0.0; dim];
        audit.check(&format!("{name}: Dopri5::interpolate"), |_| {
            dopri.interpolate(t, &mut out);
        });
        // Radau IIA: Jacobian, factorizations, Newton iterations and restarts; and the
        // automatic choice past its switch (the SO-100 case below is stiff).
        let mut radau = Radau5::new(dim, Tolerances::default());
        let mut x = x0.clone();
        let mut t = 0.0;
        audit.check(&format!("{name}: Radau5::adaptive_step"), |k| {
            if k % 3 == 0 {
                radau.reset();
            }
            radau
                .adaptive_step(&mut cl, &mut t, &mut x, 1e3)
                .expect("radau5 step");
        });
        audit.check(&format!("{name}: Radau5::interpolate"), |_| {
            radau.interpolate(t, &mut out);
        });
    }
    let so100 = std::fs::read_to_string(fixtures.join("so100-hold.toml")).expect("fixture");
    let (mut cl, x0) = closed_loop(&so100, "so100-hold.toml", &fixtures);
    let dim = cl.dim();
    let mut auto = Auto::new(dim, Tolerances::default());
    let mut x = x0.clone();
    let mut t = 0.0;
    while auto.switched_at.is_none() && t < 1.0 {
        auto.adaptive_step(&mut cl, &mut t, &mut x, 1e3)
            .expect("auto step");
    }
    audit.check(
        "so100 hold: Auto::adaptive_step (dopri5 and radau5)",
        |_| {
            auto.adaptive_step(&mut cl, &mut t, &mut x, 1e3)
                .expect("auto step");
        },
    );
    assert!(auto.switched_at.is_some(), "the SO-100 hold is stiff");
    let mut a2 = Auto::new(dim, Tolerances::default());
    let mut x = x0.clone();
    let mut t = 0.0;
    audit.check("so100 hold: Auto::adaptive_step (from the start)", |_| {
        a2.adaptive_step(&mut cl, &mut t, &mut x, 1e3)
            .expect("auto step");
    });
    audit.finish();
}

#[test]
fn perturbed_control_samples_do_not_allocate() {
    // Sensor noise, an encoder with differenced velocity, a delay and band-limited
    // disturbance noise: every sample of the held controller.
    let mut cases = Vec::new();
    for (noise, disturbance) in [
        (
            "q_std = 0.001\nqd_std = 0.01",
            "type = \"noise\"\nstd = 2.0\nbandwidth_hz = 5.0",
        ),
        (
            "q_quantum = 1e-4\nvelocity_filter_hz = 50.0",
            "type = \"sine\"\namplitude = 1.0\nfreq_hz = 2.0",
        ),
    ] {
        cases.push(format!(
            "{PAPER_FIG4}\ncontrol_rate = 500.0\ndelay_steps = 2\n[noise]\n{noise}\n\
             [disturbance]\n{disturbance}\n"
        ));
    }
    let mut audit = Audit::default();
    for (i, text) in cases.iter().enumerate() {
        let (mut cl, x0) = closed_loop(text, "perturbed", Path::new("."));
        let x = x0.clone();
        audit.check(
            &format!("perturbed case {i}: ClosedLoop::sample_controller"),
            |k| {
                cl.sample_controller(2e-3 * k as f64, &x).expect("sample");
            },
        );
    }
    audit.finish();
}
