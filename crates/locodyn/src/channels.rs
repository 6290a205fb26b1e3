//! Output channels, each described once: its name, its unit, the physical quantity and the part
//! of the model it belongs to.
//!
//! A model writes its channels through a [`ChannelWriter`]: the same code, run once in
//! *describe* mode, collects the [`ChannelDesc`]s, and after every step in *record* mode writes
//! the values in the same order, so names and values cannot drift apart. Record mode neither
//! allocates nor builds names (the name is a closure called only when describing).
//!
//! Outputs (plots, reports, duty cycles, study metrics) select channels by [`Entity`] and
//! [`Quantity`], never by parsing names. The names are part of the output schema (CSV headers,
//! `summary.json`) and stay as they are.

use serde::{Deserialize, Serialize};

/// Unit of a channel (SI).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Unit {
    /// Newton, N.
    Newton,
    /// Metre, m.
    Metre,
    /// Metre per second, m/s.
    MetrePerSecond,
    /// Metre per second squared, m/s².
    MetrePerSecondSquared,
    /// Radian per second, rad/s.
    RadianPerSecond,
    /// Newton metre (torque), N·m.
    NewtonMetre,
    /// Dimensionless, 1.
    Dimensionless,
}

impl Unit {
    /// Display text of the unit, e.g. `m/s²`; `1` for dimensionless values.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Newton => "N",
            Unit::Metre => "m",
            Unit::MetrePerSecond => "m/s",
            Unit::MetrePerSecondSquared => "m/s²",
            Unit::RadianPerSecond => "rad/s",
            Unit::NewtonMetre => "N·m",
            Unit::Dimensionless => "1",
        }
    }
}

impl std::fmt::Display for Unit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.symbol())
    }
}

/// End of a traction-motor rotor that a bearing sits at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BearingEnd {
    /// Drive end (pinion side).
    De,
    /// Non-drive end.
    Nde,
}

impl BearingEnd {
    /// Both ends, drive end first (the order of the channels and bearing reports).
    pub const BOTH: [BearingEnd; 2] = [BearingEnd::De, BearingEnd::Nde];

    /// `de` or `nde`, as in channel names and bearing ids.
    pub fn as_str(self) -> &'static str {
        match self {
            BearingEnd::De => "de",
            BearingEnd::Nde => "nde",
        }
    }

    /// Parses `de` or `nde`.
    pub fn parse(s: &str) -> Option<BearingEnd> {
        match s {
            "de" => Some(BearingEnd::De),
            "nde" => Some(BearingEnd::Nde),
            _ => None,
        }
    }
}

/// The part of the model a channel belongs to. Numbers are 1-based, as in the channel names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Entity {
    /// Wheel `i` (its contact with the rail, or the wheel of the single-wheel model).
    Wheel(usize),
    /// The car body.
    CarBody,
    /// Bogie frame `i`.
    Bogie(usize),
    /// Wheelset `i`.
    Wheelset(usize),
    /// Gear pair `i` (of wheelset `i`).
    Gear(usize),
    /// Traction motor housing `i`.
    Motor(usize),
    /// Rotor of traction motor `i`.
    Rotor(usize),
    /// The traction drive as a whole (the torque command common to every motor).
    Drive,
    /// Motor bearing at one end of motor `motor`'s rotor.
    Bearing {
        /// Motor number, from 1.
        motor: usize,
        /// Rotor end.
        end: BearingEnd,
    },
    /// Roller `roller` of a motor bearing.
    Roller {
        /// Motor number, from 1.
        motor: usize,
        /// Rotor end.
        end: BearingEnd,
        /// Roller number, from 1.
        roller: usize,
    },
    /// The sprung mass of the single-wheel model.
    SprungMass,
}

impl Entity {
    /// Number of the wheel, wheelset, gear, motor or rotor this entity belongs to (the motor of a
    /// bearing or roller); `None` for the car body, the drive and the sprung mass.
    pub fn number(self) -> Option<usize> {
        match self {
            Entity::Wheel(i)
            | Entity::Bogie(i)
            | Entity::Wheelset(i)
            | Entity::Gear(i)
            | Entity::Motor(i)
            | Entity::Rotor(i) => Some(i),
            Entity::Bearing { motor, .. } | Entity::Roller { motor, .. } => Some(motor),
            Entity::CarBody | Entity::Drive | Entity::SprungMass => None,
        }
    }

    /// Human-readable name, e.g. `wheel 1`, `bearing 1-de`, `roller 1 of bearing 2-nde`.
    pub fn label(self) -> String {
        match self {
            Entity::Wheel(i) => format!("wheel {i}"),
            Entity::CarBody => "car body".into(),
            Entity::Bogie(i) => format!("bogie {i}"),
            Entity::Wheelset(i) => format!("wheelset {i}"),
            Entity::Gear(i) => format!("gear {i}"),
            Entity::Motor(i) => format!("motor {i}"),
            Entity::Rotor(i) => format!("rotor {i}"),
            Entity::Drive => "traction motor".into(),
            Entity::Bearing { motor, end } => format!("bearing {motor}-{}", end.as_str()),
            Entity::Roller { motor, end, roller } => {
                format!("roller {roller} of bearing {motor}-{}", end.as_str())
            }
            Entity::SprungMass => "sprung mass".into(),
        }
    }
}

/// Physical quantity of a channel; each has one unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Wheel–rail normal force, N (positive in compression).
    RailForce,
    /// Rail displacement under the wheel, m (positive downward).
    RailDisplacement,
    /// Excitation at the contact: irregularity plus defect radius reduction, m.
    Excitation,
    /// Vertical displacement, m (positive downward).
    Displacement,
    /// Vertical acceleration, m/s² (positive downward).
    Acceleration,
    /// Forward speed, m/s.
    Speed,
    /// Angular speed, rad/s.
    AngularSpeed,
    /// Torque, N·m.
    Torque,
    /// Longitudinal wheel–rail creep force, N.
    CreepForce,
    /// Gear mesh (tooth normal) force, N.
    MeshForce,
    /// Force on the housing through a bearing, forward component, N.
    BearingForceX,
    /// Force on the housing through a bearing, downward component, N.
    BearingForceZ,
    /// Inner-race contact load of a roller, N.
    RollerLoad,
    /// Inner-race friction force of a roller, N.
    RollerFriction,
    /// Cage angular speed, rad/s.
    CageSpeed,
    /// Fatigue damage ratio of the last step, Lundberg–Palmgren, 1.
    DamageRatioLp,
    /// Fatigue damage ratio of the last step, ISO 281, 1.
    DamageRatioIso,
}

impl Quantity {
    /// Unit of the quantity.
    pub fn unit(self) -> Unit {
        match self {
            Quantity::RailForce
            | Quantity::CreepForce
            | Quantity::MeshForce
            | Quantity::BearingForceX
            | Quantity::BearingForceZ
            | Quantity::RollerLoad
            | Quantity::RollerFriction => Unit::Newton,
            Quantity::RailDisplacement | Quantity::Excitation | Quantity::Displacement => {
                Unit::Metre
            }
            Quantity::Acceleration => Unit::MetrePerSecondSquared,
            Quantity::Speed => Unit::MetrePerSecond,
            Quantity::AngularSpeed | Quantity::CageSpeed => Unit::RadianPerSecond,
            Quantity::Torque => Unit::NewtonMetre,
            Quantity::DamageRatioLp | Quantity::DamageRatioIso => Unit::Dimensionless,
        }
    }

    /// Human-readable name, e.g. `rail force`.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::RailForce => "rail force",
            Quantity::RailDisplacement => "rail displacement",
            Quantity::Excitation => "excitation",
            Quantity::Displacement => "displacement",
            Quantity::Acceleration => "acceleration",
            Quantity::Speed => "speed",
            Quantity::AngularSpeed => "speed",
            Quantity::Torque => "torque",
            Quantity::CreepForce => "creep force",
            Quantity::MeshForce => "mesh force",
            Quantity::BearingForceX => "force x",
            Quantity::BearingForceZ => "force z",
            Quantity::RollerLoad => "load",
            Quantity::RollerFriction => "friction",
            Quantity::CageSpeed => "cage speed",
            Quantity::DamageRatioLp => "damage ratio (L–P)",
            Quantity::DamageRatioIso => "damage ratio (ISO 281)",
        }
    }
}

/// Description of one output channel.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChannelDesc {
    /// Name with unit suffix, e.g. `wheel_1_rail_force_n` (CSV header, `summary.json`).
    pub name: String,
    /// Unit of the values.
    pub unit: Unit,
    /// What is measured.
    pub quantity: Quantity,
    /// Where.
    pub entity: Entity,
}

impl ChannelDesc {
    /// Whether this is `quantity` of `entity`.
    pub fn is(&self, entity: Entity, quantity: Quantity) -> bool {
        self.entity == entity && self.quantity == quantity
    }

    /// Human-readable label, e.g. `wheel 1 rail force`.
    pub fn label(&self) -> String {
        format!("{} {}", self.entity.label(), self.quantity.label())
    }
}

/// Position of the channel that is `quantity` of `entity`, if any.
pub fn find(channels: &[ChannelDesc], entity: Entity, quantity: Quantity) -> Option<usize> {
    channels.iter().position(|c| c.is(entity, quantity))
}

/// Whether a channel is one of the key channels of the paper's Figures 5–9 (docs/paper.md §3.1):
/// the wheel–rail force and the accelerations of wheel 1, wheelset 1, motor 1, the car body
/// (or the single-wheel sprung mass), the mesh force of gear 1, the forces and damage ratios of
/// bearing 1-de and the load of its first roller. Selected by description, not by name.
pub fn is_key(c: &ChannelDesc) -> bool {
    let de1 = Entity::Bearing {
        motor: 1,
        end: BearingEnd::De,
    };
    let roller1 = Entity::Roller {
        motor: 1,
        end: BearingEnd::De,
        roller: 1,
    };
    c.is(Entity::Wheel(1), Quantity::RailForce)
        || c.is(Entity::Wheel(1), Quantity::Acceleration)
        || c.is(Entity::Wheelset(1), Quantity::Acceleration)
        || c.is(Entity::Motor(1), Quantity::Acceleration)
        || c.is(Entity::CarBody, Quantity::Acceleration)
        || c.is(Entity::SprungMass, Quantity::Acceleration)
        || c.is(Entity::Gear(1), Quantity::MeshForce)
        || c.is(de1, Quantity::BearingForceX)
        || c.is(de1, Quantity::BearingForceZ)
        || c.is(de1, Quantity::DamageRatioLp)
        || c.is(de1, Quantity::DamageRatioIso)
        || c.is(roller1, Quantity::RollerLoad)
}

/// Whether `name` matches the glob `pattern`: `*` matches any text (also none), `?` one
/// character, everything else itself (case-sensitive), over the whole name.
pub fn glob_match(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    // Iterative matcher with backtracking to the last `*` (linear in practice).
    let (mut i, mut j) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while j < n.len() {
        if i < p.len() && (p[i] == '?' || p[i] == n[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some((i, j));
            i += 1;
        } else if let Some((si, sj)) = star {
            i = si + 1;
            j = sj + 1;
            star = Some((si, sj + 1));
        } else {
            return false;
        }
    }
    p[i..].iter().all(|c| *c == '*')
}

enum Mode<'a> {
    Describe(&'a mut Vec<ChannelDesc>),
    Record { out: &'a mut [f64], next: usize },
}

/// Where a model writes its channels: descriptions ([`ChannelWriter::describe`]) or values
/// ([`ChannelWriter::record`]), from the same code.
pub struct ChannelWriter<'a> {
    mode: Mode<'a>,
}

impl<'a> ChannelWriter<'a> {
    /// A writer that appends the description of every channel to `descs`.
    pub fn describe(descs: &'a mut Vec<ChannelDesc>) -> Self {
        ChannelWriter {
            mode: Mode::Describe(descs),
        }
    }

    /// A writer that stores the values in `out`, in order. `out` must have room for every
    /// channel (its length is the number of described channels).
    pub fn record(out: &'a mut [f64]) -> Self {
        ChannelWriter {
            mode: Mode::Record { out, next: 0 },
        }
    }

    /// Writes one channel: `quantity` of `entity`, named `name()` (called only when
    /// describing), with the value `value` (used only when recording).
    #[inline]
    pub fn channel(
        &mut self,
        entity: Entity,
        quantity: Quantity,
        name: impl FnOnce() -> String,
        value: f64,
    ) {
        match &mut self.mode {
            Mode::Describe(descs) => descs.push(ChannelDesc {
                name: name(),
                unit: quantity.unit(),
                quantity,
                entity,
            }),
            Mode::Record { out, next } => {
                out[*next] = value;
                *next += 1;
            }
        }
    }

    /// Number of channels written so far.
    pub fn written(&self) -> usize {
        match &self.mode {
            Mode::Describe(descs) => descs.len(),
            Mode::Record { next, .. } => *next,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(w: &mut ChannelWriter, x: f64) {
        w.channel(
            Entity::Wheel(1),
            Quantity::RailForce,
            || "wheel_1_rail_force_n".into(),
            x,
        );
        w.channel(
            Entity::Bearing {
                motor: 2,
                end: BearingEnd::Nde,
            },
            Quantity::CageSpeed,
            || "bearing_2_nde_cage_speed_rad_s".into(),
            2.0 * x,
        );
    }

    #[test]
    fn glob_matches_like_a_shell() {
        assert!(glob_match("wheel_1_*", "wheel_1_rail_force_n"));
        assert!(!glob_match("wheel_1_*", "wheel_12_rail_force_n"));
        assert!(glob_match("*", ""));
        assert!(glob_match("bearing_?_de_*_n", "bearing_3_de_fx_n"));
        assert!(!glob_match("bearing_?_de_*_n", "bearing_3_de_fx_m"));
        assert!(glob_match(
            "*_damage_ratio_*",
            "bearing_1_de_damage_ratio_lp"
        ));
        assert!(glob_match("a*b*c", "aXbYbZc"));
        assert!(!glob_match("a*b*c", "aXbYbZ"));
        assert!(glob_match("exact", "exact"));
        assert!(!glob_match("exact", "exactly"));
    }

    #[test]
    fn describe_and_record_agree() {
        let mut descs = Vec::new();
        write(&mut ChannelWriter::describe(&mut descs), 0.0);
        assert_eq!(descs.len(), 2);
        assert_eq!(descs[1].unit.symbol(), "rad/s");
        assert_eq!(descs[0].label(), "wheel 1 rail force");
        let mut out = vec![0.0; descs.len()];
        let mut w = ChannelWriter::record(&mut out);
        write(&mut w, 3.0);
        assert_eq!(w.written(), 2);
        assert_eq!(out, [3.0, 6.0]);
        assert_eq!(find(&descs, Entity::Wheel(1), Quantity::RailForce), Some(0));
    }
}
