//! [`Input`]: a cursor that turns arbitrary bytes into numbers, choices and sizes. Past the
//! end it yields zeros, so every byte string decodes to something and a fuzzer's mutations
//! (truncation, insertion) move smoothly between inputs.

use tetcloud_delaunay::{MAX_COORDINATE, MIN_EXTENT};

/// Arbitrary bytes, read front to back.
#[derive(Clone, Debug)]
pub struct Input<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Input<'a> {
    /// A cursor at the start of `data`.
    #[must_use]
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }

    /// The next byte, 0 past the end.
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// The next two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }

    /// The next eight bytes as the bits of an `f64` (any NaN, infinity or subnormal).
    pub fn f64_bits(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.u8();
        }
        f64::from_le_bytes(b)
    }

    /// One of `n` choices (`n ≥ 1`).
    pub fn choose(&mut self, n: usize) -> usize {
        usize::from(self.u8()) % n.max(1)
    }

    /// A small signed integer.
    pub fn small(&mut self) -> f64 {
        f64::from(self.u8() as i8)
    }

    /// A number drawn towards the cases that break numerical code: small integers and
    /// decimals (lattices, exact ties), raw bits, NaN, ±∞, subnormals, ±1e300, the Delaunay
    /// stage's limits ([`MAX_COORDINATE`], [`MIN_EXTENT`]) and just past them, offsets of
    /// 1e8, and spacings of 1e-6 and 1e6.
    pub fn number(&mut self) -> f64 {
        let tag = self.u8();
        let sign = if tag & 0x80 == 0 { 1.0 } else { -1.0 };
        match tag % 16 {
            0 | 1 => self.small(),
            2 => self.small() * 0.5,
            3 => self.small() * 0.1,
            4 => self.small() / 3.0,
            5 => self.f64_bits(),
            6 => f64::NAN,
            7 => sign * f64::INFINITY,
            8 => sign * f64::from_bits(u64::from(self.u8()) + 1),
            9 => sign * 1e300,
            10 => sign * [MAX_COORDINATE, MAX_COORDINATE.next_up(), 1e29][self.choose(3)],
            11 => 1e8 + self.small(),
            12 => self.small() * 1e-6,
            13 => self.small() * 1e6,
            14 => self.small() * MIN_EXTENT,
            _ => sign * f64::MIN_POSITIVE * self.small(),
        }
    }

    /// A short name from a fixed list (column names, array names), or `None`.
    pub fn name(&mut self, names: &[&'static str]) -> Option<String> {
        let k = self.choose(names.len() + 1);
        names.get(k).map(|s| (*s).to_owned())
    }

    /// Everything not read yet.
    #[must_use]
    pub fn rest(&self) -> &'a [u8] {
        &self.data[self.pos.min(self.data.len())..]
    }
}
