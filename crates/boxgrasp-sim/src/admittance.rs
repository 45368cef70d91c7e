//! The admittance wrist (issue 17): the compliant wrist's spring-damper integrated by us, as an
//! arm under admittance control with a wrist force-torque sensor does it, instead of by rapier's
//! solver.
//!
//! The hand is one rigid body of the hand file's mass and inertia (about its centre of mass, the
//! palm box's centre), pulled to the wrist's pose by the wrist's springs and dampers and driven
//! by the wrench the object's contacts applied to the hand in the last step
//! ([`crate::contact_wrench`]); its new pose is where the palm is in the world at the end of the
//! next step. The hand itself never moves in the simulation: the trial runs in the palm's frame
//! and moves the world around it ([`crate::moving_frame`]), so the fingers keep the fixed palm's
//! fixed roots and 7-DoF multibodies (the coupled model's free roots tripled their mass-matrix
//! cost, BENCHMARKS.md) and nothing is teleported.
//!
//! What it leaves out: the fingers' inertial reaction on the palm. Their forces on the palm are
//! internal to the hand, so the whole hand's centre of mass still obeys the external wrench
//! exactly; only the palm's counter-rotation against the closing fingers is lost (0.3 rad with a
//! free palm, small against 20 N m/rad). The one-step lag of the measured wrench is a real
//! controller's too. The update is backward Euler, per axis: with 20 N m/rad on about
//! 5e-4 kg m^2 the rotation's natural frequency is about 190 rad/s, which explicit Euler at a
//! 5 ms step would not hold; a steady wrench settles at exactly `F / k`. The rotations are
//! hundredths of a radian, so the hand's principal axes are taken along the wrist's.
//!
//! The measured wrench goes through a first-order low-pass of [`WRENCH_TIME_CONSTANT_S`], as an
//! admittance controller filters its force-torque sensor. Without it the loop is unstable once
//! the hand holds an object of more inertia than its own: the wrench of a step carries the held
//! object's reaction to the palm's last acceleration, `-m_o a`, fed back a step late, so an
//! alternating mode grows by `m_o / m_hand` a step; the PaCMan cup (364 g, about 1e-3 kg m^2
//! about the hand's centre of mass against the hand's 5.4e-4) made the palm swing by up to
//! 78 mm. In continuous time the filtered loop is stable for any load (the Routh condition of
//! `I_h tau s^3 + (I_h + I_o + c tau) s^2 + (c + k tau) s + k`), and the filter leaves the
//! steady deflection `F / k` as it is.

use boxgrasp::math::{Quat, Vec3};

use crate::config::Wrist;

/// The time constant of the measured wrench's low-pass, s: 50 ms, 10 steps of 5 ms (a cut-off
/// of 3.2 Hz, below the wrist's own 5 Hz: the loop stays stable, the hand answers slower).
/// Chosen on the PaCMan kettle (2.4 kg, pressed into the table by the fingers): 20 / 50 /
/// 100 ms held 47 (4 invalid) / 50 / 46 of its 80 poses, the palm's largest excursion 146 /
/// 115 / 86 mm (BENCHMARKS.md, "Compliant wrist").
pub const WRENCH_TIME_CONSTANT_S: f64 = 0.05;

/// The hand's offset from the wrist and its velocity, in the wrist frame.
#[derive(Clone, Debug)]
pub struct Admittance {
    mass_kg: f64,
    inertia_kg_m2: Vec3,
    stiffness_n_m: f64,
    damping_n_s_m: f64,
    rotational_stiffness_n_m_rad: f64,
    rotational_damping_n_m_s_rad: Vec3,
    /// The hand's centre of mass in the palm frame, m.
    center_of_mass_m: Vec3,
    /// How far the centre of mass is from its place at the wrist, m.
    displacement_m: Vec3,
    velocity_m_s: Vec3,
    /// The palm's rotation from the wrist's orientation.
    rotation: Quat,
    angular_velocity_rad_s: Vec3,
    /// The measured wrench after the low-pass, wrist frame.
    force_n: Vec3,
    torque_n_m: Vec3,
}

impl Admittance {
    /// At rest at the wrist, with the hand's centre of mass at `center_of_mass_m` (palm frame).
    pub fn new(wrist: &Wrist, center_of_mass_m: Vec3) -> Self {
        let c_rot = wrist.rotational_damping_n_m_s_rad();
        Self {
            mass_kg: wrist.hand_mass_kg,
            inertia_kg_m2: Vec3::from_array(wrist.hand_inertia_kg_m2),
            stiffness_n_m: wrist.stiffness_n_m,
            damping_n_s_m: wrist.damping_n_s_m(),
            rotational_stiffness_n_m_rad: wrist.rotational_stiffness_n_m_rad,
            rotational_damping_n_m_s_rad: Vec3::from_array(c_rot),
            center_of_mass_m,
            displacement_m: Vec3::ZERO,
            velocity_m_s: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            angular_velocity_rad_s: Vec3::ZERO,
            force_n: Vec3::ZERO,
            torque_n_m: Vec3::ZERO,
        }
    }

    /// One step of `dt_s` under a measured force (N) and torque about the centre of mass (N m),
    /// both in the wrist frame: the low-pass (backward Euler, `f' = f + dt / (tau + dt) (F - f)`),
    /// then backward Euler on `m a = f - k x - c v` per axis:
    /// `v' = (m v + dt (f - k x)) / (m + dt c + dt^2 k)`, `x' = x + dt v'`.
    pub fn step(&mut self, force_n: Vec3, torque_n_m: Vec3, dt_s: f64) {
        let alpha = dt_s / (WRENCH_TIME_CONSTANT_S + dt_s);
        self.force_n += alpha * (force_n - self.force_n);
        self.torque_n_m += alpha * (torque_n_m - self.torque_n_m);
        self.integrate(self.force_n, self.torque_n_m, dt_s);
    }

    /// The hand's dynamics over `dt_s` under the filtered wrench.
    fn integrate(&mut self, force_n: Vec3, torque_n_m: Vec3, dt_s: f64) {
        let (m, k, c) = (self.mass_kg, self.stiffness_n_m, self.damping_n_s_m);
        let v = (m * self.velocity_m_s + dt_s * (force_n - k * self.displacement_m))
            / (m + dt_s * c + dt_s * dt_s * k);
        self.velocity_m_s = v;
        self.displacement_m += dt_s * v;
        let (i, k, c) = (
            self.inertia_kg_m2,
            self.rotational_stiffness_n_m_rad,
            self.rotational_damping_n_m_s_rad,
        );
        let angle = self.rotation.to_scaled_axis();
        let w = (i * self.angular_velocity_rad_s + dt_s * (torque_n_m - k * angle))
            / (i + dt_s * c + dt_s * dt_s * k);
        self.angular_velocity_rad_s = w;
        self.rotation = (Quat::from_scaled_axis(dt_s * w) * self.rotation).normalize();
    }

    /// The hand's centre of mass in the palm frame, m.
    pub fn center_of_mass_m(&self) -> Vec3 {
        self.center_of_mass_m
    }

    /// The palm frame in the wrist frame: its rotation, and the translation that puts the
    /// centre of mass at its displacement.
    pub fn wrist_from_palm(&self) -> (Vec3, Quat) {
        let c = self.center_of_mass_m;
        (c + self.displacement_m - self.rotation * c, self.rotation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wrist() -> Wrist {
        Wrist::default()
    }

    /// A steady force and torque: the hand settles at F / k and tau / k_rot, critically damped
    /// (the filter's lag overshoots by under 5%).
    #[test]
    fn a_steady_wrench_settles_at_its_spring_deflection() {
        let w = wrist();
        let com = Vec3::new(-0.01, -0.041, -0.014);
        let mut a = Admittance::new(&w, com);
        let (force, torque) = (Vec3::new(2.0, -1.0, 5.0), Vec3::new(0.0, 0.1, -0.05));
        let mut peak: f64 = 0.0;
        for _ in 0..400 {
            a.step(force, torque, 0.005);
            peak = peak.max(a.displacement_m.z);
        }
        let x = force / w.stiffness_n_m;
        assert!((a.displacement_m - x).length() < 1e-9, "{:?} vs {x:?}", a.displacement_m);
        assert!(peak <= x.z * (1.0 + 0.05), "overshoot {peak} past {}", x.z);
        let angle = a.rotation.to_scaled_axis();
        let theta = torque / w.rotational_stiffness_n_m_rad;
        assert!((angle - theta).length() < 1e-6, "{angle:?} vs {theta:?}");
        // The centre of mass sits at its displacement whatever the palm's rotation.
        let (t, q) = a.wrist_from_palm();
        assert!((q * com + t - (com + x)).length() < 1e-12);
    }

    /// No wrench, no motion: the palm stays exactly at the wrist.
    #[test]
    fn without_a_wrench_the_palm_stays_exactly_at_the_wrist() {
        let mut a = Admittance::new(&wrist(), Vec3::new(-0.01, -0.041, -0.014));
        for _ in 0..100 {
            a.step(Vec3::ZERO, Vec3::ZERO, 0.005);
        }
        assert_eq!(a.wrist_from_palm(), (Vec3::ZERO, Quat::IDENTITY));
    }

    /// Stable where explicit Euler is not: a stiff rotation (20 N m/rad on 5.4e-4 kg m^2,
    /// about 190 rad/s) kicked and left alone decays at the 5 ms step and at a 50 ms one.
    #[test]
    fn a_kicked_hand_comes_back_at_any_step() {
        for dt in [0.005, 0.05] {
            let mut a = Admittance::new(&wrist(), Vec3::ZERO);
            a.step(Vec3::new(50.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0), dt);
            for _ in 0..(2.0 / dt) as usize {
                a.step(Vec3::ZERO, Vec3::ZERO, dt);
            }
            let (t, q) = a.wrist_from_palm();
            assert!(t.length() < 1e-6 && q.to_scaled_axis().length() < 1e-6, "{dt}: {t:?} {q:?}");
        }
    }

    /// A held object of `ratio` times the hand's mass and inertia, rigid with the palm: the
    /// measured wrench is a steady push plus the object's reaction to the palm's acceleration
    /// of the step before. With the filter the hand settles at the push's deflection for loads
    /// up to 10 times its own; on the raw wrench it swings off.
    fn held_object(ratio: f64, filtered: bool) -> (Vec3, f64) {
        let w = wrist();
        let mut a = Admittance::new(&w, Vec3::ZERO);
        let i_hand = Vec3::from_array(w.hand_inertia_kg_m2);
        let (push, twist) = (Vec3::new(0.0, 0.0, 3.0), Vec3::new(0.0, 0.05, 0.0));
        let dt = 0.005;
        let (mut v, mut w_prev) = (Vec3::ZERO, Vec3::ZERO);
        let (mut force, mut torque) = (push, twist);
        let mut largest: f64 = 0.0;
        for _ in 0..(3.0 / dt) as usize {
            if filtered {
                a.step(force, torque, dt);
            } else {
                a.integrate(force, torque, dt);
            }
            let accel = (a.velocity_m_s - v) / dt;
            let alpha = (a.angular_velocity_rad_s - w_prev) / dt;
            (v, w_prev) = (a.velocity_m_s, a.angular_velocity_rad_s);
            force = push - ratio * w.hand_mass_kg * accel;
            torque = twist - ratio * i_hand * alpha;
            largest = largest.max(a.displacement_m.length());
        }
        (a.displacement_m - push / w.stiffness_n_m, largest)
    }

    #[test]
    fn a_held_object_heavier_than_the_hand_leaves_it_stable() {
        let settle = 3.0 / Wrist::default().stiffness_n_m;
        for ratio in [0.5, 2.0, 10.0] {
            let (off, largest) = held_object(ratio, true);
            assert!(off.length() < 1e-3 * settle, "{ratio}: {off:?} off");
            assert!(largest < 1.5 * settle, "{ratio}: swung to {largest} m");
        }
        let (_, largest) = held_object(2.0, false);
        assert!(largest > 10.0 * settle, "unfiltered: {largest} m");
    }
}
