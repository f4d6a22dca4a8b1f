//! The parallel sampler allocates per call and per block (rayon's bookkeeping), never per
//! sample: ten times the samples cost at most one allocation per chunk more, counted on
//! the calling thread and on every thread of the pool that does the work.
#![allow(unsafe_code)] // the GlobalAlloc impl below

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use rpr_traj::{SAMPLE_CHUNK, Sampler, Scenario};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the test's thread and its pool's workers count: libtest's own threads may
    // allocate while a test runs.
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTED.with(Cell::get) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn parallel_sampling_allocates_per_block_not_per_sample() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenarios");
    let s = Scenario::from_file(root.join("pick-place.toml")).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .start_handler(|_| COUNTED.with(|c| c.set(true)))
        .build()
        .unwrap();
    // Make sure the workers have started (and set their flag) before counting.
    pool.broadcast(|_| ());
    COUNTED.with(|c| c.set(true));
    let mut runs = Vec::new();
    for dt in [1e-4, 1e-5] {
        let mut traj = s.trajectory.clone();
        traj.dt = dt; // 2 10^4 and 2 10^5 samples
        let sampler = Sampler::new(&s.robot, &traj).unwrap();
        let expected = sampler.len();
        let (mut n, mut checksum) = (0usize, 0.0);
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let report = pool.install(|| {
            sampler.for_each_par(|s| {
                checksum += s.tau[0];
                n += 1;
            })
        });
        let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert!(report.unwrap().is_clean() && checksum.is_finite());
        assert_eq!(n, expected);
        runs.push((n, allocations));
    }
    COUNTED.with(|c| c.set(false));
    let ((n1, a1), (n2, a2)) = (runs[0], runs[1]);
    let extra_chunks = (n2 - n1) / SAMPLE_CHUNK;
    assert!(
        a2 < a1 + extra_chunks,
        "{a1} allocations for {n1} samples, {a2} for {n2}: more than one per extra chunk ({extra_chunks})"
    );
    // The set-up (evaluators and buffers of one block) is far below one per sample too.
    assert!(a1 < n1 / 10, "{a1} allocations for {n1} samples");
    eprintln!("allocations: {a1} for {n1} samples, {a2} for {n2}");
}
