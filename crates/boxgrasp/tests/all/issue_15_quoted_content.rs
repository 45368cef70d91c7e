//! Issue 15: an error message quotes at most 80 characters of the file's content, with control
//! bytes escaped, whatever the reader (ours or a crate's) and however long the bad line.

use crate::support::scratch::scratch_dir;
use boxgrasp::input::{LoadOptions, load};

/// A bad token of 60 000 characters (under the 64 KiB line cap), with a control byte in it.
fn garbage() -> String {
    format!("Z\x07{}", "Z".repeat(60_000))
}

/// The error of loading `content` as a file named `name`.
fn error_of(dir: &std::path::Path, name: &str, content: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, content).unwrap();
    match load(path.to_str().unwrap(), &LoadOptions::default()) {
        Ok(_) => panic!("{name}: a garbage line was read"),
        Err(e) => e.to_string(),
    }
}

fn assert_quotes_little(what: &str, message: &str) {
    let longest_run = message.split(|c| c != 'Z').map(str::len).max().unwrap_or(0);
    assert!(longest_run <= 80, "{what}: {longest_run} characters of content quoted: {message}");
    assert!(message.len() < 400, "{what}: a message of {} bytes", message.len());
    assert!(!message.contains('\x07') && !message.contains('\n'), "{what}: {message:?}");
}

#[test]
fn every_reader_quotes_at_most_80_characters_of_a_huge_garbage_line() {
    let dir = scratch_dir("quoted");
    let g = garbage();
    // Words of content under the line cap: each quoted short, and the message short in all.
    let word = &g[..20_000];
    let spaced = format!("{word} {word} {word}");
    let ply_head = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
                    property float z\nend_header\n";
    let pcd_head = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n\
                    HEIGHT 1\nPOINTS 1\nDATA ascii\n";
    let cases = [
        ("header.ply", format!("ply\nformat ascii 1.0\n{g}\nend_header\n")),
        ("type.ply", format!("ply\nformat ascii 1.0\nelement vertex 1\nproperty {g} x\n")),
        ("data.ply", format!("{ply_head}{g} 0 0\n")),
        ("spaced.ply", format!("{ply_head}{spaced}\n")),
        ("header.pcd", format!("VERSION .7\n{g}\n")),
        ("data.pcd", format!("{pcd_head}0 {g} 0\n")),
        ("encoding.pcd", pcd_head.replace("DATA ascii", &format!("DATA {g}"))),
        ("a.stl", format!("solid x\nfacet normal 0 0 1\nouter loop\nvertex {g} 0 0\n")),
        ("spaced.stl", format!("solid x\nfacet normal 0 0 1\nouter loop\n{spaced}\n")),
        ("v.obj", format!("v 0 0 0\nv {g} 0 0\n")),
        ("f.obj", format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 {g}\n")),
        ("a.xyz", format!("0 0 0\n{g}\n")),
        ("spaced.xyz", format!("0 0 0\n{word}\t{word}\n")),
        ("count.shl", format!("{g}\n0 0 0\n")),
        ("a.shl", format!("1\n0 {g} 0\n")),
    ];
    for (name, content) in &cases {
        assert_quotes_little(name, &error_of(&dir, name, content));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_hand_file_error_quotes_at_most_80_characters() {
    let g = garbage();
    let cases = [
        format!("{g}\n"),
        format!("name = \"h\"\nstandoff_m = \"{g}\"\n"),
        format!("name = \"h\"\n{g} = 1\n"),
    ];
    for text in &cases {
        let e = boxgrasp::hand::parse_hand_toml(text, "hand.toml").unwrap_err().to_string();
        assert_quotes_little("hand", &e);
    }
}
