//! What a device's radio spends: transmitting and listening, from a named radio chip's state
//! currents ([`RadioChip`], default [`CC2420`]). Beside the per-bit figure of
//! [`super::RadioCounters::energy`] (the thesis gives no device figures), this shows what
//! listening costs: a radio that is on and not sending is receiving, at about the same
//! current (no duty cycling is modelled).

/// A radio chip's supply voltage and state currents.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RadioChip {
    /// The chip and where its figures come from.
    pub name: &'static str,
    /// Current while transmitting, A.
    pub tx_current: f64,
    /// Current while receiving or listening, A.
    pub rx_current: f64,
    /// Supply voltage, V.
    pub voltage: f64,
}

/// TI CC2420 (datasheet SWRS041c, "Electrical Specifications"): TX 17.4 mA at 0 dBm output,
/// RX 18.8 mA; supply 2.1–3.6 V, taken as 3.0 V (two AA cells).
pub const CC2420: RadioChip = RadioChip {
    name: "CC2420 (TI SWRS041c: TX 17.4 mA at 0 dBm, RX 18.8 mA; 3.0 V)",
    tx_current: 0.0174,
    rx_current: 0.0188,
    voltage: 3.0,
};

/// The radio energy of a run's devices.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct DeviceEnergy {
    /// The chip the figures are for.
    pub chip: &'static str,
    /// Devices with a radio on: the robots and the s-elements of the S-Net.
    pub devices: usize,
    /// Time on the air of all of them (every channel's bits over the bandwidth), s.
    pub transmit_s: f64,
    /// Energy transmitting, J.
    pub transmit_j: f64,
    /// Energy listening (every device's radio on for the whole run, receiving whenever it
    /// is not sending), J.
    pub listen_j: f64,
}

impl RadioChip {
    /// The energy of `devices` radios on for `elapsed` s that together sent `bits` at
    /// `bandwidth` bit/s.
    #[must_use]
    pub fn energy(&self, devices: usize, elapsed: f64, bits: u64, bandwidth: f64) -> DeviceEnergy {
        let transmit_s = bits as f64 / bandwidth;
        let on = devices as f64 * elapsed;
        DeviceEnergy {
            chip: self.name,
            devices,
            transmit_s,
            transmit_j: transmit_s * self.tx_current * self.voltage,
            listen_j: (on - transmit_s).max(0.0) * self.rx_current * self.voltage,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn listening_costs_the_receive_current_whenever_the_radio_is_not_sending() {
        // 10 devices for 2 s, 9 600 bits at 9 600 bit/s: 1 s of sending in all, 19 s of
        // listening. P = I·V: sending 52.2 mW, listening 56.4 mW.
        let e = CC2420.energy(10, 2.0, 9_600, 9_600.0);
        approx::assert_relative_eq!(e.transmit_s, 1.0);
        approx::assert_relative_eq!(e.transmit_j, 0.0174 * 3.0, max_relative = 1e-12);
        approx::assert_relative_eq!(e.listen_j, 19.0 * 0.0188 * 3.0, max_relative = 1e-12);
        // A radio that only listens for a second spends 56.4 mJ: ten thousand times the
        // nominal 1e-7 J/bit of a 72-bit message.
        approx::assert_relative_eq!(
            CC2420.energy(1, 1.0, 0, 9_600.0).listen_j,
            0.0564,
            max_relative = 1e-12
        );
    }
}
