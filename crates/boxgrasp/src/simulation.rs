//! The physics-trial interface: a pose and an object in, a trial result out. `boxgrasp-sim`
//! implements it on rapier3d; another engine can implement it too.
