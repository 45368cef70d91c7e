//! Issue 3's memory bound: a decomposition holds no more than a few copies of the input points
//! at any time. A counting allocator measures the heap the decomposition adds at its peak.

mod support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use boxgrasp::decomposition::{DecomposeParams, decompose};
use support::shapes;

struct Counting;
static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let now = IN_USE.fetch_add(layout.size(), Relaxed) + layout.size();
        PEAK.fetch_max(now, Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        IN_USE.fetch_sub(layout.size(), Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn decomposition_holds_a_few_copies_of_the_points() {
    // The only test of this binary, so no other test allocates meanwhile.
    let points = shapes::pot_with_handle(300_000, 3);
    let input = std::mem::size_of_val(points.as_slice());
    for params in [DecomposeParams::default(), DecomposeParams::paper()] {
        let before = IN_USE.load(Relaxed);
        PEAK.store(before, Relaxed);
        let decomposition = decompose(&points, &params).unwrap();
        assert!(decomposition.leaves.len() >= 2, "the pot splits");
        let extra = (PEAK.load(Relaxed) - before) as f64 / input as f64;
        // Measured 1.7-2.7 (it depends on which nodes the two threads hold at once); the cut
        // search's old row buffers alone made 5.5.
        assert!(
            extra < 3.5,
            "{params:?}: the decomposition's peak heap is {extra:.2} x the points"
        );
    }
}
