//! Memory of a sweep run without a log (issue target: at most 1 MB per run): a counting
//! global allocator tracks the live heap bytes of the calling thread, and the peak growth
//! while `Engine::row` builds, simulates and reduces one Panda run is the memory the run
//! holds. The same counter sees a kept log: the peak of a run with its full log grows
//! with the duration, that of a sweep row does not.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;

use optctl_sim::sweep::{Engine, Sweep};

struct Counting;

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn add(bytes: isize) {
    // `try_with`: the allocator also runs while thread-locals are torn down.
    let _ = LIVE.try_with(|l| {
        let v = l.get() + bytes;
        l.set(v);
        let _ = PEAK.try_with(|p| p.set(p.get().max(v)));
    });
}

// SAFETY: forwards every request unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        add(layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        add(layout.size() as isize);
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        add(new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        add(-(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The value of `f` and the peak growth of this thread's live heap bytes while it ran.
fn peak_growth<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(before));
    let out = f();
    let peak = PEAK.with(Cell::get);
    (out, (peak - before).max(0) as usize)
}

/// The Panda of fixtures/panda-sine-payload.toml, `duration` seconds logged at 1 kHz, the
/// plant's payload varied, under the adaptive and the optimal law.
fn panda_sweep(duration: f64) -> Engine {
    let text = format!(
        r#"
sampling = "grid"
laws = ["adaptive", "optimal"]
keep = "none"
[[vary]]
key = "plant.payload[0].mass"
values = [2.5]
[base]
duration = {duration}
log_rate = 1000.0
[base.plant]
model = "urdf"
urdf = "panda_arm.urdf"
payload = [{{ body = "panda_link7", mass = 2.0, com = [0.0, 0.0, 0.2] }}]
[base.controller]
law = "adaptive"
unknown = ["panda_link7"]
k_theta = [0.5, 5.0, 5.0, 5.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0]
[base.weights]
Q = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]
R = 0.1
[base.reference]
type = "sine"
offset = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
amplitude = [0.4, 0.3, 0.4, 0.3, 0.5, 0.4, 0.5]
freq_hz = [0.25, 0.2, 0.3, 0.25, 0.35, 0.3, 0.4]
[base.initial]
q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
[base.integrator]
method = "dopri5"
rtol = 1e-6
atol = 1e-9
"#
    );
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"));
    Engine::new(Sweep::parse(&text, "sweep_memory.toml", dir).unwrap())
}

#[test]
fn a_sweep_run_without_log_holds_at_most_1_mb() {
    let (short, long) = (panda_sweep(0.2), panda_sweep(0.4));
    for law in 0..2 {
        let (row_s, peak_s) = peak_growth(|| short.row(0, law));
        let (row_l, peak_l) = peak_growth(|| long.row(0, law));
        for r in [&row_s, &row_l] {
            assert!(r.reason.is_empty(), "{}: {}", r.law, r.reason);
            assert!(r.metrics.rms_tracking_error.is_finite(), "{r:?}");
        }
        // The same closed loop with its full log, 200 more samples of 1 kHz in the longer.
        let (_, log_s) = peak_growth(|| short.rerun_with_log(0, law).unwrap());
        let (_, log_l) = peak_growth(|| long.rerun_with_log(0, law).unwrap());
        eprintln!(
            "{}: peak heap growth of a row {peak_s} B (0.2 s), {peak_l} B (0.4 s); with the \
             log {log_s} B, {log_l} B",
            row_s.law
        );
        assert!(peak_l <= 1 << 20, "{}: {peak_l} B", row_l.law);
        // The counter sees a log: 200 samples of q, qd, q_r, tau, u (7 joints each).
        assert!(log_l >= log_s + 200 * 5 * 7 * 8, "{log_s} -> {log_l}");
        // A row's memory does not grow with the run: no log hides in it.
        assert!(peak_l.abs_diff(peak_s) < 16 << 10, "{peak_s} -> {peak_l}");
    }
}
