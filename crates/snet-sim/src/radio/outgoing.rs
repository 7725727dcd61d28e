//! What a channel hands the radio ([`Outgoing`]: a message with its sender and its MAC
//! address) and what waits in a sender's queue ([`Queued`]).

use snet_core::ids::AgentId;
use snet_core::protocol::{Message, encode};
use std::sync::Arc;

/// A message waiting to be sent: its encoded bytes, the message, how often it was resent,
/// and its MAC destination.
pub(super) struct Queued {
    pub(super) bytes: Vec<u8>,
    pub(super) message: Arc<Message>,
    pub(super) tries: u8,
    /// The one agent the frame is addressed to ([`Outgoing`]); `None`: whatever
    /// [`super::unicast_to`] says of the message.
    pub(super) to: Option<AgentId>,
}

/// One message handed to the radio: its sender's index in the `positions` of the period,
/// the message, and the agent its frame is addressed to at the MAC layer (as the
/// destination address of an IEEE 802.15.4 frame's MAC header: not part of the S-Net
/// message's bytes). Only the shared medium reads the address: it acknowledges and
/// retries frames addressed to one agent (`[radio] acks`); the ideal radio sends every
/// message to every agent in range alike. A message without an address is unicast when
/// [`super::unicast_to`] names its addressee.
pub trait Outgoing {
    /// Sender index, message, MAC destination.
    fn into_parts(self) -> (usize, Message, Option<AgentId>);
}

impl Outgoing for (usize, Message) {
    fn into_parts(self) -> (usize, Message, Option<AgentId>) {
        (self.0, self.1, None)
    }
}

impl Outgoing for (usize, Message, Option<AgentId>) {
    fn into_parts(self) -> (usize, Message, Option<AgentId>) {
        self
    }
}

impl Queued {
    /// `m` encoded, not yet resent, addressed to `to`; `None` when it cannot be encoded.
    pub(super) fn encode(m: Message, to: Option<AgentId>) -> Option<Self> {
        Some(Self {
            bytes: encode(&m).ok()?,
            message: Arc::new(m),
            tries: 0,
            to,
        })
    }
}
