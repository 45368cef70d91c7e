//! The memory bounds, measured by a counting allocator over the whole process: the heap a
//! decomposition or a whole run adds at its peak. The allocator counts every thread, so this
//! binary holds only these tests, and they take turns (`ONE_AT_A_TIME`).

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
mod support;

use std::sync::Mutex;

use boxgrasp::decomposition::{DecomposeParams, check_decomposition, decompose};
use boxgrasp::input::{LoadOptions, Units, UpAxis, builtin, load};
use boxgrasp::math::{Quat, Vec3};
use counting_allocator::peak_extra_heap;
use support::scratch::scratch_dir;
use support::shapes;

/// Held by each test for its whole run, so no other test allocates meanwhile.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Issue 3's memory bound: a decomposition holds no more than a few copies of the input points
/// at any time. A counting allocator measures the heap the decomposition adds at its peak.
#[test]
fn decomposition_holds_a_few_copies_of_the_points() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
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

/// `triangles` as a binary STL file.
fn binary_stl(vertices: &[Vec3], triangles: &[[u32; 3]]) -> Vec<u8> {
    let mut bytes = vec![0u8; 80];
    bytes.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        bytes.extend([0f32; 3].iter().flat_map(|c| c.to_le_bytes()));
        for &i in t {
            let v = vertices[i as usize];
            bytes.extend([v.x, v.y, v.z].iter().flat_map(|&c| (c as f32).to_le_bytes()));
        }
        bytes.extend([0u8; 2]);
    }
    bytes
}

/// Issue 15's memory goal, as a test that can fail: what `boxgrasp decompose MESH --sample
/// 1000000 --up auto` does in the library (read the mesh, sample it, find the resting pose from
/// the cloud's hull, decompose with the defaults on two threads) holds at its peak less than 3x
/// "the points", which here means the sampled cloud's own bytes: N * 3 * 8 (N = 1 000 000 f64
/// points, 24 MB). A counting allocator measures the heap from before the file is read, so the
/// points themselves are one of the three.
///
/// This is the heap; the CLI's peak RSS is higher by the binary and by what glibc keeps of
/// freed blocks (BENCHMARKS.md, "The resting pose of a large cloud", gives both, for 1M and
/// 5M points).
#[test]
fn decompose_of_a_million_samples_with_up_auto_peaks_under_three_times_the_points() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    // The built-in mug, turned off its base so the resting pose has to be found, as a file.
    let mug = builtin("mug").unwrap();
    let turn = Quat::from_axis_angle(Vec3::new(1.0, 0.4, -0.3).normalize(), 1.1);
    let vertices: Vec<Vec3> = mug.vertices.iter().map(|v| turn * *v).collect();
    let dir = scratch_dir("memory");
    let path = dir.join("mug.stl");
    std::fs::write(&path, binary_stl(&vertices, &mug.triangles)).unwrap();
    drop((mug, vertices));

    let n = 1_000_000;
    let points_bytes = (n * 3 * std::mem::size_of::<f64>()) as f64;
    let options = LoadOptions {
        units: Some(Units::Metres),
        up: UpAxis::Auto,
        sample_points: Some(n),
        ..LoadOptions::default()
    };
    // Two threads, as on the machines measured (each thread adds its own search buffers).
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let source = path.to_str().unwrap().to_string();
    let (peak, (object, decomposition)) = pool.install(|| {
        peak_extra_heap(|| {
            let (load_peak, object) = peak_extra_heap(|| load(&source, &options).unwrap().object);
            let (decomposition_peak, decomposition) =
                peak_extra_heap(|| decompose(&object.points, &DecomposeParams::default()).unwrap());
            println!("load {load_peak} decomposition {decomposition_peak}");
            (object, decomposition)
        })
    });
    std::fs::remove_dir_all(&dir).unwrap();

    assert_eq!(object.points.len(), n);
    // The resting pose was found: the mug's base axis, turned, is the object's up again.
    let base_up = turn * Vec3::Z;
    assert!(
        object.up.dot(Vec3::Z) > 0.999 || object.up.dot(base_up) > 0.999,
        "the resting pose: up {:?}",
        object.up
    );
    assert!(decomposition.leaves.len() >= 2, "the mug splits");
    check_decomposition(&object.points, &decomposition, 1e-9).unwrap();
    let ratio = peak as f64 / points_bytes;
    println!("peak heap {:.1} MB = {ratio:.2} x the points ({n} x 3 x 8 bytes)", peak as f64 / 1e6);
    // Measured 2.59-2.63: the points (1), the root split's points in the box frame (1), the
    // cut search on two threads (0.3) and the index lists. It was 3.10 before the cut search
    // gathered its rows in batches and kept one byte per point for the bucket.
    assert!(ratio < 3.0, "the whole run peaks at {ratio:.2} x the points' {points_bytes} bytes");
}
