//! Each pose drawn with the hand its trial left closed (`render --results`, hand drawn as its
//! links): the closed links come from the results file's joint angles by forward kinematics.
//! A hand still touching the object is placed around it where closing left it (the figure keeps
//! the object still, so a hand that pushed the object is drawn moved the other way); one that
//! lost it (knocked away, never touched) is drawn closed at its pose.

use std::collections::HashMap;

use boxgrasp::hand::HandModel;
use boxgrasp::simulation::ClosedHand;
use boxgrasp_render::Scene;

/// Give every pose of `scene` with an entry in `closed` its closed hand. A pose without one
/// (not simulated, a trial that ended before closing, an older results file) stays open.
/// Results of another hand (`results_hand`) are drawn open, with a warning.
///
/// # Errors
/// A closed hand that does not fit `hand`'s joints.
pub fn apply(
    scene: &mut Scene,
    hand: &HandModel,
    closed: &HashMap<usize, (ClosedHand, bool)>,
    results_hand: Option<&str>,
) -> anyhow::Result<()> {
    if closed.is_empty() {
        return Ok(());
    }
    if let Some(other) = results_hand.filter(|name| *name != hand.name) {
        eprintln!(
            "warning: the results were simulated with the hand `{other}`, the figure draws `{}`: \
             its poses are drawn open",
            hand.name
        );
        return Ok(());
    }
    for pose in &mut scene.poses {
        if let Some((c, touching)) = closed.get(&pose.id) {
            let mut links = boxgrasp_sim::closed_hand_links(hand, c)
                .map_err(|e| anyhow::anyhow!("pose {}: {e}", pose.id))?;
            if let (true, Some(hand_from_object)) = (*touching, c.hand_from_object()) {
                // The pose tried seen from the object where it got to, in the pose's frame.
                let moved = pose.object_from_hand.inverse() * hand_from_object.inverse();
                if !moved.translation.is_finite() || !moved.rotation.is_finite() {
                    anyhow::bail!(
                        "pose {}: the object's pose after closing is not finite",
                        pose.id
                    );
                }
                for link in &mut links {
                    link.hand_from_box = moved * link.hand_from_box;
                }
            }
            // Finite inputs can still overflow (a pose 1e308 m away): refuse, do not draw.
            if links.iter().any(|l| !l.hand_from_box.translation.is_finite()) {
                anyhow::bail!("pose {}: its closed hand lies beyond any finite place", pose.id);
            }
            pose.hand_boxes = Some(links);
        }
    }
    Ok(())
}
