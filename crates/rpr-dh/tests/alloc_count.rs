//! The shared counting allocator counts this thread's allocations, and only those.

#[global_allocator]
static ALLOC: rpr_dh::alloc_count::CountingAlloc = rpr_dh::alloc_count::CountingAlloc;

use rpr_dh::alloc_count::count;

#[test]
fn counts_allocations_and_reallocations_of_this_thread() {
    let (v, n) = count(|| vec![0u8; 16]);
    assert_eq!(n, 1);
    let (_, n) = count(|| {
        let mut v = v;
        v.reserve(1 << 20);
        v
    });
    assert_eq!(n, 1, "a reallocation counts");
    let (_, n) = count(|| std::hint::black_box(3.0f64).sqrt());
    assert_eq!(n, 0);
    // Another thread's allocations are not ours (spawning itself allocates here).
    let handle = std::thread::spawn(|| (0..100).map(|i| vec![i; 4]).collect::<Vec<_>>());
    let (_, n) = count(|| std::hint::black_box(1 + 1));
    assert_eq!(n, 0);
    assert_eq!(handle.join().unwrap().len(), 100);
}
