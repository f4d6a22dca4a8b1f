//! The sampling hot path allocates nothing: after `Sampler::new`, producing every sample of
//! the pick-and-place motion (IK, Jacobian, Jdot, RNEA) and of the circle makes no heap
//! allocation. A counting global allocator proves it.
#![allow(unsafe_code)] // the GlobalAlloc impl below

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use rpr_dh::Robot;
use rpr_traj::{Sampler, Scenario};

struct Counting;

thread_local! {
    // Counted per thread: the test harness's own threads may allocate while a test runs.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count_while(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn sampling_allocates_nothing() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenarios");
    // One test function, so no other test thread allocates while counting.
    for file in ["pick-place.toml", "ik-circle.toml", "fk-sweep.toml"] {
        let s = Scenario::from_file(root.join(file)).unwrap();
        let robot: &Robot = &s.robot;
        let mut traj = s.trajectory.clone();
        traj.dt = 1e-4; // 10^4 to 2 * 10^4 samples
        let mut sampler = Sampler::new(robot, &traj).unwrap();
        let expected = sampler.len();
        let mut n = 0usize;
        let mut checksum = 0.0;
        let allocations = count_while(|| {
            while let Some(sample) = sampler.next_sample() {
                let sample = sample.unwrap();
                checksum += sample.tau[0];
                n += 1;
            }
        });
        assert_eq!(n, expected);
        assert!(checksum.is_finite());
        assert_eq!(allocations, 0, "{file}: {allocations} allocations while sampling {n} samples");
    }
}
