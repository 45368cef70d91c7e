//! Physics trial of the Pisa/IIT SoftHand closing on an object, on rapier3d (issue 5).
