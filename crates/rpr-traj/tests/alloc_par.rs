//! The parallel sampler allocates per call and per block (rayon's bookkeeping), never per
//! sample: ten times the samples cost at most one allocation per chunk more, counted on
//! the calling thread and on every thread of the pool that does the work (rpr-dh's
//! per-thread counting allocator, summed over the pool's threads).

use rpr_dh::alloc_count::{CountingAlloc, allocations};
use rpr_traj::{SAMPLE_CHUNK, Sampler, Scenario};

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

#[test]
fn parallel_sampling_allocates_per_block_not_per_sample() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenarios");
    let s = Scenario::from_file(root.join("pick-place.toml")).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    // Allocations so far on every thread of the pool (the broadcast's own are made outside
    // the workers' reads) and on this one.
    let workers = || -> usize { pool.broadcast(|_| allocations()).iter().sum() };
    // The counter works on the workers.
    let before = workers();
    pool.broadcast(|_| std::hint::black_box(vec![0u8; 1]));
    assert_eq!(workers() - before, 2, "counting on the pool's threads");
    let mut runs = Vec::new();
    for dt in [1e-4, 1e-5] {
        let mut traj = s.trajectory.clone();
        traj.dt = dt; // 2 10^4 and 2 10^5 samples
        let sampler = Sampler::new(&s.robot, &traj).unwrap();
        let expected = sampler.len();
        let (mut n, mut checksum) = (0usize, 0.0);
        let pool_before = workers();
        let here_before = allocations();
        let report = pool.install(|| {
            sampler.for_each_par(|s| {
                checksum += s.tau[0];
                n += 1;
            })
        });
        let here = allocations() - here_before;
        let total = workers() - pool_before + here;
        assert!(report.unwrap().is_clean() && checksum.is_finite());
        assert_eq!(n, expected);
        runs.push((n, total));
    }
    let ((n1, a1), (n2, a2)) = (runs[0], runs[1]);
    let extra_chunks = (n2 - n1) / SAMPLE_CHUNK;
    assert!(
        a2 < a1 + extra_chunks,
        "{a1} allocations for {n1} samples, {a2} for {n2}: more than one per extra chunk ({extra_chunks})"
    );
    // The set-up (evaluators and buffers of the blocks in flight) is far below one per sample.
    assert!(a1 < n1 / 10, "{a1} allocations for {n1} samples");
    eprintln!("allocations: {a1} for {n1} samples, {a2} for {n2}");
}
