//! What `--help` adds after the flags: the exit codes, and two or three examples per
//! subcommand, set on the parsed command so that completions and the man page carry them too.

/// The exit codes of every command (the README's list).
pub const EXIT_CODES: &str = "\
Exit codes:
  0  done
  1  an error (one line on stderr)
  2  a flag or value the command line refused
  3  a plan that kept no pose (plan, scene: the file is written all the same)";

/// Each subcommand's examples.
const EXAMPLES: &[(&str, &str)] = &[
    (
        "info",
        "boxgrasp info builtin:mug
  boxgrasp info scan.ply --units mm --up -y --json
  boxgrasp info builtin:list",
    ),
    (
        "decompose",
        "boxgrasp decompose builtin:pot
  boxgrasp decompose scan.ply --units mm --fit pca --split-criterion area -t 0.9
  boxgrasp decompose scan.ply --order closest:0.5,0,0.3 --json boxes.json --indices",
    ),
    (
        "plan",
        "boxgrasp plan builtin:mug --out mug-grasps.json
  boxgrasp plan scan.pcd --units mm --hand softhand-urdf --boxes 3 --per-box 20 --seed 7
  boxgrasp plan scan.ply --up 0,-0.92,0.40 --frame-id mug --object-id mug --out - | jq .grasps[0]",
    ),
    (
        "simulate",
        "boxgrasp simulate builtin:mug --grasps mug-grasps.json --out mug-results.json
  boxgrasp simulate builtin:mug --grasps mug-grasps.json --success-criterion lift --update-grasps
  boxgrasp simulate builtin:mug --grasps mug-grasps.json --json-summary --out -",
    ),
    (
        "evaluate",
        "boxgrasp evaluate cup=cup.stl plate=plate.stl --method both --seed 0 --out table/
  boxgrasp evaluate cup=cup.stl --protocol paper --out table/
  boxgrasp evaluate builtin:mug --success-criterion lift --out -",
    ),
    (
        "render",
        "boxgrasp render builtin:mug --grasps mug-grasps.json --max-poses 12 --out mug.png
  boxgrasp render builtin:mug --grasps mug-grasps.json --results mug-results.json --view iso --out mug.svg
  boxgrasp render builtin:mug --grasps mug-grasps.json --out mug.glb",
    ),
    (
        "scene",
        "boxgrasp make-scene builtin:pot --view 3 --out pot-scene.pcd
  boxgrasp scene pot-scene.pcd --out pot-grasps.json --figure pot-scene.png
  boxgrasp scene cloud.pcd --frame-id head_camera_depth_optical_frame --object all --out -",
    ),
    (
        "make-scene",
        "boxgrasp make-scene builtin:pot --view 3 --out pot-scene.pcd
  boxgrasp make-scene mug.stl --size 320x240 --clean --alone --out - > mug.pcd",
    ),
    (
        "completions",
        "boxgrasp completions bash > ~/.local/share/bash-completion/completions/boxgrasp
  boxgrasp completions zsh > ~/.zfunc/_boxgrasp
  boxgrasp completions fish > ~/.config/fish/completions/boxgrasp.fish",
    ),
    (
        "man",
        "boxgrasp man | man -l -
  boxgrasp man plan > boxgrasp-plan.1
  boxgrasp man --out /usr/local/share/man/man1",
    ),
];

/// `command` with the exit codes after its help and the examples after each subcommand's.
pub fn decorate(command: clap::Command) -> clap::Command {
    let mut command = command.after_help(EXIT_CODES);
    for (name, examples) in EXAMPLES {
        if command.find_subcommand(name).is_some() {
            let text = format!("Examples:\n  {examples}\n\n{EXIT_CODES}");
            command = command.mut_subcommand(*name, |c| c.after_help(text));
        }
    }
    command
}

/// The old `--criterion` names two concepts (the split rule in decompose, plan, render,
/// evaluate and scene; the success test in simulate): it is a hidden alias of
/// `--split-criterion` or `--success-criterion`, and this warning names the new flag.
pub fn warn_renamed_flags(args: &[std::ffi::OsString]) {
    let uses_old = args.iter().any(|a| {
        let a = a.to_string_lossy();
        a == "--criterion" || a.starts_with("--criterion=")
    });
    if !uses_old {
        return;
    }
    let subcommand = args.iter().skip(1).map(|a| a.to_string_lossy()).find(|a| !a.starts_with('-'));
    let new = if subcommand.as_deref() == Some("simulate") {
        "--success-criterion"
    } else {
        "--split-criterion"
    };
    eprintln!("warning: --criterion is now {new}; the old name still works but will go");
}
