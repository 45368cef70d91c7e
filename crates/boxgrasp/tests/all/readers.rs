//! Every reader on the real files: the shared kettle in every format, and the PaCMan scans.

use std::path::PathBuf;

use boxgrasp::input::{self, LoadOptions, Units, UpAxis};

use crate::support::shared_data;
use shared_data::shared_data as data_dir;

/// The kettle's sum of x over its vertices, millimetres (formats/README.md).
const KETTLE_SUM_X_MM: f64 = -189816.6459961161;

#[test]
fn every_format_reads_the_same_kettle() {
    let Some(dir) = data_dir("formats") else { return };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e != "md"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 12, "{files:?}");
    for path in files {
        let source = path.to_str().unwrap();
        let loaded = input::load(source, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{source}: {e}"));
        let object = &loaded.object;
        assert_eq!(object.points.len(), 8041, "{source}");
        assert_eq!(loaded.dropped_non_finite, 0, "{source}");
        assert_eq!(loaded.read_from.name(), path.extension().unwrap(), "{source}");
        let sum_x_mm: f64 = object.points.iter().map(|p| p.x * 1000.0).sum();
        // Text formats keep 6 to 9 significant digits: 1e-6 relative over 8041 points.
        assert!(
            (sum_x_mm - KETTLE_SUM_X_MM).abs() < 0.05,
            "{source}: sum of x {sum_x_mm} mm, expected {KETTLE_SUM_X_MM}"
        );
        let shl = path.extension().unwrap() == "shl";
        assert_eq!(loaded.units_assumed, if shl { Units::Metres } else { Units::Millimetres });
        assert_eq!(loaded.units_guessed, !shl, "{source}");
        let meshes = ["obj", "stl"].contains(&path.extension().unwrap().to_str().unwrap())
            || (path.extension().unwrap() == "ply" && !source.contains("points"));
        let triangles = object.mesh.as_ref().map_or(0, |m| m.triangles.len());
        assert_eq!(triangles, if meshes { 15000 } else { 0 }, "{source}");
        let (lo, hi) = object.bounds();
        assert!((hi.z - lo.z - 0.2494921).abs() < 1e-5, "{source}: height {}", hi.z - lo.z);
    }
}

#[test]
fn binary_and_ascii_ply_agree_exactly() {
    let Some(dir) = data_dir("formats") else { return };
    let read = |name: &str| {
        input::load(dir.join(name).to_str().unwrap(), &LoadOptions::default()).unwrap().object
    };
    let le = read("kettle_binary_le.ply");
    let be = read("kettle_binary_be.ply");
    assert_eq!(le.points, be.points);
    assert_eq!(le.mesh, be.mesh);
    let compressed = read("kettle_binary_compressed.pcd");
    let binary = read("kettle_binary.pcd");
    assert_eq!(compressed.points, binary.points);
}

#[test]
fn every_pacman_scan_reads() {
    let Some(dir) = data_dir("pacman/laser") else { return };
    let mut stack = vec![dir];
    let mut count = 0;
    while let Some(folder) = stack.pop() {
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            if !["ply", "stl", "pcd"].contains(&extension) {
                continue;
            }
            let source = path.to_str().unwrap();
            let options = LoadOptions { up: UpAxis::Auto, ..LoadOptions::default() };
            let loaded = input::load(source, &options).unwrap_or_else(|e| panic!("{e}"));
            let object = &loaded.object;
            assert!(object.points.len() > 1000, "{source}: {} points", object.points.len());
            assert_eq!(loaded.units_assumed, Units::Millimetres, "{source}");
            let (lo, hi) = object.bounds();
            let size = (hi - lo).max_element();
            assert!(size > 0.02 && size < 0.6, "{source}: {size} m across");
            assert!((object.up.length() - 1.0).abs() < 1e-9);
            let lowest =
                object.points.iter().map(|p| p.dot(object.up)).fold(f64::INFINITY, f64::min);
            assert!((lowest - object.support_height_m).abs() < 1e-9 * size.max(1.0));
            if extension != "pcd" {
                assert!(object.mesh.is_some(), "{source} has faces");
            }
            count += 1;
        }
    }
    assert_eq!(count, 87, "PLY, STL and PCD files under pacman/laser");
}

/// The scanned ceramic mug lies upside down in the scanner's frame: its opening faces -y (the
/// surface under the centre of mass is 9 cm below that hull facet), its base +y. `--up auto`
/// must stand it on its base, not on its rim or its handle side.
#[test]
fn auto_up_stands_the_scanned_mug_on_its_base() {
    let Some(dir) = data_dir("pacman/laser/9_Mug/9_a_Ceramic_mugs") else { return };
    let options = LoadOptions { up: UpAxis::Auto, ..LoadOptions::default() };
    for extension in ["ply", "stl", "pcd"] {
        let path = dir.join(format!("cyl_w_closed_handle.{extension}"));
        let loaded = input::load(path.to_str().unwrap(), &options).unwrap();
        let up = loaded.object.up;
        assert!(up.y < -0.999, "{extension}: up {up:?}");
    }
}
