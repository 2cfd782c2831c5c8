//! When the service brakes join the drive. The wheel motors' spring-applied multi-disc brakes
//! (`wheel.brake_torque_n_m` each) are asked for one of four things, every physics step:
//!
//! - **Parked** (the manoeuvre's brakes on): their whole torque, stopping each wheel and then
//!   holding it where it stopped.
//! - **Retarding**: driving downhill faster than the target, where the pump's braking through
//!   the motors does not hold the speed: with the drive braking at its relief and the machine
//!   `brake_overspeed_start_m_s` over its target they join, with a torque that grows linearly
//!   to their whole torque at `brake_overspeed_full_m_s` over, against each wheel's spin.
//! - **Holding** (hill-hold): commanded forward, a machine that has slowed under
//!   `hill_hold_speed_m_s` with the drive at its relief (it cannot climb), or that rolls back
//!   faster than that, is held on its brakes: each wheel at the angle where the hold began
//!   (a stall is a machine slowing at the relief; one speeding up from a hold is starting).
//!   A hill start: asked to move, the pump pushes against them and they let go once they no
//!   longer hold the machine back (their torque, as the engine reports it, has turned: the
//!   drive carries the machine). A start fails when the drive sits at its relief for 0.5 s
//!   without carrying it, or when a hold begins again within 2 s of letting go (the drive has
//!   the pressure but not the grip, on wheels in the air or spinning); then, as when asked to
//!   stand, the pump holds zero speed with the brakes instead of pushing against them, until
//!   the target stops asking the machine to move.
//! - **Released**.
//!
//! Applied, their torque builds with the first-order lag `brake_response_s`; released, they let
//! go at once.
//!
//! ```
//! use sim::drive::{BrakeMode, BrakeSense, ServiceBrakeSpec, ServiceBrakes};
//! let mut brakes = ServiceBrakes::new(ServiceBrakeSpec::shipped());
//! // Commanded forward at 1 m/s, rolling back at 0.1 m/s: held.
//! let sense = BrakeSense { target_speed_m_s: Some(1.0), speed_m_s: -0.1, drive_at_relief: true, drive_braking: false, held_torque_n_m: 0.0 };
//! let order = brakes.step(&sense, 0.0025);
//! assert_eq!(order.mode, BrakeMode::Holding);
//! ```

use super::lag_fraction;

/// The service brakes' assumed values (the chassis file's `[wheel]` and `[drive]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServiceBrakeSpec {
    /// Each wheel's brake torque, N·m.
    pub max_torque_n_m: f64,
    /// The time constant of the torque following its command, s.
    pub response_s: f64,
    /// Overspeed at which the brakes begin to join the drive, and at which they give their
    /// whole torque, m/s.
    pub overspeed_start_m_s: f64,
    pub overspeed_full_m_s: f64,
    /// The hill-hold's speed, m/s.
    pub hold_speed_m_s: f64,
}

impl ServiceBrakeSpec {
    /// The shipped chassis' brakes.
    pub fn shipped() -> Self {
        Self {
            max_torque_n_m: 1000.0,
            response_s: 0.05,
            overspeed_start_m_s: 0.05,
            overspeed_full_m_s: 0.25,
            hold_speed_m_s: 0.05,
        }
    }

    /// The brakes of a chassis description.
    pub fn from_chassis(chassis: &chassis_model::Chassis) -> Self {
        let d = chassis.description();
        Self {
            max_torque_n_m: d.wheel.brake_torque_n_m,
            response_s: d.drive.brake_response_s,
            overspeed_start_m_s: d.drive.brake_overspeed_start_m_s,
            overspeed_full_m_s: d.drive.brake_overspeed_full_m_s,
            hold_speed_m_s: d.drive.hill_hold_speed_m_s,
        }
    }
}

/// What the brakes are asked to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BrakeMode {
    #[default]
    Released,
    /// Against each wheel's spin, the drive not holding the speed downhill.
    Retarding,
    /// Hill-hold: each wheel held where the hold began.
    Holding,
    /// The manoeuvre's brakes: each wheel stopped, then held where it stopped.
    Parked,
}

/// What the brakes know of the machine this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrakeSense {
    /// The manoeuvre's target speed, m/s; `None` when its brakes are on (parked).
    pub target_speed_m_s: Option<f64>,
    /// The machine's forward speed, m/s.
    pub speed_m_s: f64,
    /// The drive's relief valve is open: it gives all the torque it can.
    pub drive_at_relief: bool,
    /// The drive's pressure is braking the machine (the motors pump against the pump).
    pub drive_braking: bool,
    /// The torque the brakes held on all six wheels over the last step, N·m, positive holding
    /// the machine back from rolling backwards.
    pub held_torque_n_m: f64,
}

/// What the brakes do this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrakeOrder {
    pub mode: BrakeMode,
    /// Each wheel's brake torque available this step, N·m (the lagged command).
    pub capacity_n_m: f64,
    /// The hold began this step: each wheel is to be held at its present angle.
    pub hold_started: bool,
    /// Held and not starting (asked to stand, or a start that failed): the pump holds zero
    /// speed with the brakes instead of pushing against them.
    pub pump_holds: bool,
}

/// The brakes' state: what they were asked for and the torque they have reached.
#[derive(Debug, Clone, PartialEq)]
pub struct ServiceBrakes {
    spec: ServiceBrakeSpec,
    mode: BrakeMode,
    /// The torque reached, as a fraction of the whole (0..1).
    applied: f64,
    /// The speed of the last step, m/s.
    last_speed_m_s: f64,
    /// How long since a hold last let go, s.
    since_release_s: Option<f64>,
    /// A failed start: held until the target no longer asks the machine to move.
    latched: bool,
    /// How long the drive has been at its relief while held and asked to move, s.
    at_relief_s: f64,
    /// How long the machine has been held while commanded forward, s.
    held_forward_s: f64,
}

/// A hill start whose drive has been at its relief this long without carrying the machine has
/// failed, s.
const STALL_AT_RELIEF_S: f64 = 0.5;
/// A hold that begins again within this time of letting go is a failed start, s.
const RESTART_S: f64 = 2.0;

impl ServiceBrakes {
    /// Released brakes.
    pub fn new(spec: ServiceBrakeSpec) -> Self {
        Self {
            spec,
            mode: BrakeMode::Released,
            applied: 0.0,
            last_speed_m_s: 0.0,
            since_release_s: None,
            latched: false,
            at_relief_s: 0.0,
            held_forward_s: 0.0,
        }
    }

    /// Brakes on with their whole torque, as the machine is assembled.
    pub fn applied(spec: ServiceBrakeSpec) -> Self {
        Self {
            spec,
            mode: BrakeMode::Parked,
            applied: 1.0,
            last_speed_m_s: 0.0,
            since_release_s: None,
            latched: false,
            at_relief_s: 0.0,
            held_forward_s: 0.0,
        }
    }

    pub fn mode(&self) -> BrakeMode {
        self.mode
    }

    /// The torque reached, as a fraction of the brakes' whole torque.
    pub fn applied_fraction(&self) -> f64 {
        self.applied
    }

    /// How long the machine has been held on its brakes while commanded forward, s (0 when
    /// it is not).
    pub fn held_forward_s(&self) -> f64 {
        self.held_forward_s
    }

    /// One step: what is asked of the brakes, and the torque they reach.
    pub fn step(&mut self, sense: &BrakeSense, dt_s: f64) -> BrakeOrder {
        let s = &self.spec;
        let before = self.mode;
        let (mode, demand) = match sense.target_speed_m_s {
            None => (BrakeMode::Parked, 1.0),
            Some(target) => {
                let v = sense.speed_m_s;
                let wants_to_move = target > s.hold_speed_m_s;
                // A hill start: asked to move, the pump pushes against the brakes, which let go
                // once they no longer hold the machine back (the drive carries it). A drive at
                // its relief that still cannot carry it for STALL_AT_RELIEF_S has failed to
                // start.
                let carried = sense.held_torque_n_m <= 0.0;
                if !wants_to_move {
                    self.latched = false;
                }
                if before == BrakeMode::Holding && wants_to_move && sense.drive_at_relief {
                    self.at_relief_s += dt_s;
                    if self.at_relief_s >= STALL_AT_RELIEF_S {
                        self.latched = true;
                    }
                } else {
                    self.at_relief_s = 0.0;
                }
                let holding =
                    before == BrakeMode::Holding && (self.latched || !(wants_to_move && carried));
                // Slowing to a stop with all the drive can give (not a hill start: that
                // speeds up from the hold).
                let stalls = wants_to_move
                    && v < s.hold_speed_m_s
                    && v < self.last_speed_m_s
                    && sense.drive_at_relief
                    && target - v > s.hold_speed_m_s
                    && before != BrakeMode::Holding;
                let rolls_back = v < -s.hold_speed_m_s && target >= 0.0;
                // Only once the drive brakes as hard as it can: brakes that acted while the
                // pump still drove would fight it (and lock the lightly loaded wheels).
                let over = v - target - s.overspeed_start_m_s;
                let drive_spent = sense.drive_braking && sense.drive_at_relief;
                if holding || stalls || rolls_back {
                    (BrakeMode::Holding, 1.0)
                } else if over > 0.0 && drive_spent {
                    let span = s.overspeed_full_m_s - s.overspeed_start_m_s;
                    (BrakeMode::Retarding, (over / span).min(1.0))
                } else {
                    (BrakeMode::Released, 0.0)
                }
            }
        };
        // A hold that begins again soon after the last one let go is a start that failed (the
        // drive has the pressure but not the grip): it stays until the target lets it.
        let hold_started = mode == BrakeMode::Holding && before != BrakeMode::Holding;
        if hold_started && self.since_release_s.is_some_and(|t| t < RESTART_S) {
            self.latched = true;
        }
        self.since_release_s = match (before, mode) {
            (BrakeMode::Holding, m) if m != BrakeMode::Holding => Some(0.0),
            _ => self.since_release_s.map(|t| t + dt_s),
        };
        if mode == BrakeMode::Released {
            self.applied = 0.0;
        } else {
            self.applied += (demand - self.applied) * lag_fraction(dt_s, s.response_s);
        }
        self.mode = mode;
        self.last_speed_m_s = sense.speed_m_s;
        let forward = sense.target_speed_m_s.is_some_and(|v| v > 0.0);
        self.held_forward_s = if mode == BrakeMode::Holding && forward {
            self.held_forward_s + dt_s
        } else {
            0.0
        };
        let starting = sense.target_speed_m_s.is_some_and(|t| t > s.hold_speed_m_s);
        BrakeOrder {
            mode,
            capacity_n_m: self.applied * s.max_torque_n_m,
            hold_started,
            pump_holds: mode == BrakeMode::Holding && (self.latched || !starting),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.0025;

    fn sense(target: Option<f64>, speed: f64, relief: bool, held: f64) -> BrakeSense {
        BrakeSense {
            target_speed_m_s: target,
            speed_m_s: speed,
            drive_at_relief: relief,
            drive_braking: false,
            held_torque_n_m: held,
        }
    }

    #[test]
    fn at_the_target_speed_the_brakes_stay_off() {
        let mut b = ServiceBrakes::new(ServiceBrakeSpec::shipped());
        for _ in 0..100 {
            let o = b.step(&sense(Some(2.5), 2.52, false, 0.0), DT);
            assert_eq!(o.mode, BrakeMode::Released);
            assert_eq!(o.capacity_n_m, 0.0);
        }
    }

    /// Overspeed with the drive braking at its relief: the brakes join in proportion, their
    /// torque following with its lag. Before the drive is spent they stay off.
    #[test]
    fn going_faster_than_the_drive_can_hold_the_brakes_join_in_proportion_with_their_lag() {
        let spec = ServiceBrakeSpec::shipped();
        let mut b = ServiceBrakes::new(spec);
        // Halfway between the start and the full overspeed: half the torque, in time.
        let v = 2.5 + 0.5 * (spec.overspeed_start_m_s + spec.overspeed_full_m_s);
        let mut spent = sense(Some(2.5), v, false, 0.0);
        assert_eq!(b.step(&spent, DT).mode, BrakeMode::Released);
        spent.drive_at_relief = true;
        spent.drive_braking = true;
        let first = b.step(&spent, DT);
        assert_eq!(first.mode, BrakeMode::Retarding);
        assert!(first.capacity_n_m < 0.1 * spec.max_torque_n_m, "{first:?}");
        let mut last = first;
        for _ in 0..(10.0 * spec.response_s / DT) as usize {
            last = b.step(&spent, DT);
        }
        assert!(
            (last.capacity_n_m - 0.5 * spec.max_torque_n_m).abs() < 1.0,
            "{last:?}"
        );
    }

    /// A climb the drive cannot make: slowing to a stop at its relief, the machine is held,
    /// and stays held while the brakes hold it back; it goes once the drive carries the load.
    #[test]
    fn a_machine_that_cannot_climb_is_held_until_the_drive_carries_it() {
        let mut b = ServiceBrakes::new(ServiceBrakeSpec::shipped());
        assert_eq!(
            b.step(&sense(Some(1.0), 0.3, true, 0.0), DT).mode,
            BrakeMode::Released
        );
        // Speeding up at the relief from under the hold speed is a start, not a stall.
        let mut start = ServiceBrakes::new(ServiceBrakeSpec::shipped());
        start.step(&sense(Some(1.0), 0.01, true, 0.0), DT);
        assert_eq!(
            start.step(&sense(Some(1.0), 0.02, true, 0.0), DT).mode,
            BrakeMode::Released
        );
        let o = b.step(&sense(Some(1.0), 0.04, true, 0.0), DT);
        assert_eq!(o.mode, BrakeMode::Holding);
        assert!(o.hold_started);
        // Holding 1.4 kN·m against rolling back, the drive pushing, not yet at its relief:
        // held, the pump pushing.
        let o = b.step(&sense(Some(1.0), 0.0, false, 1400.0), DT);
        assert_eq!(o.mode, BrakeMode::Holding);
        assert!(!o.hold_started && !o.pump_holds);
        // The drive now pulls harder than the slope: released.
        let o = b.step(&sense(Some(1.0), 0.0, false, -50.0), DT);
        assert_eq!(o.mode, BrakeMode::Released);
        // Stalling again within 2 s is a failed start: held, and it stays held although the
        // drive could carry the load, until the target stops asking for speed.
        b.step(&sense(Some(1.0), 0.03, true, 0.0), DT);
        let o = b.step(&sense(Some(1.0), -0.06, true, 0.0), DT);
        assert!(o.hold_started);
        for _ in 0..1000 {
            let o = b.step(&sense(Some(1.0), 0.0, false, -50.0), DT);
            assert_eq!(o.mode, BrakeMode::Holding);
            assert!(o.pump_holds);
        }
        b.step(&sense(Some(0.0), 0.0, false, -50.0), DT);
        assert_eq!(
            b.step(&sense(Some(1.0), 0.0, false, -50.0), DT).mode,
            BrakeMode::Released
        );
        // A start at the relief that does not carry the machine for 0.5 s fails: latched.
        let mut weak = ServiceBrakes::new(ServiceBrakeSpec::shipped());
        weak.step(&sense(Some(1.0), -0.06, true, 0.0), DT);
        for _ in 0..(0.5 / DT) as usize + 1 {
            weak.step(&sense(Some(1.0), 0.0, true, 300.0), DT);
        }
        let o = weak.step(&sense(Some(1.0), 0.0, true, -10.0), DT);
        assert!(o.mode == BrakeMode::Holding && o.pump_holds, "{o:?}");
    }

    #[test]
    fn rolling_back_while_commanded_forward_is_held_and_a_stop_asked_for_stays_held() {
        let mut b = ServiceBrakes::new(ServiceBrakeSpec::shipped());
        let o = b.step(&sense(Some(0.0), -0.06, false, 0.0), DT);
        assert_eq!(o.mode, BrakeMode::Holding);
        // Asked to stand, the hold stays whatever the drive does.
        let o = b.step(&sense(Some(0.0), 0.0, false, -100.0), DT);
        assert_eq!(o.mode, BrakeMode::Holding);
    }

    #[test]
    fn parked_the_brakes_give_their_whole_torque_and_released_let_go_at_once() {
        let spec = ServiceBrakeSpec::shipped();
        let mut b = ServiceBrakes::applied(spec);
        let o = b.step(&sense(None, 0.0, false, 0.0), DT);
        assert_eq!(
            (o.mode, o.capacity_n_m),
            (BrakeMode::Parked, spec.max_torque_n_m)
        );
        let o = b.step(&sense(Some(1.0), 0.5, false, 0.0), DT);
        assert_eq!((o.mode, o.capacity_n_m), (BrakeMode::Released, 0.0));
    }
}
