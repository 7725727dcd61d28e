//! The messages of thesis §2.2, as typed values. The sender kind is part of the type: a robot
//! can only send [`RobotCommand`]s and an s-element only [`SElementCommand`]s.

use super::fixed::{ArrivalTime, Coord, Distance, GradientComponent, HomeCoord, Reading};
use crate::ids::{AgentId, RobotId, SElementId};

/// Commands sent by a robot (to s-elements, or to robots for [`RobotCommand::Cooperation`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RobotCommand {
    /// `0000000`: reset all the s-elements.
    Reset,
    /// `0000001`: every s-element in range is asked to respond.
    IsAnybodyThere,
    /// `0000010`: talk to the origin of a local frame, giving two s-elements and their
    /// positions in that local frame.
    TalkToOrigin {
        /// First s-element and its (x, y) in the local frame.
        first: (SElementId, Coord, Coord),
        /// Second s-element and its (x, y) in the local frame.
        second: (SElementId, Coord, Coord),
    },
    /// `0000011`: talk to the listed s-elements separately (at most 255).
    TalkToOne {
        /// The s-elements addressed.
        targets: Vec<SElementId>,
    },
    /// `0000100`: the robot's position in the local frame of `origin`, asking for the gradient.
    LocalPosition {
        /// Origin of the s-clique whose frame the position is in.
        origin: SElementId,
        /// x in that local frame.
        x: Coord,
        /// y in that local frame.
        y: Coord,
    },
    /// `0000101`: is the home beacon around (back-and-forth, §4.2).
    IsHomeAround,
    /// `0000110`: talk to the origin of a black stripe (§4.2).
    TalkToBlackOrigin {
        /// The s-element addressed.
        target: SElementId,
    },
    /// `0000111`: robot-to-robot cooperation message (§2.2, last robot table).
    Cooperation {
        /// First cooperating robot.
        first: RobotId,
        /// Second cooperating robot.
        second: RobotId,
        /// Distance to the first robot.
        distance_first: Distance,
        /// Distance to the second robot.
        distance_second: Distance,
    },
}

/// Commands sent by an s-element (to s-elements, or to a robot for the gradient).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SElementCommand {
    /// `1000000`: reset all s-elements.
    Reset,
    /// `1000001`: range request: every s-element in range responds so distances can be measured.
    RangeRequest,
    /// `1000010`: response to the range request of `asked`.
    RangeResponse {
        /// The s-element whose request is answered.
        asked: SElementId,
        /// The measured distance to it.
        distance: Distance,
    },
    /// `1000011`: the sender asserts it is the origin of an s-clique.
    OriginAssertion,
    /// `1000101` (snet extension): the sender has joined the s-clique of `origin`, so it is no
    /// longer a candidate origin (the distributed election needs this; §2.2 has no such
    /// message).
    Member {
        /// The origin whose clique the sender joined.
        origin: SElementId,
    },
    /// `1000110` (snet extension): an origin lists the s-elements located in its frame (at
    /// most 255), so that unlocated ones can apply election rule 2.
    Located {
        /// The located members.
        members: Vec<SElementId>,
    },
    /// `1000111` (snet extension): the sender is located in no frame but can build one: a
    /// candidate of election rule 2.
    Eligible,
    /// `1001000` (snet extension): the sender's sensed value (eq. 2.2, the 10-sample mean). An
    /// s-element announces it when its service starts (so that its origins learn their
    /// members' readings) and answers with it when a robot talks to it (`0000011`), which
    /// lets the robot measure its range to the sender.
    Reading {
        /// The value.
        value: Reading,
    },
    /// `1001001` (snet extension): an origin answers a robot's "is anybody there" with what
    /// "talk to origin" is for (§2.2: "information of s-elements in local frame"): its hottest
    /// located member with its local coordinates and reading, and anchors: located members
    /// spread around it with their local coordinates (at most 255), which a robot ranges to
    /// for its §3.1.3 fix.
    Frame {
        /// The hottest located member (the origin itself possibly), its (x, y) and reading.
        hottest: (SElementId, Coord, Coord, Reading),
        /// Anchors and their (x, y).
        anchors: Vec<(SElementId, Coord, Coord)>,
    },
    /// `1001010` (snet extension): the sender's arrival time `T` of the distributed Eikonal
    /// (§3.3.1: "it then passes the value on"), broadcast each time it drops.
    Arrival {
        /// The arrival time.
        time: ArrivalTime,
    },
    /// `1001011` (snet extension): an s-element's answer to a robot's "is Home around"
    /// (`0000101`, §4.2): its stripe-pattern bit, whether it belongs to Home's s-clique and
    /// whether it is the hottest s-element the flood found (the far end of the white stripe),
    /// and the frame the pattern is laid out in: the sender's position in Home's frame and
    /// the far end's distance from Home along the line.
    Stripe {
        /// The pattern bit: white (1) or black (0).
        white: bool,
        /// The sender is Home's origin or one of its members.
        home: bool,
        /// The sender is the hottest s-element ([`crate::flood`]).
        hottest: bool,
        /// The sender's position in Home's frame: along the Home → hottest line, across it
        /// (positive on the left), m.
        at: (HomeCoord, HomeCoord),
        /// The hottest s-element's distance from Home along the line, m.
        far: HomeCoord,
    },
    /// `1001100` (snet extension): the extremes the sender knows ([`crate::flood`]): the
    /// coldest origin and the hottest s-element, each with its reading.
    Extremes {
        /// The coldest origin and its reading.
        coldest: (SElementId, Reading),
        /// The hottest s-element and its reading.
        hottest: (SElementId, Reading),
    },
    /// `1001101` (snet extension): the sender's morphogen concentrations `(u, v)` of
    /// reaction–diffusion (§3.2, eq. 3.25), broadcast every period to its radio neighbours,
    /// which use them for their Laplacian.
    Morphogens {
        /// Activator concentration.
        u: Reading,
        /// Inhibitor concentration.
        v: Reading,
    },
    /// `1000100`: the origin gives a robot the gradient at its position (local frame).
    Gradient {
        /// The robot addressed.
        robot: RobotId,
        /// Gradient x component in the local frame.
        gx: GradientComponent,
        /// Gradient y component in the local frame.
        gy: GradientComponent,
    },
}

/// One message: the header's new-message bit, the sender and its command.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Message {
    /// Sent by a robot.
    Robot {
        /// The header's N bit: a new message this period (§2.2 "X" bit).
        new: bool,
        /// Sender.
        sender: RobotId,
        /// What it says.
        command: RobotCommand,
    },
    /// Sent by an s-element.
    SElement {
        /// The header's N bit.
        new: bool,
        /// Sender.
        sender: SElementId,
        /// What it says.
        command: SElementCommand,
    },
}

impl Message {
    /// The sender.
    #[must_use]
    pub fn sender(&self) -> AgentId {
        match self {
            Self::Robot { sender, .. } => AgentId::Robot(*sender),
            Self::SElement { sender, .. } => AgentId::SElement(*sender),
        }
    }

    /// Bytes per ID on the wire, s-element and robot IDs separately: 4 when any ID of that
    /// kind in the message (sender or field) exceeds 16 bits, else 2 (the wide bits W and R
    /// in [`crate::protocol`]).
    #[must_use]
    pub fn id_widths(&self) -> IdWidths {
        let (selement, robot) = match self {
            Self::Robot {
                sender, command, ..
            } => (
                command.max_selement_id(),
                command.max_robot_id().max(sender.0),
            ),
            Self::SElement {
                sender, command, ..
            } => (
                command.max_selement_id().max(sender.0),
                command.max_robot_id(),
            ),
        };
        let bytes = |max: u32| if max > u32::from(u16::MAX) { 4 } else { 2 };
        IdWidths {
            selement: bytes(selement),
            robot: bytes(robot),
        }
    }

    /// Length of the encoded message, bytes.
    #[must_use]
    pub fn encoded_len(&self) -> usize {
        let w = self.id_widths();
        match self {
            Self::Robot { command, .. } => {
                super::OVERHEAD_BYTES + (w.robot - 2) + command.field_len_with(w)
            }
            Self::SElement { command, .. } => {
                super::OVERHEAD_BYTES + (w.selement - 2) + command.field_len_with(w)
            }
        }
    }

    /// An s-element sent it.
    #[must_use]
    pub fn is_selement(&self) -> bool {
        matches!(self, Self::SElement { .. })
    }

    /// The header's new-message bit.
    #[must_use]
    pub fn is_new(&self) -> bool {
        match self {
            Self::Robot { new, .. } | Self::SElement { new, .. } => *new,
        }
    }
}

/// Bytes per ID of each kind in one message: 2 (the thesis's width), or 4 when the header's
/// wide bit of that kind is set ([`Message::id_widths`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IdWidths {
    /// Bytes per s-element ID (bit W).
    pub selement: usize,
    /// Bytes per robot ID (bit R).
    pub robot: usize,
}

impl IdWidths {
    /// Two bytes for every ID: the thesis's layout.
    pub const NARROW: Self = Self {
        selement: 2,
        robot: 2,
    };

    /// Field bytes of a command of `narrow` bytes with two-byte IDs, `ids` of them s-element
    /// IDs and `robots` robot IDs.
    fn widened(self, narrow: usize, ids: usize, robots: usize) -> usize {
        narrow + (self.selement - 2) * ids + (self.robot - 2) * robots
    }
}

impl RobotCommand {
    /// The low six bits of the command byte.
    #[must_use]
    pub fn code(&self) -> u8 {
        match self {
            Self::Reset => 0,
            Self::IsAnybodyThere => 1,
            Self::TalkToOrigin { .. } => 2,
            Self::TalkToOne { .. } => 3,
            Self::LocalPosition { .. } => 4,
            Self::IsHomeAround => 5,
            Self::TalkToBlackOrigin { .. } => 6,
            Self::Cooperation { .. } => 7,
        }
    }

    /// Bytes of the command's fields with IDs of widths `w` ([`Message::id_widths`]).
    #[must_use]
    pub fn field_len_with(&self, w: IdWidths) -> usize {
        w.widened(self.narrow_len(), self.selement_ids(), self.robot_ids())
    }

    /// The largest s-element ID in the fields (0 without any).
    #[must_use]
    pub fn max_selement_id(&self) -> u32 {
        match self {
            Self::TalkToOrigin { first, second } => first.0.0.max(second.0.0),
            Self::TalkToOne { targets } => targets.iter().map(|t| t.0).max().unwrap_or(0),
            Self::LocalPosition { origin, .. } => origin.0,
            Self::TalkToBlackOrigin { target } => target.0,
            _ => 0,
        }
    }

    fn selement_ids(&self) -> usize {
        match self {
            Self::TalkToOrigin { .. } => 2,
            Self::TalkToOne { targets } => targets.len(),
            Self::LocalPosition { .. } | Self::TalkToBlackOrigin { .. } => 1,
            _ => 0,
        }
    }

    /// The largest robot ID in the fields (0 without any).
    #[must_use]
    pub fn max_robot_id(&self) -> u32 {
        match self {
            Self::Cooperation { first, second, .. } => first.0.max(second.0),
            _ => 0,
        }
    }

    fn robot_ids(&self) -> usize {
        match self {
            Self::Cooperation { .. } => 2,
            _ => 0,
        }
    }

    fn narrow_len(&self) -> usize {
        match self {
            Self::Reset | Self::IsAnybodyThere | Self::IsHomeAround => 0,
            Self::TalkToOrigin { .. } => 12,
            Self::TalkToOne { targets } => 1 + 2 * targets.len(),
            Self::LocalPosition { .. } => 6,
            Self::TalkToBlackOrigin { .. } => 2,
            Self::Cooperation { .. } => 8,
        }
    }
}

impl SElementCommand {
    /// The low six bits of the command byte.
    #[must_use]
    pub fn code(&self) -> u8 {
        match self {
            Self::Reset => 0,
            Self::RangeRequest => 1,
            Self::RangeResponse { .. } => 2,
            Self::OriginAssertion => 3,
            Self::Gradient { .. } => 4,
            Self::Member { .. } => 5,
            Self::Located { .. } => 6,
            Self::Eligible => 7,
            Self::Reading { .. } => 8,
            Self::Frame { .. } => 9,
            Self::Arrival { .. } => 10,
            Self::Stripe { .. } => 11,
            Self::Extremes { .. } => 12,
            Self::Morphogens { .. } => 13,
        }
    }

    /// Bytes of the command's fields with IDs of widths `w` ([`Message::id_widths`]).
    #[must_use]
    pub fn field_len_with(&self, w: IdWidths) -> usize {
        w.widened(self.narrow_len(), self.selement_ids(), self.robot_ids())
    }

    /// The largest s-element ID in the fields (0 without any).
    #[must_use]
    pub fn max_selement_id(&self) -> u32 {
        match self {
            Self::RangeResponse { asked, .. } => asked.0,
            Self::Member { origin } => origin.0,
            Self::Located { members } => members.iter().map(|m| m.0).max().unwrap_or(0),
            Self::Frame { hottest, anchors } => anchors
                .iter()
                .map(|a| a.0.0)
                .max()
                .unwrap_or(0)
                .max(hottest.0.0),
            Self::Extremes { coldest, hottest } => coldest.0.0.max(hottest.0.0),
            _ => 0,
        }
    }

    fn selement_ids(&self) -> usize {
        match self {
            Self::RangeResponse { .. } | Self::Member { .. } => 1,
            Self::Located { members } => members.len(),
            Self::Frame { anchors, .. } => 1 + anchors.len(),
            Self::Extremes { .. } => 2,
            _ => 0,
        }
    }

    /// The largest robot ID in the fields (0 without any).
    #[must_use]
    pub fn max_robot_id(&self) -> u32 {
        match self {
            Self::Gradient { robot, .. } => robot.0,
            _ => 0,
        }
    }

    fn robot_ids(&self) -> usize {
        match self {
            Self::Gradient { .. } => 1,
            _ => 0,
        }
    }

    fn narrow_len(&self) -> usize {
        match self {
            Self::Reset | Self::RangeRequest | Self::OriginAssertion => 0,
            Self::RangeResponse { .. } => 4,
            Self::Gradient { .. } => 6,
            Self::Member { .. } => 2,
            Self::Located { members } => 1 + 2 * members.len(),
            Self::Eligible => 0,
            Self::Reading { .. } => 2,
            Self::Frame { anchors, .. } => 9 + 6 * anchors.len(),
            Self::Arrival { .. } => 4,
            Self::Stripe { .. } => 7,
            Self::Extremes { .. } => 8,
            Self::Morphogens { .. } => 4,
        }
    }
}
