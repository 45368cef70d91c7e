//! `boxgrasp batch` and `boxgrasp merge` end to end on small built-in objects and a point
//! cloud file: the same merged labels from 1, 3 and 7 shards and from a killed and resumed
//! run; a rerun that skips finished objects and redoes a changed one; bad input refused with
//! what to do and no finished work lost; and the example job files naming flags that exist.

use crate::scratch::scratch_dir;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn boxgrasp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("runs")
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn temp(name: &str) -> PathBuf {
    scratch_dir(&format!("batch-test-{name}"))
}

/// Validate the file at `path` against the committed schema `name` (docs/schema/).
fn assert_valid(name: &str, path: &Path) {
    let schema_path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs/schema")
        .join(format!("{name}.schema.json"));
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(schema_path).unwrap()).unwrap();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let errors = crate::json_schema::errors(&schema, &file);
    assert!(errors.is_empty(), "{} against {name}: {errors:#?}", path.display());
}

/// Few, quick trials: one box, one pose, the criterion judged at the end of closing.
const FLAGS: [&str; 8] =
    ["--boxes", "1", "--per-box", "1", "--success-criterion", "authors", "--progress", "none"];

/// A manifest of three built-ins, a point cloud in a subfolder and a missing file.
fn manifest(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir.join("scans")).unwrap();
    // A 6 x 4 x 3 cm block's surface, 5 mm apart, millimetres.
    let mut xyz = String::new();
    for i in 0..=12 {
        for j in 0..=8 {
            for k in 0..=6 {
                if i % 12 == 0 || j % 8 == 0 || k % 6 == 0 {
                    xyz += &format!("{} {} {}\n", i * 5, j * 5, k * 5);
                }
            }
        }
    }
    std::fs::write(dir.join("scans/block.xyz"), xyz).unwrap();
    let path = dir.join("manifest.txt");
    std::fs::write(
        &path,
        "# objects of the test\nbuiltin:box\nbuiltin:mug\nscans/block.xyz --units mm --up z\n\
         missing/gone.stl\nbuiltin:plate --mass 0.5\n",
    )
    .unwrap();
    path
}

fn batch(manifest: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["batch", manifest.to_str().unwrap(), "--out", out.to_str().unwrap()];
    // A flag of `extra` replaces the same flag of FLAGS (clap takes a flag once).
    for pair in FLAGS.chunks(2).filter(|pair| !extra.contains(&pair[0])) {
        args.extend(pair);
    }
    args.extend(extra);
    boxgrasp(&args)
}

/// The merged labels: the dataset files' bytes and Table I's rows.
fn merged(out: &Path) -> (Vec<u8>, Vec<u8>, serde_json::Value) {
    let o = boxgrasp(&["merge", out.to_str().unwrap()]);
    // One object is missing: merged all the same, exit code 4.
    assert_eq!(o.status.code(), Some(4), "{}", text(&o));
    assert!(text(&o).contains("1 objects failed"), "{}", text(&o));
    let table: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("table.json")).unwrap()).unwrap();
    (
        std::fs::read(out.join("grasps.jsonl")).unwrap(),
        std::fs::read(out.join("grasps.npz")).unwrap(),
        table["rows"].clone(),
    )
}

#[test]
fn shards_and_a_killed_run_give_the_labels_of_one_run() {
    let dir = temp("same-labels");
    let list = manifest(&dir);

    // One run, with a JSON line per object.
    let single = dir.join("single");
    let o = batch(&list, &single, &["--progress", "json"]);
    assert_eq!(o.status.code(), Some(4), "{}", text(&o));
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect();
    assert_eq!(lines.len(), 5);
    let failed: Vec<&serde_json::Value> =
        lines.iter().filter(|l| l["status"] == "failed").collect();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0]["id"], "missing__gone.stl");
    assert!(lines.iter().all(|l| l["total"] == 5 && l["event"] == "object"));
    assert_eq!(lines.iter().filter(|l| l["status"] == "done").count(), 4);
    // The missing file is that object's error; every other object is complete.
    let objects = single.join("objects");
    let error = std::fs::read_to_string(objects.join("missing__gone.stl/error.json")).unwrap();
    assert!(error.contains("gone.stl") && error.contains("\"line\": 5"), "{error}");
    for id in ["builtin_box", "builtin_mug", "scans__block.xyz", "builtin_plate"] {
        for file in ["grasps.json", "results.json", "summary.json"] {
            assert!(objects.join(id).join(file).is_file(), "{id}/{file}");
        }
        let summary = std::fs::read_to_string(objects.join(id).join("summary.json")).unwrap();
        assert_eq!(summary.lines().count(), 1, "one line");
    }
    assert_valid("batch", &single.join("batch.json"));
    assert_valid("object-error", &objects.join("missing__gone.stl/error.json"));
    assert_valid("object-summary", &objects.join("builtin_mug/summary.json"));
    assert_valid("plan", &objects.join("builtin_mug/grasps.json"));
    assert_valid("results", &objects.join("builtin_mug/results.json"));
    let plate = std::fs::read_to_string(objects.join("builtin_plate/results.json")).unwrap();
    assert!(plate.contains("\"object_mass_kg\": 0.5"), "the manifest's --mass");
    let reference = merged(&single);
    assert_valid("table", &single.join("table.json"));
    assert!(!reference.0.is_empty());
    assert_eq!(reference.2.as_array().unwrap().len(), 4);

    // In 7 shards (some of them empty), each a job of its own.
    let out = dir.join("shards-7");
    let mut objects_run = 0;
    for index in 0..7 {
        let o = batch(&list, &out, &["--shard-index", &index.to_string(), "--shard-count", "7"]);
        assert!(matches!(o.status.code(), Some(0 | 4)), "{}", text(&o));
        let said = String::from_utf8_lossy(&o.stdout).into_owned();
        let objects: usize =
            said.split(" objects:").next().unwrap().rsplit(' ').next().unwrap().parse().unwrap();
        objects_run += objects;
    }
    assert_eq!(objects_run, 5, "every object in exactly one shard");
    assert_eq!(merged(&out), reference, "7 shards");
    // In 3, from a Slurm job array's environment (an array numbered from 1).
    let out = dir.join("shards-3");
    for task in 1..=3 {
        let o = Command::new(env!("CARGO_BIN_EXE_boxgrasp"))
            .args(["batch", list.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .args(FLAGS)
            .env("SLURM_ARRAY_TASK_ID", task.to_string())
            .env("SLURM_ARRAY_TASK_MIN", "1")
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .output()
            .unwrap();
        assert!(text(&o).contains(&format!("shard {} of 3", task - 1)), "{}", text(&o));
    }
    assert_eq!(merged(&out), reference, "3 shards of a Slurm array");

    // Killed as soon as its first object is written, then run again to the end.
    let out = dir.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_boxgrasp"))
        .args(["batch", list.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", "1"])
        .args(FLAGS)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let complete = || {
        std::fs::read_dir(out.join("objects"))
            .map(|d| d.flatten().filter(|e| e.path().join("summary.json").exists()).count())
            .unwrap_or(0)
    };
    while complete() == 0 && child.try_wait().unwrap().is_none() {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // And an object cut off after its grasps were written, before its results and summary.
    let cut = out.join("objects/builtin_box");
    if cut.join("summary.json").exists() {
        std::fs::remove_file(cut.join("summary.json")).unwrap();
        std::fs::remove_file(cut.join("results.json")).unwrap();
    }
    let complete_at_kill = complete();
    let o = batch(&list, &out, &[]);
    assert_eq!(o.status.code(), Some(4), "{}", text(&o));
    let said = format!("{} done, {complete_at_kill} already complete", 4 - complete_at_kill);
    assert!(text(&o).contains(&said), "{said}: {}", text(&o));
    assert_eq!(merged(&out), reference, "killed and resumed");
}

#[test]
fn a_rerun_skips_finished_objects_redoes_changed_ones_and_refuses_other_parameters() {
    let dir = temp("rerun");
    let list = dir.join("manifest.txt");
    let xyz: String = (0..200)
        .map(|i| format!("{} {} {}\n", (i % 10) * 6, (i / 10 % 5) * 8, (i / 50) * 10))
        .collect();
    std::fs::create_dir_all(dir.join("scans")).unwrap();
    std::fs::write(dir.join("scans/block.xyz"), &xyz).unwrap();
    std::fs::write(&list, "builtin:box\nscans/block.xyz --units mm\n").unwrap();
    let out = dir.join("out");
    let o = batch(&list, &out, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("2 done, 0 already complete, 0 failed"), "{}", text(&o));
    let box_results = out.join("objects/builtin_box/results.json");
    let before = std::fs::read(&box_results).unwrap();

    // The same run again: nothing to do.
    let o = batch(&list, &out, &[]);
    assert!(text(&o).contains("0 done, 2 already complete"), "{}", text(&o));
    // The point cloud changed: redone, the box kept.
    std::fs::write(dir.join("scans/block.xyz"), xyz + "0 0 35\n").unwrap();
    let o = batch(&list, &out, &[]);
    assert!(text(&o).contains("1 done, 1 already complete"), "{}", text(&o));
    assert!(text(&o).contains("scans__block.xyz: redone: its file changed"), "{}", text(&o));

    // Other parameters: refused, naming them, and every finished file kept.
    let o = batch(&list, &out, &["--per-box", "3", "--seed", "7"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let e = text(&o);
    assert!(e.contains("other parameters") && e.contains("per_box 1 there, 3 here"), "{e}");
    assert!(e.contains("seed 0 there, 7 here") && e.contains("--force"), "{e}");
    assert_eq!(std::fs::read(&box_results).unwrap(), before);
    // `--force` redoes them with the new ones.
    let o = batch(&list, &out, &["--per-box", "3", "--force"]);
    assert!(text(&o).contains("2 done, 0 already complete"), "{}", text(&o));
    let grasps = std::fs::read_to_string(out.join("objects/builtin_box/grasps.json")).unwrap();
    assert_eq!(grasps.matches("\"x_t_m\"").count(), 3);
    let o = boxgrasp(&["merge", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("2 objects, "), "{}", text(&o));

    // Bad manifests and shards: one clear line each, before any work.
    let check = |manifest: &str, extra: &[&str], expected: &str| {
        std::fs::write(&list, manifest).unwrap();
        let o = batch(&list, &dir.join("bad"), extra);
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(expected) && e.lines().count() == 1, "{e}");
        assert!(!dir.join("bad/objects").exists() || expected.contains("ID"), "nothing written");
    };
    check("# only comments\n\n", &[], "lists no object");
    check(
        "builtin:box\nbuiltin:mug\nbuiltin:box\n",
        &[],
        "lines 1 and 3: `builtin:box` is listed twice",
    );
    check(
        "builtin:box\n",
        &["--shard-index", "3", "--shard-count", "3"],
        "out of range for 3 shards",
    );
    check("builtin:box\n", &["--shard-index", "1"], "--shard-index needs --shard-count");
    check("builtin:box --units cm\n", &[], "line 1: --units `cm`");
    let o = boxgrasp(&["batch", dir.join("none.txt").to_str().unwrap(), "--out", "x"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("manifest file"), "{}", text(&o));
    let o = boxgrasp(&["merge", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("has no batch.json"), "{}", text(&o));
}

#[test]
fn a_glob_names_objects_by_their_path_under_its_folder() {
    let dir = temp("glob");
    for sub in ["a/google_16k", "b/google_16k"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        let xyz: String = (0..200)
            .map(|i| format!("{} {} {}\n", (i % 10) * 6, (i / 10 % 5) * 8, (i / 50) * 10))
            .collect();
        std::fs::write(dir.join(sub).join("textured.xyz"), xyz).unwrap();
    }
    let out = dir.join("out");
    let pattern = format!("{}/*/google_16k/*.xyz", dir.display());
    let o = boxgrasp(&[
        "batch",
        &pattern,
        "--out",
        out.to_str().unwrap(),
        "--units",
        "mm",
        "--boxes",
        "1",
        "--per-box",
        "1",
        "--success-criterion",
        "authors",
        "--object",
        "b__google_16k__textured.xyz",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    // Two files of one stem, two objects; `--object` ran one of them.
    assert!(out.join("objects/b__google_16k__textured.xyz/summary.json").is_file());
    assert!(!out.join("objects/a__google_16k__textured.xyz").exists());
    let batch: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("batch.json")).unwrap()).unwrap();
    assert_eq!(
        batch["objects"],
        serde_json::json!(["a__google_16k__textured.xyz", "b__google_16k__textured.xyz"])
    );
    let o = boxgrasp(&["merge", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(4), "one object not done yet");
    assert!(
        text(&o).contains("1 are not done yet (first: a__google_16k__textured.xyz)"),
        "{}",
        text(&o)
    );
}

#[test]
fn the_example_job_files_name_flags_that_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let help = text(&boxgrasp(&["batch", "--help"])) + &text(&boxgrasp(&["merge", "--help"]));
    for file in ["examples/slurm/batch.sbatch", "examples/kubernetes/batch-job.yaml"] {
        let content = std::fs::read_to_string(root.join(file)).unwrap();
        assert!(content.contains("boxgrasp") && content.contains("batch"), "{file}");
        let mut flags = Vec::new();
        for line in content.lines().map(str::trim).filter(|l| !l.starts_with('#')) {
            let line = line.split(" #").next().unwrap();
            for (at, _) in line.match_indices("--") {
                let flag: String = line[at + 2..]
                    .chars()
                    .take_while(|c| c.is_ascii_lowercase() || *c == '-')
                    .collect();
                if !flag.is_empty() {
                    flags.push(format!("--{flag}"));
                }
            }
        }
        assert!(flags.len() >= 5, "{file}: {flags:?}");
        for flag in &flags {
            let named = help.contains(&format!("{flag} "))
                || help.contains(&format!("{flag}\n"))
                || help.contains(&format!("{flag}="));
            assert!(named, "{file}: {flag} is not a flag of `boxgrasp batch`");
        }
        // The shard comes from the scheduler's environment, as `batch --help` says it does.
        let variable =
            if file.contains("slurm") { "SLURM_ARRAY_TASK_ID" } else { "JOB_COMPLETION_INDEX" };
        assert!(help.contains(variable), "{variable}");
    }
}
