//! Link placements against Pinocchio's `framesForwardKinematics` (`data.oMf` of every BODY
//! frame), fixtures/pinocchio/fk/*.json from scripts/pinocchio_fk.py: independent mimic
//! mode at every state, and the coupled model at the states whose mimic joints follow
//! their sources. Also: `link_poses` allocates nothing.

use optctl_dyn::forward_kinematics::{LinkFrames, LinkPoses, link_poses};
use optctl_dyn::{Data, MimicMode, Model, UrdfOptions};
use serde_json::Value;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::PathBuf;

struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Largest deviation from Pinocchio over every link of every selected state; also checks
/// that the link sets agree.
fn max_error(fixture: &str, mode: MimicMode) -> (f64, usize) {
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(root().join(fixture)).unwrap()).unwrap();
    let urdf = root().join(doc["urdf"].as_str().unwrap());
    let model = Model::from_urdf_file_with(&urdf, &UrdfOptions::default().mimic(mode)).unwrap();
    let frames = LinkFrames::from_urdf_file(&model, &urdf).unwrap();
    let mut data = Data::new(&model);
    let mut poses = LinkPoses::new(&frames);
    let (mut worst, mut compared) = (0.0f64, 0);
    for state in doc["states"].as_array().unwrap() {
        if mode == MimicMode::Coupled && !state["coupled"].as_bool().unwrap() {
            continue;
        }
        let qmap = state["q"].as_object().unwrap();
        let q: Vec<f64> = model
            .joint_names()
            .iter()
            .map(|n| qmap[n].as_f64().unwrap())
            .collect();
        let links = state["links"].as_object().unwrap();
        assert_eq!(links.len(), frames.len(), "{fixture}: link count");
        let x = link_poses(&model, &frames, &mut data, &mut poses, &q);
        for (name, want) in links {
            let k = frames
                .index(name)
                .unwrap_or_else(|| panic!("{fixture}: {name}"));
            let want: Vec<f64> = want
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            for r in 0..3 {
                for c in 0..3 {
                    worst = worst.max((x[k].rot[(r, c)] - want[3 * r + c]).abs());
                }
                worst = worst.max((x[k].trans[r] - want[9 + r]).abs());
            }
        }
        compared += 1;
    }
    (worst, compared)
}

#[test]
fn matches_pinocchio_frames_forward_kinematics() {
    for f in ["panda_arm", "ur5_robot", "branched_mixed", "panda_corpus"] {
        let (err, n) = max_error(
            &format!("fixtures/pinocchio/fk/{f}.json"),
            MimicMode::Independent,
        );
        assert!(n >= 6, "{f}: {n} states");
        assert!(err < 1e-12, "{f}: max deviation {err:e}");
    }
}

#[test]
fn coupled_mimic_model_places_followers() {
    let (err, n) = max_error(
        "fixtures/pinocchio/fk/panda_corpus.json",
        MimicMode::Coupled,
    );
    assert_eq!(n, 2);
    assert!(err < 1e-12, "max deviation {err:e}");
}

#[test]
fn link_poses_allocate_nothing() {
    let urdf = root().join("fixtures/urdf-extra/branched_mixed.urdf");
    let model = Model::from_urdf_file(&urdf).unwrap();
    let frames = LinkFrames::from_urdf_file(&model, &urdf).unwrap();
    let mut data = Data::new(&model);
    let mut poses = LinkPoses::new(&frames);
    let q = vec![0.3; model.dof()];
    let before = ALLOCS.with(|c| c.get());
    let x = link_poses(&model, &frames, &mut data, &mut poses, &q);
    let z = x[frames.len() - 1].trans.z;
    assert_eq!(ALLOCS.with(|c| c.get()) - before, 0);
    assert!(z.is_finite());
}

#[test]
fn a_urdf_of_another_model_is_an_error() {
    let model = Model::from_urdf_file(root().join("fixtures/panda_arm.urdf")).unwrap();
    let err = LinkFrames::from_urdf_file(&model, root().join("fixtures/ur5_robot.urdf"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("ur5_robot.urdf"), "{err}");
}
