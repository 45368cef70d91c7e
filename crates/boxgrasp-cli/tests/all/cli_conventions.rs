//! Issue 16: outputs a ROS/MoveIt program takes as they are (complete `moveit_msgs/Grasp`s,
//! boxes as `shape_msgs/SolidPrimitive`), and the command line's conventions (one flag name
//! per concept, `-` for stdout, `--quiet`/`--verbose`/`--json-summary`, exit codes, shell
//! completions and a man page, clear errors for bad frames and up vectors).

use crate::scratch::scratch_dir;
use std::path::PathBuf;
use std::process::Output;

fn boxgrasp(args: &[&str]) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn temp(name: &str) -> PathBuf {
    let dir = scratch_dir("conventions");
    dir.join(name)
}

fn read_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// JSON Schemas of ROS messages written by hand from their `.msg` definitions (ROS 2:
/// moveit_msgs, trajectory_msgs, geometry_msgs, std_msgs, builtin_interfaces, shape_msgs), not
/// from boxgrasp's types, so that an output that drifts from the message fails. Every field is
/// required and no other is allowed, as `rosidl_runtime_py.set_message_fields` fills a message.
mod ros_messages {
    use serde_json::{Value, json};

    fn message(fields: &[(&str, Value)]) -> Value {
        let properties: serde_json::Map<String, Value> =
            fields.iter().map(|(n, s)| (n.to_string(), s.clone())).collect();
        let required: Vec<&str> = fields.iter().map(|(n, _)| *n).collect();
        json!({
            "type": "object",
            "properties": properties,
            "required": required,
            "additionalProperties": false,
        })
    }

    fn float64() -> Value {
        json!({ "type": "number" })
    }

    fn float32() -> Value {
        json!({ "type": "number", "minimum": -3.4028235e38, "maximum": 3.4028235e38 })
    }

    fn int32() -> Value {
        json!({ "type": "integer", "minimum": -2147483648i64, "maximum": 2147483647i64 })
    }

    fn uint32() -> Value {
        json!({ "type": "integer", "minimum": 0, "maximum": 4294967295u64 })
    }

    fn uint8() -> Value {
        json!({ "type": "integer", "minimum": 0, "maximum": 255 })
    }

    fn string() -> Value {
        json!({ "type": "string" })
    }

    fn array(items: Value) -> Value {
        json!({ "type": "array", "items": items })
    }

    /// builtin_interfaces/Time and builtin_interfaces/Duration (ROS 2):
    /// ```text
    /// int32 sec
    /// uint32 nanosec
    /// ```
    fn time() -> Value {
        message(&[("sec", int32()), ("nanosec", uint32())])
    }

    /// std_msgs/Header (ROS 2; ROS 1 also had `uint32 seq` and `time stamp` as secs/nsecs):
    /// ```text
    /// builtin_interfaces/Time stamp
    /// string frame_id
    /// ```
    fn header() -> Value {
        message(&[("stamp", time()), ("frame_id", string())])
    }

    /// geometry_msgs/Point and geometry_msgs/Vector3: `float64 x`, `float64 y`, `float64 z`.
    fn xyz() -> Value {
        message(&[("x", float64()), ("y", float64()), ("z", float64())])
    }

    /// geometry_msgs/Pose:
    /// ```text
    /// Point position
    /// Quaternion orientation   # float64 x, y, z, w
    /// ```
    pub fn pose() -> Value {
        let quaternion =
            message(&[("x", float64()), ("y", float64()), ("z", float64()), ("w", float64())]);
        message(&[("position", xyz()), ("orientation", quaternion)])
    }

    /// trajectory_msgs/JointTrajectory:
    /// ```text
    /// std_msgs/Header header
    /// string[] joint_names
    /// JointTrajectoryPoint[] points
    /// ```
    /// trajectory_msgs/JointTrajectoryPoint:
    /// ```text
    /// float64[] positions
    /// float64[] velocities
    /// float64[] accelerations
    /// float64[] effort
    /// builtin_interfaces/Duration time_from_start
    /// ```
    fn joint_trajectory() -> Value {
        let point = message(&[
            ("positions", array(float64())),
            ("velocities", array(float64())),
            ("accelerations", array(float64())),
            ("effort", array(float64())),
            ("time_from_start", time()),
        ]);
        message(&[("header", header()), ("joint_names", array(string())), ("points", array(point))])
    }

    /// moveit_msgs/GripperTranslation:
    /// ```text
    /// geometry_msgs/Vector3Stamped direction   # std_msgs/Header header, Vector3 vector
    /// float32 desired_distance
    /// float32 min_distance
    /// ```
    fn gripper_translation() -> Value {
        let vector3_stamped = message(&[("header", header()), ("vector", xyz())]);
        message(&[
            ("direction", vector3_stamped),
            ("desired_distance", float32()),
            ("min_distance", float32()),
        ])
    }

    /// moveit_msgs/Grasp:
    /// ```text
    /// string id
    /// trajectory_msgs/JointTrajectory pre_grasp_posture
    /// trajectory_msgs/JointTrajectory grasp_posture
    /// geometry_msgs/PoseStamped grasp_pose   # std_msgs/Header header, Pose pose
    /// float64 grasp_quality
    /// GripperTranslation pre_grasp_approach
    /// GripperTranslation post_grasp_retreat
    /// GripperTranslation post_place_retreat
    /// float32 max_contact_force
    /// string[] allowed_touch_objects
    /// ```
    pub fn grasp() -> Value {
        let pose_stamped = message(&[("header", header()), ("pose", pose())]);
        message(&[
            ("id", string()),
            ("pre_grasp_posture", joint_trajectory()),
            ("grasp_posture", joint_trajectory()),
            ("grasp_pose", pose_stamped),
            ("grasp_quality", float64()),
            ("pre_grasp_approach", gripper_translation()),
            ("post_grasp_retreat", gripper_translation()),
            ("post_place_retreat", gripper_translation()),
            ("max_contact_force", float32()),
            ("allowed_touch_objects", array(string())),
        ])
    }

    /// shape_msgs/SolidPrimitive, the fields a BOX uses (`uint8 BOX=1`; newer distributions add
    /// `geometry_msgs/Polygon polygon` for prisms, which keeps its default):
    /// ```text
    /// uint8 type
    /// float64[<=3] dimensions   # BOX_X=0, BOX_Y=1, BOX_Z=2: side lengths
    /// ```
    pub fn solid_primitive() -> Value {
        let mut dimensions = array(float64());
        dimensions["maxItems"] = json!(3);
        message(&[("type", uint8()), ("dimensions", dimensions)])
    }

    /// The schema errors of `value` against `schema`, at most five.
    pub fn errors(schema: &Value, value: &Value) -> Vec<String> {
        crate::json_schema::errors(schema, value)
    }
}

mod moveit {
    use super::*;

    fn plan(name: &str, extra: &[&str]) -> serde_json::Value {
        let out = temp(name);
        let args = ["plan", "builtin:box", "--boxes", "1", "--per-box", "3"];
        let o = boxgrasp(&[&args[..], extra, &["--out", out.to_str().unwrap()]].concat());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        read_json(&out)
    }

    #[test]
    fn every_grasp_is_a_complete_moveit_grasp_message() {
        let schema = ros_messages::grasp();
        for hand in ["softhand-paper", "softhand-urdf", "parallel-gripper"] {
            let file = plan(&format!("{hand}.json"), &["--hand", hand]);
            let grasps = file["grasps"].as_array().unwrap();
            assert_eq!(grasps.len(), 3, "{hand}");
            for g in grasps {
                let m = &g["moveit_grasp"];
                let errors = ros_messages::errors(&schema, m);
                assert!(errors.is_empty(), "{hand}: {errors:#?}");
            }
        }
        // The check can fail: a ROS 1 stamp, a missing field or an extra one is refused.
        let file = plan("check.json", &[]);
        let good = file["grasps"][0]["moveit_grasp"].clone();
        let mut ros1 = good.clone();
        ros1["grasp_pose"]["header"]["stamp"] = serde_json::json!({ "secs": 0, "nsecs": 0 });
        let mut missing = good.clone();
        missing.as_object_mut().unwrap().remove("post_grasp_retreat");
        let mut extra = good.clone();
        extra["grasp_pose"]["pose"]["scale"] = serde_json::json!(1.0);
        for bad in [ros1, missing, extra] {
            assert!(!ros_messages::errors(&schema, &bad).is_empty(), "{bad}");
        }
    }

    #[test]
    fn the_softhand_grasp_gives_its_palm_link_pose_its_synergy_joint_and_the_flags_frames() {
        let file = plan("frames.json", &["--frame-id", "mug_frame", "--object-id", "mug"]);
        assert_eq!(file["hand"]["moveit_link"], "soft_hand_palm_link");
        let g = &file["grasps"][0];
        let m = &g["moveit_grasp"];
        for header in [
            &m["grasp_pose"]["header"],
            &m["pre_grasp_approach"]["direction"]["header"],
            &m["post_grasp_retreat"]["direction"]["header"],
        ] {
            assert_eq!(header["frame_id"], "mug_frame");
        }
        assert_eq!(m["allowed_touch_objects"], serde_json::json!(["mug"]));
        assert_eq!(
            m["grasp_posture"]["joint_names"],
            serde_json::json!(["soft_hand_synergy_joint"])
        );
        assert_eq!(m["grasp_posture"]["points"][0]["positions"], serde_json::json!([1.0]));
        assert_eq!(m["pre_grasp_posture"]["points"][0]["positions"], serde_json::json!([0.0]));
        assert_eq!(m["grasp_posture"]["points"][0]["time_from_start"]["sec"], 3);
        // The link is 113.4 mm behind the palm origin along the fingers and 11.6 mm behind the
        // palm surface: 114.0 mm from the palm pose.
        let p = &m["grasp_pose"]["pose"]["position"];
        let link = [p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap(), p["z"].as_f64().unwrap()];
        let palm: Vec<f64> =
            g["position"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let d = (0..3).map(|i| (link[i] - palm[i]).powi(2)).sum::<f64>().sqrt();
        assert!((d - (0.1134f64.powi(2) + 0.0116f64.powi(2)).sqrt()).abs() < 1e-9, "{d}");
        // The lift goes along the object's up.
        let up = &file["object"]["up"];
        let lift = &m["post_grasp_retreat"]["direction"]["vector"];
        assert!((lift["z"].as_f64().unwrap() - up[2].as_f64().unwrap()).abs() < 1e-12);
        // `--hand-frame palm`: the palm pose itself.
        let palm_file = plan("palm.json", &["--hand-frame", "palm"]);
        let g = &palm_file["grasps"][0];
        assert_eq!(g["moveit_grasp"]["grasp_pose"]["pose"]["position"]["x"], g["position"][0]);
        assert_eq!(palm_file["hand"]["moveit_link"], "palm");
    }

    #[test]
    fn every_box_is_a_solid_primitive_box_with_its_pose() {
        let file = plan("boxes.json", &[]);
        let (primitive, pose) = (ros_messages::solid_primitive(), ros_messages::pose());
        for b in file["boxes"].as_array().unwrap() {
            assert!(ros_messages::errors(&primitive, &b["solid_primitive"]).is_empty(), "{b}");
            assert!(ros_messages::errors(&pose, &b["primitive_pose"]).is_empty(), "{b}");
            assert_eq!(b["solid_primitive"]["type"], 1);
            for i in 0..3 {
                let side = b["solid_primitive"]["dimensions"][i].as_f64().unwrap();
                assert_eq!(side, 2.0 * b["half_extents"][i].as_f64().unwrap());
            }
            assert_eq!(b["primitive_pose"]["position"]["x"], b["center"][0]);
        }
    }

    #[test]
    fn a_bad_frame_or_hand_frame_is_a_clear_error() {
        let o = boxgrasp(&["plan", "builtin:box", "--frame-id", "my object"]);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains("--frame-id") && stderr(&o).contains("a space"),
            "{}",
            stderr(&o)
        );
        let o = boxgrasp(&["plan", "builtin:box", "--frame-id", ""]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let o = boxgrasp(&["plan", "builtin:box", "--hand-frame", "wrist_link"]);
        assert_eq!(o.status.code(), Some(1));
        let e = stderr(&o);
        assert!(
            e.contains("unknown hand frame `wrist_link`") && e.contains("soft_hand_palm_link"),
            "{e}"
        );
        assert_eq!(e.lines().count(), 1, "{e}");
        let o = boxgrasp(&["scene", "no-such.pcd", "--frame-id", "cam era"]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    }
}

mod up {
    use super::*;

    #[test]
    fn up_takes_an_axis_as_written_or_any_vector_and_refuses_zero_or_nan() {
        let o = boxgrasp(&["info", "builtin:mug", "--up", "-y", "--json"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let info: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(info["up"], serde_json::json!([0.0, -1.0, 0.0]));
        let o = boxgrasp(&["info", "builtin:mug", "--up", "0,-0.92,0.40", "--json"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let info: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let up: Vec<f64> =
            info["up"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert!((up[1] + 0.92 / (0.92f64.powi(2) + 0.16).sqrt()).abs() < 1e-12, "{up:?}");
        for bad in ["0,0,0", "nan,0,1", "1,inf,0", "up"] {
            for command in
                [&["info", "builtin:mug", "--up", bad][..], &["scene", "x.pcd", "--up", bad]]
            {
                let o = boxgrasp(command);
                assert_eq!(o.status.code(), Some(2), "{command:?}: {}", stderr(&o));
                assert!(stderr(&o).contains("--up"), "{command:?}: {}", stderr(&o));
            }
        }
    }
}

mod flags {
    use super::*;

    #[test]
    fn one_name_per_criterion_and_the_old_name_still_works_with_a_warning() {
        let o = boxgrasp(&["decompose", "builtin:box", "--split-criterion", "area"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stderr(&o).is_empty(), "{}", stderr(&o));
        let o = boxgrasp(&["decompose", "builtin:box", "--criterion", "area"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stderr(&o).contains("--criterion is now --split-criterion"), "{}", stderr(&o));
        let help = stdout(&boxgrasp(&["simulate", "--help"]));
        assert!(help.contains("--success-criterion") && !help.contains("--criterion "), "{help}");
        let help = stdout(&boxgrasp(&["plan", "--help"]));
        assert!(help.contains("--split-criterion") && !help.contains("--criterion "), "{help}");
        let o = boxgrasp(&["simulate", "builtin:box", "--grasps", "x.json", "--criterion", "lift"]);
        assert!(stderr(&o).contains("--criterion is now --success-criterion"), "{}", stderr(&o));
    }

    #[test]
    fn quiet_verbose_and_a_json_summary_line() {
        let out = temp("quiet.json");
        let plan = [
            "plan",
            "builtin:box",
            "--boxes",
            "1",
            "--per-box",
            "2",
            "--out",
            out.to_str().unwrap(),
        ];
        let o = boxgrasp(&[&plan[..], &["--quiet"]].concat());
        assert_eq!(o.status.code(), Some(0));
        assert!(o.stdout.is_empty() && o.stderr.is_empty(), "{}{}", stdout(&o), stderr(&o));
        assert_eq!(read_json(&out)["grasps"].as_array().unwrap().len(), 2);
        let o = boxgrasp(&[&plan[..], &["--verbose"]].concat());
        assert!(
            stderr(&o).contains("read builtin:box") && stderr(&o).contains("plan: "),
            "{}",
            stderr(&o)
        );
        assert!(stdout(&o).contains("poses kept"), "{}", stdout(&o));
        let o = boxgrasp(&[&plan[..], &["--json-summary"]].concat());
        let lines: Vec<&str> = std::str::from_utf8(&o.stdout).unwrap().lines().collect();
        assert_eq!(lines.len(), 1, "{lines:?}");
        let summary: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
        assert_eq!(summary["command"], "plan");
        assert_eq!(summary["exit_code"], 0);
        assert_eq!(summary["poses_kept"], 2);
        assert_eq!(summary["outputs"], serde_json::json!([out.to_str().unwrap()]));
        // The data on stdout: the summary line on stderr.
        let o =
            boxgrasp(&["plan", "builtin:box", "--boxes", "1", "--per-box", "1", "--json-summary"]);
        let file: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(file["grasps"].as_array().unwrap().len(), 1);
        let summary: serde_json::Value = serde_json::from_str(stderr(&o).trim()).unwrap();
        assert_eq!(summary["outputs"], serde_json::json!(["-"]));
        // A failure says so in the line too.
        let o = boxgrasp(&["plan", "no-such-file.ply", "--json-summary"]);
        assert_eq!(o.status.code(), Some(1));
        let summary: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
        assert_eq!(summary["exit_code"], 1);
        assert!(summary["error"].as_str().unwrap().contains("no-such-file.ply"), "{summary}");
    }

    #[test]
    fn every_output_takes_a_dash_for_stdout() {
        let o = boxgrasp(&["make-scene", "builtin:pot", "--size", "160x120", "--out", "-"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(o.stdout.starts_with(b"# .PCD"), "{}", stderr(&o));
        assert!(stderr(&o).contains("the PCD to stdout"), "{}", stderr(&o));
        let cloud = temp("pot.pcd");
        std::fs::write(&cloud, &o.stdout).unwrap();
        let out = temp("pot-scene.json");
        let o = boxgrasp(&[
            "scene",
            cloud.to_str().unwrap(),
            "--per-box",
            "2",
            "--out",
            out.to_str().unwrap(),
            "--figure",
            "-",
        ]);
        assert!(matches!(o.status.code(), Some(0 | 3)), "{}", stderr(&o));
        assert!(o.stdout.starts_with(b"\x89PNG"), "{}", stderr(&o));
        assert_eq!(read_json(&out)["schema_version"], 2);
        let o = boxgrasp(&["scene", cloud.to_str().unwrap(), "--figure", "-"]);
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains("only one of --out, --scene and --figure"), "{}", stderr(&o));
    }
}

mod help {
    use super::*;

    #[test]
    fn every_subcommand_ends_its_help_with_examples_and_the_exit_codes() {
        let top = stdout(&boxgrasp(&["--help"]));
        assert!(
            top.contains("Exit codes:") && top.contains("3  a plan that kept no pose"),
            "{top}"
        );
        for command in
            ["info", "decompose", "plan", "simulate", "evaluate", "render", "scene", "make-scene"]
        {
            let help = stdout(&boxgrasp(&[command, "--help"]));
            let examples =
                help.split("Examples:").nth(1).unwrap_or_else(|| panic!("{command}: {help}"));
            let runs = examples.lines().filter(|l| l.trim_start().starts_with("boxgrasp ")).count();
            assert!((2..=3).contains(&runs), "{command}: {examples}");
            assert!(help.contains("Exit codes:"), "{command}");
        }
    }

    #[test]
    fn completions_for_bash_zsh_and_fish_and_a_man_page() {
        for shell in ["bash", "zsh", "fish"] {
            let o = boxgrasp(&["completions", shell]);
            assert_eq!(o.status.code(), Some(0), "{shell}: {}", stderr(&o));
            let script = stdout(&o);
            assert!(script.contains("make-scene") && script.contains("split-criterion"), "{shell}");
        }
        let o = boxgrasp(&["completions", "powershell"]);
        assert_eq!(o.status.code(), Some(2));
        let page = stdout(&boxgrasp(&["man"]));
        assert!(page.starts_with(".ie") || page.contains(".TH boxgrasp"), "{page}");
        assert!(page.contains("Exit codes"), "{page}");
        let page = stdout(&boxgrasp(&["man", "plan"]));
        assert!(page.contains(".TH boxgrasp-plan 1") && page.contains("frame\\-id"), "{page}");
        let o = boxgrasp(&["man", "plans"]);
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains("no subcommand `plans`"), "{}", stderr(&o));
        let dir = temp("man");
        std::fs::create_dir_all(&dir).unwrap();
        let o = boxgrasp(&["man", "--out", dir.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        for page in ["boxgrasp.1", "boxgrasp-plan.1", "boxgrasp-make-scene.1", "boxgrasp-man.1"] {
            assert!(dir.join(page).is_file(), "{page}");
        }
    }
}
