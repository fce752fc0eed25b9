//! A fixed-width signed integer (384 bits, two's complement) for the exact stage of the
//! predicates: just the operations the `insphere` determinant of 62-bit integers needs.
//! A tenth of the cost of general expansion arithmetic, with no large scratch buffers.

/// A 384-bit two's complement integer, little-endian 64-bit limbs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct I384([u64; 6]);

impl I384 {
    pub(crate) fn from_i128(v: i128) -> Self {
        let fill = if v < 0 { u64::MAX } else { 0 };
        let u = v as u128;
        I384([u as u64, (u >> 64) as u64, fill, fill, fill, fill])
    }

    fn is_negative(&self) -> bool {
        self.0[5] >> 63 == 1
    }

    fn negate(self) -> Self {
        let mut out = [0u64; 6];
        let mut carry = 1u64;
        for (o, &l) in out.iter_mut().zip(&self.0) {
            let (s, c) = (!l).overflowing_add(carry);
            *o = s;
            carry = u64::from(c);
        }
        I384(out)
    }

    pub(crate) fn add(self, other: Self) -> Self {
        let mut out = [0u64; 6];
        let mut carry = false;
        for ((o, &x), &y) in out.iter_mut().zip(&self.0).zip(&other.0) {
            let (s1, c1) = x.overflowing_add(y);
            let (s2, c2) = s1.overflowing_add(u64::from(carry));
            *o = s2;
            carry = c1 || c2;
        }
        I384(out)
    }

    pub(crate) fn sub(self, other: Self) -> Self {
        self.add(other.negate())
    }

    /// `self × m`; the caller keeps the product within 383 bits.
    pub(crate) fn mul_i128(self, m: i128) -> Self {
        let negative = self.is_negative() != (m < 0);
        let a = if self.is_negative() {
            self.negate()
        } else {
            self
        };
        let b = m.unsigned_abs();
        let b = [b as u64, (b >> 64) as u64];
        let mut out = [0u64; 6];
        for (j, &bj) in b.iter().enumerate() {
            if bj == 0 {
                continue;
            }
            let mut carry = 0u128;
            for i in 0..6 - j {
                let t = u128::from(a.0[i]) * u128::from(bj) + u128::from(out[i + j]) + carry;
                out[i + j] = t as u64;
                carry = t >> 64;
            }
        }
        let r = I384(out);
        if negative {
            r.negate()
        } else {
            r
        }
    }

    /// −1, 0 or 1.
    pub(crate) fn signum(&self) -> i32 {
        if self.is_negative() {
            -1
        } else if self.0.iter().all(|&l| l == 0) {
            0
        } else {
            1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(tetcloud_testkit::proptest_config(256, 0xb16_1e7))]

        #[test]
        fn matches_i128_where_it_fits(a in -(1i128 << 62)..(1i128 << 62), b in -(1i128 << 62)..(1i128 << 62), c in any::<i64>()) {
            let x = I384::from_i128(a).mul_i128(b).add(I384::from_i128(i128::from(c)));
            prop_assert_eq!(x, I384::from_i128(a * b + i128::from(c)));
            prop_assert_eq!(x.signum(), (a * b + i128::from(c)).signum() as i32);
            prop_assert_eq!(I384::from_i128(a).sub(I384::from_i128(b)), I384::from_i128(a - b));
        }

        #[test]
        fn wide_products_cancel_exactly(a in any::<i128>(), b in any::<i64>(), c in any::<i64>()) {
            // (a·b)·c − (a·c)·b = 0 needs up to 255 bits.
            let ab_c = I384::from_i128(a).mul_i128(i128::from(b)).mul_i128(i128::from(c));
            let ac_b = I384::from_i128(a).mul_i128(i128::from(c)).mul_i128(i128::from(b));
            prop_assert_eq!(ab_c.sub(ac_b).signum(), 0);
            let plus_one = ab_c.add(I384::from_i128(1)).sub(ac_b);
            prop_assert_eq!(plus_one.signum(), 1);
        }
    }
}
