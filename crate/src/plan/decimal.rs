//! Decimal text to the nearest `f64` (ties to even), without tables.
//!
//! The standard library's parser (Eisel–Lemire) carries a 10 KB table of powers of five: in the
//! page's WebAssembly it took 18 KB, for the few hundred numbers of a plan; this one takes
//! 5 KB. It is as exact, by slower and simpler means (Clinger 1990):
//!
//! - fast path: at most 2^53 in the digits and a power of ten up to 10^22, both exact in `f64`,
//!   so one multiplication or division rounds once, correctly;
//! - otherwise big integers: the value is `N / M` with `N = digits · 10^max(e, 0)` and
//!   `M = 10^max(−e, 0)`, scaled by a power of two so that the quotient has 65 or 66 bits;
//!   long division gives the quotient and whether a remainder is left, which is all that
//!   rounding to 53 bits (fewer for subnormals) needs.
//!
//! Digits past the 800th only matter through whether any is nonzero (a halfway point between
//! two doubles has at most 767 significant digits), so they are kept as one sticky digit.
//! The tests check it against `str::parse::<f64>` bit for bit: every double written in several
//! ways, random digit strings, and points halfway between two doubles.

/// Significant digits kept; the rest become one sticky digit.
const MAX_DIGITS: usize = 800;

/// The value of a JSON number (`-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?`, checked by
/// the caller), rounded to the nearest `f64`; ±infinity beyond `f64::MAX`.
pub(super) fn parse(text: &[u8]) -> f64 {
    let (negative, body) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    let (mantissa, exponent) = match body.iter().position(|&b| b == b'e' || b == b'E') {
        Some(i) => (&body[..i], &body[i + 1..]),
        None => (body, &[][..]),
    };
    let (int, frac) = match mantissa.iter().position(|&b| b == b'.') {
        Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
        None => (mantissa, &[][..]),
    };
    // The value is digits · 10^e; leading zeros do not count.
    let mut e = exponent_value(exponent) - frac.len() as i64;
    let mut digits: Vec<u8> = Vec::new();
    let mut sticky = false;
    for &b in int.iter().chain(frac) {
        if digits.is_empty() && b == b'0' {
            continue;
        }
        if digits.len() < MAX_DIGITS {
            digits.push(b - b'0');
        } else {
            e += 1;
            sticky |= b != b'0';
        }
    }
    if sticky {
        digits.push(1);
        e -= 1;
    }
    let magnitude = magnitude(&digits, e);
    if negative { -magnitude } else { magnitude }
}

/// The exponent after `e` (`[+-]?[0-9]+`), saturated far beyond any `f64`.
fn exponent_value(text: &[u8]) -> i64 {
    let (sign, digits) = match text.split_first() {
        Some((b'-', digits)) => (-1, digits),
        Some((b'+', digits)) => (1, digits),
        _ => (1, text),
    };
    let value = digits
        .iter()
        .fold(0i64, |v, &d| (v * 10 + i64::from(d - b'0')).min(1_000_000));
    sign * value
}

/// `digits · 10^e` (no leading zero digit) rounded to the nearest `f64`.
fn magnitude(digits: &[u8], e: i64) -> f64 {
    if digits.is_empty() {
        return 0.0;
    }
    let n = digits.len() as i64;
    // Below 10^−324 (under half the smallest subnormal) or at least 10^310.
    if n + e <= -324 {
        return 0.0;
    }
    if n + e > 310 {
        return f64::INFINITY;
    }
    if n <= 15 && (-22..=22).contains(&e) {
        let v = digits.iter().fold(0u64, |v, &d| v * 10 + u64::from(d)) as f64;
        let p = pow10(e.unsigned_abs() as u32);
        return if e >= 0 { v * p } else { v / p };
    }
    let mut num = Big::from_digits(digits);
    let mut den = Big::one();
    if e >= 0 {
        num.mul_pow10(e as u32);
    } else {
        den.mul_pow10((-e) as u32);
    }
    // Scale so that num / den lies in [2^64, 2^66): value = q · 2^−s.
    let s = 65 - (num.bits() as i64 - den.bits() as i64);
    if s > 0 {
        num.shl(s as u32);
    } else {
        den.shl((-s) as u32);
    }
    let (q, exact) = num.divide(den);
    round(q, !exact, s)
}

/// 10^k for k ≤ 22, exact.
fn pow10(k: u32) -> f64 {
    (0..k).fold(1.0, |p, _| p * 10.0)
}

/// `q · 2^−s` (plus a little more when `sticky`) rounded to the nearest `f64`, ties to even.
fn round(q: u128, sticky: bool, s: i64) -> f64 {
    let len = 128 - i64::from(q.leading_zeros());
    // value in [2^e, 2^(e+1)).
    let e = len - 1 - s;
    // Mantissa bits: 53 for a normal number, fewer for a subnormal (down to −2: `magnitude`
    // returns 0 below 10^−324), so 12 to 68 bits of q are rounded off.
    let precision = if e >= -1022 { 53 } else { e + 1075 };
    let drop = len - precision;
    let mut mantissa = q >> drop;
    let (rest, half) = (q & ((1 << drop) - 1), 1 << (drop - 1));
    if rest > half || (rest == half && (sticky || mantissa & 1 == 1)) {
        mantissa += 1;
    }
    if mantissa == 0 {
        return 0.0;
    }
    // value = mantissa · 2^k, exact in f64 unless beyond f64::MAX.
    let k = drop - s;
    let top = k + 127 - i64::from(mantissa.leading_zeros());
    if top > 1023 {
        return f64::INFINITY;
    }
    let scale = if k >= -1022 {
        f64::from_bits(((k + 1023) as u64) << 52)
    } else {
        f64::from_bits(1 << (k + 1074))
    };
    mantissa as f64 * scale
}

/// A non-negative integer, 32-bit limbs, least significant first.
struct Big(Vec<u32>);

impl Big {
    fn one() -> Big {
        Big(vec![1])
    }

    fn from_digits(digits: &[u8]) -> Big {
        let mut big = Big(vec![0]);
        for chunk in digits.chunks(9) {
            let value = chunk.iter().fold(0u32, |v, &d| v * 10 + u32::from(d));
            big.mul_add(10u32.pow(chunk.len() as u32), value);
        }
        big
    }

    /// self · m + a.
    fn mul_add(&mut self, m: u32, a: u32) {
        let mut carry = u64::from(a);
        for limb in &mut self.0 {
            let v = u64::from(*limb) * u64::from(m) + carry;
            *limb = v as u32;
            carry = v >> 32;
        }
        if carry > 0 {
            self.0.push(carry as u32);
        }
    }

    fn mul_pow10(&mut self, mut k: u32) {
        while k > 0 {
            let step = k.min(9);
            self.mul_add(10u32.pow(step), 0);
            k -= step;
        }
    }

    fn bits(&self) -> u32 {
        let top = self.0.iter().rposition(|&l| l != 0).unwrap_or(0);
        32 * top as u32 + (32 - self.0[top].leading_zeros())
    }

    fn shl(&mut self, k: u32) {
        let (words, bits) = ((k / 32) as usize, k % 32);
        if bits > 0 {
            let mut carry = 0;
            for limb in &mut self.0 {
                let v = *limb;
                *limb = (v << bits) | carry;
                carry = v >> (32 - bits);
            }
            if carry > 0 {
                self.0.push(carry);
            }
        }
        self.0.splice(0..0, std::iter::repeat_n(0, words));
    }

    fn shr1(&mut self) {
        let mut carry = 0;
        for limb in self.0.iter_mut().rev() {
            let v = *limb;
            *limb = (v >> 1) | carry;
            carry = v << 31;
        }
    }

    /// self ≥ other.
    fn at_least(&self, other: &Big) -> bool {
        let len = self.0.len().max(other.0.len());
        for i in (0..len).rev() {
            let (a, b) = (
                self.0.get(i).copied().unwrap_or(0),
                other.0.get(i).copied().unwrap_or(0),
            );
            if a != b {
                return a > b;
            }
        }
        true
    }

    /// self −= other (self ≥ other).
    fn sub(&mut self, other: &Big) {
        let mut borrow = 0i64;
        for (i, limb) in self.0.iter_mut().enumerate() {
            let v = i64::from(*limb) - i64::from(other.0.get(i).copied().unwrap_or(0)) - borrow;
            borrow = i64::from(v < 0);
            *limb = v.rem_euclid(1 << 32) as u32;
        }
    }

    /// The quotient self / den (below 2^66) by binary long division, and whether it is exact.
    fn divide(mut self, mut den: Big) -> (u128, bool) {
        den.shl(65);
        let mut q = 0u128;
        for i in (0..=65).rev() {
            if self.at_least(&den) {
                self.sub(&den);
                q |= 1 << i;
            }
            den.shr1();
        }
        (q, self.0.iter().all(|&l| l == 0))
    }
}

#[cfg(test)]
mod tests {
    use super::parse;
    use proptest::prelude::*;

    /// Both parsers give the same bits for `text`.
    fn agree(text: &str) -> Result<(), TestCaseError> {
        let want: f64 = text.parse().unwrap();
        prop_assert_eq!(parse(text.as_bytes()).to_bits(), want.to_bits(), "{}", text);
        Ok(())
    }

    /// The decimal digits of `m · 5^k` (then `m · 2^−k` is those digits · 10^−k).
    fn times_pow5(m: u64, k: u32) -> String {
        let mut digits: Vec<u8> = m.to_string().bytes().rev().map(|b| b - b'0').collect();
        for _ in 0..k {
            let mut carry = 0;
            for d in &mut digits {
                let v = *d * 5 + carry;
                *d = v % 10;
                carry = v / 10;
            }
            if carry > 0 {
                digits.push(carry);
            }
        }
        digits.iter().rev().map(|d| char::from(b'0' + d)).collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 20_000, failure_persistence: None, ..ProptestConfig::default() })]

        /// Every double, written shortest, in exponent form with any number of digits, and
        /// exactly.
        #[test]
        fn doubles_read_back(bits in any::<u64>(), precision in 0usize..30, negative in any::<bool>()) {
            let x = f64::from_bits(bits >> 1);
            prop_assume!(x.is_finite());
            let x = if negative { -x } else { x };
            agree(&format!("{x:?}"))?;
            agree(&format!("{x:e}"))?;
            agree(&format!("{x:.precision$e}"))?;
            agree(&format!("{:.precision$}", x / 1e200))?;
        }

        /// Arbitrary digits and exponents, over the whole range and beyond.
        #[test]
        fn digit_strings(int in "[1-9][0-9]{0,25}|0", frac in "[0-9]{0,25}", exp in -400i32..400) {
            let text = if frac.is_empty() { format!("{int}e{exp}") } else { format!("{int}.{frac}e{exp}") };
            agree(&text)?;
        }

    }

    proptest! {
        // Fewer cases: each has hundreds of digits.
        #![proptest_config(ProptestConfig { cases: 1_000, failure_persistence: None, ..ProptestConfig::default() })]

        /// Points halfway between two doubles, and just off them: ties go to the even one.
        #[test]
        fn halfway_points(mantissa in (1u64 << 53)..(1u64 << 54), k in 0u32..1130, off in 0usize..3) {
            // An odd 54-bit m: m · 2^−k is the midpoint of two 53-bit neighbours.
            let digits = times_pow5(mantissa | 1, k);
            let digits = match off {
                0 => digits,
                1 => format!("{digits}1"),
                _ => format!("{digits}0"),
            };
            let scale = k as i64 + if off > 0 { 1 } else { 0 };
            agree(&format!("{digits}e-{scale}"))?;
        }
    }

    #[test]
    fn agrees_with_the_standard_library_on_hard_cases() {
        for text in [
            "0",
            "-0",
            "-0.0",
            "1",
            "0.1",
            "0.30000000000000004",
            "9007199254740993",
            "9007199254740995",
            "2.2250738585072011e-308",
            "2.2250738585072014e-308",
            "4.9406564584124654e-324",
            "2.4703282292062327e-324",
            "2.4703282292062328e-324",
            "1.7976931348623157e308",
            "1.7976931348623158e308",
            "1.7976931348623159e308",
            "1e309",
            "1e-400",
            "123456789012345678901234567890e-50",
            "0.000000000000000000000000000000000000000000001",
            "1e99999999999999999999",
            "1e-99999999999999999999",
        ] {
            let want: f64 = text.parse().unwrap();
            assert_eq!(parse(text.as_bytes()).to_bits(), want.to_bits(), "{text}");
        }
    }

    #[test]
    fn long_digit_strings_keep_a_sticky_digit() {
        // 1 + 2^-53 (halfway between 1 and the next double) then more digits: above halfway.
        let half = "1.00000000000000011102230246251565404236316680908203125";
        assert_eq!(parse(half.as_bytes()), 1.0);
        let above = format!("{half}{}1", "0".repeat(900));
        assert_eq!(parse(above.as_bytes()), 1.0 + f64::EPSILON);
        let long = format!("0.{}1e5", "0".repeat(1200));
        assert_eq!(parse(long.as_bytes()), long.parse::<f64>().unwrap());
    }
}
