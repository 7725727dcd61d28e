//! CRC-8/SMBUS (polynomial 0x07), the parity trailer of every message.

const POLY: u8 = 0x07;

const TABLE: [u8; 256] = build_table();

const fn build_table() -> [u8; 256] {
    let mut t = [0u8; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u8;
        let mut k = 0;
        while k < 8 {
            c = if c & 0x80 != 0 {
                (c << 1) ^ POLY
            } else {
                c << 1
            };
            k += 1;
        }
        t[i] = c;
        i += 1;
    }
    t
}

/// CRC-8 of `bytes`: polynomial x⁸+x²+x+1, initial value 0, no reflection, no final xor.
#[must_use]
pub fn crc8(bytes: &[u8]) -> u8 {
    bytes.iter().fold(0u8, |c, &b| TABLE[usize::from(c ^ b)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_check_value() {
        // The catalogue check value of CRC-8/SMBUS is crc("123456789") = 0xF4.
        assert_eq!(crc8(b"123456789"), 0xF4);
        assert_eq!(crc8(&[]), 0);
    }

    #[test]
    fn message_with_its_crc_checks_to_zero() {
        let mut m = b"s-clique".to_vec();
        m.push(crc8(&m));
        assert_eq!(crc8(&m), 0);
    }
}
