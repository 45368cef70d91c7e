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
//!
//! The filter does not make the loop passive: against a stiff environment (a heavy object
//! pressed into the table, a bounce that lasts a step or two) the wrench of a step moves the palm
//! in the next, after the contact has changed, and the hand can give the object more energy than
//! it ever took from it (the kettle's 7 cm swings, BENCHMARKS.md, "Why it still swings"). So the
//! wrench port carries a time-domain passivity observer and controller (Hannaford & Ryu 2002;
//! Ryu, Kwon & Hannaford 2004): each step it adds the work the object really did on the hand,
//! the measured wrench times the palm's motion during the step that measured it, and takes off
//! what the continuous spring-damper would hold (`m v^2 / 2 + k x^2 / 2`, per axis and rotation)
//! and would have dissipated (`c v^2 dt` of every step). A negative balance is energy the
//! discrete loop made; the controller then takes just that much out of the hand's kinetic energy
//! (a damping impulse against its velocity) before the next step. It never acts under a steady
//! or slowly varying wrench (there the filter's lag only makes the balance positive), so the
//! steady deflection stays exactly `F / k`.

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
    /// The passivity observer: the work the measured wrench did on the hand, less the damper's
    /// dissipation, J (the stored energy is taken off when it is read, [`Self::observed_j`]; what
    /// the controller takes out is not counted, so its impulse brings the balance back up).
    port_work_j: f64,
    /// Whether the passivity controller acts (off only in tests, to show what it prevents).
    passivity_control: bool,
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
            port_work_j: 0.0,
            passivity_control: true,
        }
    }

    /// One step of `dt_s` under a measured force (N) and torque about the centre of mass (N m),
    /// both in the wrist frame: the low-pass (backward Euler, `f' = f + dt / (tau + dt) (F - f)`),
    /// then backward Euler on `m a = f - k x - c v` per axis:
    /// `v' = (m v + dt (f - k x)) / (m + dt c + dt^2 k)`, `x' = x + dt v'`.
    ///
    /// Before the update, the passivity observer adds the work the measured wrench did over the
    /// step that measured it (the palm moved by `dt v`, `dt w` in it: the current velocities) and
    /// the controller takes out of the kinetic energy whatever the hand holds beyond that work.
    pub fn step(&mut self, force_n: Vec3, torque_n_m: Vec3, dt_s: f64) {
        self.port_work_j +=
            dt_s * (force_n.dot(self.velocity_m_s) + torque_n_m.dot(self.angular_velocity_rad_s));
        let observed = self.observed_j();
        if observed < 0.0 && self.passivity_control {
            self.dissipate(-observed);
        }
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
        self.port_work_j -= dt_s * c * v.length_squared();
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
        self.port_work_j -= dt_s * (c * w * w).element_sum();
    }

    /// The hand's kinetic energy, J.
    fn kinetic_j(&self) -> f64 {
        let w = self.angular_velocity_rad_s;
        0.5 * (self.mass_kg * self.velocity_m_s.length_squared()
            + (self.inertia_kg_m2 * w * w).element_sum())
    }

    /// The energy the spring-damper would hold, kinetic and in the springs, J.
    fn stored_j(&self) -> f64 {
        let angle = self.rotation.to_scaled_axis();
        self.kinetic_j()
            + 0.5
                * (self.stiffness_n_m * self.displacement_m.length_squared()
                    + self.rotational_stiffness_n_m_rad * angle.length_squared())
    }

    /// The passivity observer's balance, J: the work the object did on the hand, less what the
    /// hand holds and its damper dissipated. Negative: the discrete loop made that much energy.
    fn observed_j(&self) -> f64 {
        self.port_work_j - self.stored_j()
    }

    /// The passivity controller: a damping impulse against the hand's velocity (linear and
    /// angular scaled alike) that dissipates `energy_j` of its kinetic energy, or all of it when
    /// it holds less (the rest stays in the balance for the next steps).
    fn dissipate(&mut self, energy_j: f64) {
        let kinetic = self.kinetic_j();
        if kinetic <= 0.0 {
            return;
        }
        // What it takes out leaves the hand, so the balance rises by it (to zero, or towards it).
        let scale = (1.0 - energy_j / kinetic).max(0.0).sqrt();
        self.velocity_m_s *= scale;
        self.angular_velocity_rad_s *= scale;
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
    /// about 190 rad/s) kicked and left alone decays at the 5 ms step and at a 50 ms one. The
    /// integration's test, so without the passivity controller; with it the hand comes back too,
    /// slower: the kick was measured while the hand stood still, so by the port's balance it did
    /// no work, and the controller takes the kinetic energy the spring would give back every step
    /// (an overdamped return, `x' = x (1 - dt^2 k / (m + dt c + dt^2 k))` a step: 0.27 s at 5 ms).
    #[test]
    fn a_kicked_hand_comes_back_at_any_step() {
        for (dt, passivity_control, within) in
            [(0.005, false, 1e-6), (0.05, false, 1e-6), (0.005, true, 1e-5), (0.05, true, 1e-6)]
        {
            let mut a = Admittance::new(&wrist(), Vec3::ZERO);
            a.passivity_control = passivity_control;
            a.step(Vec3::new(50.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0), dt);
            for _ in 0..(2.0 / dt) as usize {
                a.step(Vec3::ZERO, Vec3::ZERO, dt);
            }
            let (t, q) = a.wrist_from_palm();
            let off = t.length().max(q.to_scaled_axis().length());
            assert!(off < within, "{dt}, {passivity_control}: {t:?} {q:?}");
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

    /// The hand pushed with 3 N into a stiff wall 1 mm away (1e5 N/m, 200 times the wrist's
    /// spring: a heavy object pressed into the table), the wall's force measured a step late as
    /// the trial measures the contacts' wrench. The whole system's energy (the hand's, its
    /// spring's, the wall's, and the push's potential `-F x`) starts at 0 and can only fall: the
    /// damper dissipates and nothing else supplies any. Without the passivity controller the
    /// lagged loop gains energy and keeps bouncing off the wall; with it, the energy never rises
    /// above its start and the hand settles where the forces balance.
    fn against_a_stiff_wall(passivity_control: bool) -> (f64, Vec3) {
        let w = wrist();
        let mut a = Admittance::new(&w, Vec3::ZERO);
        a.passivity_control = passivity_control;
        let (push, wall_m, k_wall) = (3.0, 1e-3, 1e5);
        let wall = |x: f64| if x > wall_m { k_wall * (x - wall_m) } else { 0.0 };
        let energy = |a: &Admittance| {
            let x = a.displacement_m.x;
            let spring = if x > wall_m { 0.5 * k_wall * (x - wall_m).powi(2) } else { 0.0 };
            a.stored_j() + spring - push * x
        };
        let mut highest = f64::NEG_INFINITY;
        for _ in 0..2000 {
            let force = push - wall(a.displacement_m.x);
            a.step(Vec3::new(force, 0.0, 0.0), Vec3::ZERO, 0.005);
            highest = highest.max(energy(&a));
        }
        (highest, a.displacement_m)
    }

    #[test]
    fn a_stiff_lagged_contact_gains_no_energy_with_the_passivity_controller() {
        let (highest, x) = against_a_stiff_wall(false);
        assert!(highest > 1e-3, "without the controller: {highest} J at most");
        let (highest, x_pc) = against_a_stiff_wall(true);
        assert!(highest <= 0.0, "with the controller: {highest} J");
        let settled = (3.0 + 1e5 * 1e-3) / (1e5 + Wrist::default().stiffness_n_m);
        assert!((x_pc - Vec3::new(settled, 0.0, 0.0)).length() < 1e-9, "{x_pc:?} vs {settled}");
        assert!((x.x - settled).abs() > 1e-4, "without: {x:?} settled");
    }
}
