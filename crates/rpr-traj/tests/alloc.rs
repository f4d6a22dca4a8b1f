//! The sampling hot path allocates nothing: after `Sampler::new`, producing every sample of
//! the pick-and-place motion (IK, Jacobian, Jdot, RNEA) and of the circle makes no heap
//! allocation. rpr-dh's counting global allocator (per thread) proves it.

use rpr_dh::Robot;
use rpr_traj::{Sampler, Scenario};

#[global_allocator]
static ALLOC: rpr_dh::alloc_count::CountingAlloc = rpr_dh::alloc_count::CountingAlloc;

fn count_while(f: impl FnOnce()) -> usize {
    rpr_dh::alloc_count::count(f).1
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
