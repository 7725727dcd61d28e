//! Agent identifiers. Robot and s-element IDs are distinct types (thesis §2.4: "Robot IDs are
//! distinguishable from s-element IDs"); on the wire both are two bytes (§2.2), and IDs beyond
//! 16 bits take four (the header's wide bits W for s-elements and R for robots,
//! `crate::protocol`).

use std::fmt;

/// The ID of an s-element (a stationary sensor device): two bytes on the wire up to 65 535,
/// four beyond (snet extension: the thesis's 16-bit IDs cap a network at 65 536 s-elements).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SElementId(pub u32);

/// The ID of a mobile robot: two bytes on the wire up to 65 535, four beyond (snet extension:
/// the thesis's 16-bit IDs cap a team at 65 536 robots; the 100 000-robot world needs more).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RobotId(pub u32);

/// Any agent: the header bit of a message (§2.2) tells which kind sent it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AgentId {
    /// A mobile robot.
    Robot(RobotId),
    /// An s-element.
    SElement(SElementId),
}

impl fmt::Display for SElementId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "s{}", self.0)
    }
}

impl fmt::Display for RobotId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "r{}", self.0)
    }
}

impl fmt::Display for AgentId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Robot(id) => id.fmt(f),
            Self::SElement(id) => id.fmt(f),
        }
    }
}
