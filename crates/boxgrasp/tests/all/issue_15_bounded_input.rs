//! Issue 15 part 2, first bullet: no read without a bound. Paths that are not regular files are
//! refused before they are opened, a file is read only up to its size, the LZF block of a PCD
//! is bounded by the header's own counts, a file claiming (or holding) more points than
//! `max_points` is refused before decoding, and a text line longer than 64 KiB is an error
//! naming the line. Every hostile input is made here, small.

use crate::support::scratch::scratch_dir;
use std::path::{Path, PathBuf};

use boxgrasp::input::{self, DEFAULT_MAX_LINE_BYTES, DEFAULT_MAX_POINTS, LoadOptions};

/// A fresh folder for this test run.
fn dir() -> PathBuf {
    scratch_dir("bounded-input")
}

/// Write `bytes` to a file named `name` in this run's folder.
fn file(name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir().join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Load `path` with `options` on another thread, failing (not hanging) after 20 s; expect a
/// one-line error naming the file and containing every one of `expected`.
fn error_with(path: &Path, options: &LoadOptions, expected: &[&str]) -> String {
    let source = path.to_str().unwrap().to_string();
    let (send, receive) = std::sync::mpsc::channel();
    let (thread_source, options) = (source.clone(), options.clone());
    std::thread::spawn(move || {
        let result = input::load(&thread_source, &options).map(|l| l.object.points.len());
        let _ = send.send(result.map_err(|e| e.to_string()));
    });
    let message = match receive.recv_timeout(std::time::Duration::from_secs(20)) {
        Ok(Ok(points)) => panic!("{source}: read {points} points, expected an error"),
        Ok(Err(message)) => message,
        Err(_) => panic!("{source}: no answer after 20 s (blocked reading?)"),
    };
    assert!(!message.contains('\n'), "more than one line: {message}");
    assert!(message.starts_with(&source), "does not start with the file: {message}");
    for e in expected {
        assert!(message.contains(e), "expected `{e}` in: {message}");
    }
    message
}

fn error(path: &Path, expected: &[&str]) -> String {
    error_with(path, &LoadOptions::default(), expected)
}

fn limit(max_points: u64) -> LoadOptions {
    LoadOptions { max_points, ..LoadOptions::default() }
}

const TETRA: [[f32; 3]; 4] = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];

fn tetra_bytes() -> Vec<u8> {
    TETRA.iter().flatten().flat_map(|c| c.to_le_bytes()).collect()
}

fn tetra_text() -> String {
    TETRA.iter().map(|p| format!("{} {} {}\n", p[0], p[1], p[2])).collect()
}

fn pcd_header(points: u64, data: &str) -> String {
    format!(
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n\
         WIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n"
    )
}

fn ply_header(format: &str, vertices: u64) -> String {
    format!(
        "ply\nformat {format} 1.0\nelement vertex {vertices}\nproperty float x\n\
         property float y\nproperty float z\nend_header\n"
    )
}

/// A binary STL of `triangles` copies of one triangle of the tetrahedron.
fn binary_stl(triangles: u32) -> Vec<u8> {
    let mut bytes = vec![0u8; 80];
    bytes.extend_from_slice(&triangles.to_le_bytes());
    for k in 0..triangles {
        bytes.extend_from_slice(&[0u8; 12]); // normal
        for corner in [0, 1 + (k as usize % 3), 1 + ((k as usize + 1) % 3)] {
            bytes.extend(TETRA[corner].iter().flat_map(|c| c.to_le_bytes()));
        }
        bytes.extend_from_slice(&[0u8; 2]);
    }
    bytes
}

fn ascii_stl(triangles: usize) -> String {
    let mut text = String::from("solid t\n");
    for k in 0..triangles {
        text += "facet normal 0 0 1\nouter loop\n";
        for corner in [0, 1 + (k % 3), 1 + ((k + 1) % 3)] {
            let p = TETRA[corner];
            text += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
        }
        text += "endloop\nendfacet\n";
    }
    text + "endsolid t\n"
}

#[test]
fn folders_are_refused_by_name() {
    let folder = dir().join("folder.ply");
    std::fs::create_dir_all(&folder).unwrap();
    error(&folder, &["a folder, not a regular file"]);
}

#[cfg(unix)]
#[test]
fn devices_fifos_and_sockets_are_refused_without_being_opened() {
    // `/dev/zero` would grow without end, under its own name or any other.
    error(Path::new("/dev/zero"), &["a character device, not a regular file"]);
    let zero = dir().join("zero.ply");
    let _ = std::fs::remove_file(&zero);
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    error(&zero, &["a character device"]);
    // A FIFO with no writer: opening it for reading would block for ever.
    let fifo = dir().join("pipe.xyz");
    let _ = std::fs::remove_file(&fifo);
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success(), "mkfifo failed");
    error(&fifo, &["a FIFO (named pipe), not a regular file"]);
    let linked_fifo = dir().join("linked_pipe.pcd");
    let _ = std::fs::remove_file(&linked_fifo);
    std::os::unix::fs::symlink(&fifo, &linked_fifo).unwrap();
    error(&linked_fifo, &["a FIFO"]);
    let socket = dir().join("socket.stl");
    let _ = std::fs::remove_file(&socket);
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    error(&socket, &["a socket, not a regular file"]);
}

/// `/proc` files report a size of 0 and then hold bytes: the same as a file that grows while
/// it is read, which is refused rather than followed.
#[cfg(target_os = "linux")]
#[test]
fn a_file_that_grows_while_read_is_refused() {
    let growing = dir().join("growing.xyz");
    let _ = std::fs::remove_file(&growing);
    std::os::unix::fs::symlink("/proc/self/status", &growing).unwrap();
    error(&growing, &["grew past its size of 0 bytes"]);
}

#[test]
fn pcd_lzf_output_is_bounded_by_the_header_counts() {
    let compressed = |points: u64, compressed_len: u32, uncompressed_len: u32, payload: &[u8]| {
        let mut bytes = pcd_header(points, "binary_compressed").into_bytes();
        bytes.extend_from_slice(&compressed_len.to_le_bytes());
        bytes.extend_from_slice(&uncompressed_len.to_le_bytes());
        bytes.extend_from_slice(payload);
        bytes
    };
    // A block that expands without end: one literal byte, then back-references of 264 bytes
    // each (a 13.6 MB file of these expands to 1.2 GB). The header allows 4 points of 12 bytes:
    // the decoder stops at byte 48.
    let mut bomb = vec![0u8, 1];
    for _ in 0..10_000 {
        bomb.extend_from_slice(&[0b111_00000, 255, 0]);
    }
    let bytes = compressed(4, bomb.len() as u32, 48, &bomb);
    error(&file("bomb.pcd", &bytes), &["corrupt", "expands past the declared 48 bytes"]);
    // The same block declaring the size it expands to: refused against the header's 4 points.
    let expanded = 1 + 10_000 * 264;
    let bytes = compressed(4, bomb.len() as u32, expanded, &bomb);
    error(
        &file("bomb_declared.pcd", &bytes),
        &["declares 2640001 bytes uncompressed", "4 points of 12 bytes need 48"],
    );
    // And a header whose counts match the claim: over the default point limit (220 million
    // points of 12 bytes), refused before the block is read.
    let bytes = compressed(220_000_000, bomb.len() as u32, 2_640_000_000, &bomb);
    error(
        &file("bomb_points.pcd", &bytes),
        &["220000000 points", "limit of 50000000", "--max-points"],
    );
    // Raised past the limit, the claim is still more than the block can expand to.
    error_with(
        &file("bomb_points_raised.pcd", &bytes),
        &limit(1_000_000_000),
        &["more than LZF can expand to"],
    );
}

#[test]
fn headers_claiming_more_than_max_points_are_refused_before_decoding() {
    let default = format!("limit of {DEFAULT_MAX_POINTS}");
    // Counts that the data present could hold are still refused over the limit.
    let mut ply = ply_header("binary_little_endian", 4).into_bytes();
    ply.extend(tetra_bytes());
    let path = file("limit.ply", &ply);
    error_with(&path, &limit(3), &["4 vertices", "limit of 3", "--max-points N"]);
    assert_eq!(input::load(path.to_str().unwrap(), &limit(4)).unwrap().object.points.len(), 4);
    let ascii_ply = ply_header("ascii", 4) + &tetra_text();
    error_with(&file("limit_ascii.ply", ascii_ply.as_bytes()), &limit(3), &["4 vertices"]);
    let mut huge = ply_header("binary_little_endian", 60_000_000).into_bytes();
    huge.extend(tetra_bytes());
    error(&file("huge.ply", &huge), &["60000000 vertices", &default, "--max-points"]);

    let ascii_pcd = pcd_header(4, "ascii") + &tetra_text();
    error_with(&file("limit_ascii.pcd", ascii_pcd.as_bytes()), &limit(3), &["4 points"]);
    let mut binary_pcd = pcd_header(4, "binary").into_bytes();
    binary_pcd.extend(tetra_bytes());
    let path = file("limit_binary.pcd", &binary_pcd);
    error_with(&path, &limit(3), &["4 points", "limit of 3", "--max-points N"]);
    assert_eq!(input::load(path.to_str().unwrap(), &limit(4)).unwrap().object.points.len(), 4);
    // WIDTH x HEIGHT without POINTS.
    let organized = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 10000\n\
                     HEIGHT 10000\nDATA binary\n";
    error(&file("organized.pcd", organized.as_bytes()), &["100000000 points", &default]);

    let stl = binary_stl(4);
    let path = file("limit.stl", &stl);
    error_with(&path, &limit(3), &["4 triangles", "limit of 3", "--max-points N"]);
    assert!(input::load(path.to_str().unwrap(), &limit(4)).is_ok());
    let mut huge_stl = binary_stl(1);
    huge_stl[80..84].copy_from_slice(&60_000_000u32.to_le_bytes());
    error(&file("huge.stl", &huge_stl), &["60000000 triangles", &default]);

    let shl = format!("4\n{}", tetra_text());
    error_with(&file("limit.shl", shl.as_bytes()), &limit(3), &["4 points", "limit of 3"]);
    error(&file("huge.shl", b"60000000\n0 0 0\n"), &["60000000 points", &default]);
}

#[test]
fn text_formats_stop_once_past_max_points() {
    let xyz = tetra_text() + "0.1 0.1 0.1\n";
    let message = error_with(&file("limit.xyz", xyz.as_bytes()), &limit(4), &["line 5"]);
    assert!(message.contains("more than 4 points, the limit (raise it with --max-points N)"));
    let path = file("at_limit.xyz", tetra_text().as_bytes());
    assert_eq!(input::load(path.to_str().unwrap(), &limit(4)).unwrap().object.points.len(), 4);

    let obj: String = TETRA.iter().map(|p| format!("v {} {} {}\n", p[0], p[1], p[2])).collect();
    let obj = format!("# comment\n{obj}f 1 2 3\n");
    error_with(&file("limit.obj", obj.as_bytes()), &limit(3), &["line 5", "more than 3 points"]);
    assert!(input::load(file("at_limit.obj", obj.as_bytes()).to_str().unwrap(), &limit(4)).is_ok());

    let stl = ascii_stl(4);
    let path = file("limit_ascii.stl", stl.as_bytes());
    error_with(&path, &limit(3), &["line 23", "more than 3 triangles", "--max-points N"]);
    assert!(input::load(path.to_str().unwrap(), &limit(4)).is_ok());
}

#[test]
fn text_lines_longer_than_the_cap_are_errors_naming_the_line() {
    let cap = format!("longer than {DEFAULT_MAX_LINE_BYTES} bytes");
    let long = "0 ".repeat(DEFAULT_MAX_LINE_BYTES / 2 + 1);
    // A line just under the cap is fine.
    let fine = format!("{}{}\n", tetra_text(), "1 ".repeat(DEFAULT_MAX_LINE_BYTES / 2 - 1));
    assert!(fine.lines().all(|l| l.len() <= DEFAULT_MAX_LINE_BYTES));
    assert!(input::load(file("fine.xyz", fine.as_bytes()).to_str().unwrap(), &limit(10)).is_ok());

    let xyz = format!("{}{long}\n", tetra_text());
    error(&file("long.xyz", xyz.as_bytes()), &["line 5: ", &cap]);
    // A comment line is held as much as a line of points.
    let comment = format!("#{long}\n{}", tetra_text());
    error(&file("long_comment.xyz", comment.as_bytes()), &["line 1: ", &cap]);
    let shl = format!("4\n{}{long}\n", tetra_text());
    error(&file("long.shl", shl.as_bytes()), &["line 6: ", &cap]);
    let obj = format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nf {long}\n");
    error(&file("long.obj", obj.as_bytes()), &["line 4: ", &cap]);

    // PLY: a header line, and an ascii data line (the header is 7 lines).
    let header = format!("ply\nformat ascii 1.0\ncomment {long}\nelement vertex 4\nend_header\n");
    error(&file("long_header.ply", header.as_bytes()), &["line 3: ", &cap]);
    let ply = ply_header("ascii", 4) + &tetra_text()[..] + &long + "\n";
    error(&file("long_data.ply", ply.as_bytes()), &["line 12: ", &cap]);
    let mut binary = ply_header("binary_little_endian", 4).replace("end_header", &long);
    binary += "\nend_header\n";
    error(&file("long_binary_header.ply", binary.as_bytes()), &["line 7: ", &cap]);

    // PCD: a header line, and an ascii data line (the header is 11 lines).
    let pcd = format!("# {long}\n") + &pcd_header(4, "ascii") + &tetra_text();
    error(&file("long_header.pcd", pcd.as_bytes()), &["line 1: ", &cap]);
    let pcd = pcd_header(5, "ascii") + &tetra_text() + &long + "\n";
    error(&file("long_data.pcd", pcd.as_bytes()), &["line 16: ", &cap]);

    let stl = ascii_stl(1).replace("outer loop", &format!("outer loop {long}"));
    error(&file("long.stl", stl.as_bytes()), &["line 3: ", &cap]);
}
