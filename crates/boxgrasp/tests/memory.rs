//! Issue 3's memory bound: a decomposition holds no more than a few copies of the input points
//! at any time. A counting allocator measures the heap the decomposition adds at its peak.

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
mod support;

use boxgrasp::decomposition::{DecomposeParams, decompose};
use counting_allocator::peak_extra_heap;
use support::shapes;

#[test]
fn decomposition_holds_a_few_copies_of_the_points() {
    // The only test of this binary, so no other test allocates meanwhile.
    let points = shapes::pot_with_handle(300_000, 3);
    let input = std::mem::size_of_val(points.as_slice());
    // Two threads, as on the machines measured: every thread adds its own search buffers
    // (about 1 MB), which a many-core machine would count against the points.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    for params in [DecomposeParams::default(), DecomposeParams::paper()] {
        let (extra, decomposition) =
            pool.install(|| peak_extra_heap(|| decompose(&points, &params).unwrap()));
        assert!(decomposition.leaves.len() >= 2, "the pot splits");
        let extra = extra as f64 / input as f64;
        // Measured 1.7-2.7 (it depends on which nodes the two threads hold at once); the cut
        // search's old row buffers alone made 5.5.
        assert!(
            extra < 3.5,
            "{params:?}: the decomposition's peak heap is {extra:.2} x the points"
        );
    }
}
