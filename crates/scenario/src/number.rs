//! Numbers as messages echo them: short, whatever their size.
//!
//! A value is printed as Rust prints it (the shortest text that reads back
//! to the same `f64`) while its decimal exponent is between −5 and 8, and
//! in exponent form outside that (`1e9`, `1e308`, not 309 digits).
//!
//! ```
//! use quatcopter_scenario::number::short;
//! assert_eq!(short(0.25), "0.25");
//! assert_eq!(short(1e308), "1e308");
//! assert_eq!(short(-2.5e-9), "-2.5e-9");
//! assert_eq!(short(f64::INFINITY), "inf");
//! ```

/// `x`, short (see the module).
#[must_use]
pub fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exponent = x.abs().log10().floor();
    if (-5.0..9.0).contains(&exponent) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A computed `x` to 6 significant digits (trailing zeros dropped), in the
/// same form as [`short`]: `2e300`, `700.357`, `0.000123457`.
///
/// ```
/// use quatcopter_scenario::number::approx;
/// assert_eq!(approx(1.9999999999999998e300), "2e300");
/// assert_eq!(approx(700.3570517957252), "700.357");
/// assert_eq!(approx(1e8), "100000000");
/// ```
#[must_use]
pub fn approx(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    short(rounded)
}

/// `[a, b, c]`, each [`short`].
#[must_use]
pub fn list(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|&x| short(x)).collect();
    format!("[{}]", items.join(", "))
}

/// `message` with every number of more than 20 digits (a huge or tiny
/// `f64` printed in full by a message written elsewhere) made [`short`].
/// Integers of up to 20 digits (any `u64`) are left as they are.
#[must_use]
pub fn tidy(message: &str) -> String {
    let chars: Vec<char> = message.chars().collect();
    let mut out = String::with_capacity(message.len());
    let mut i = 0;
    while i < chars.len() {
        let starts_number = chars[i].is_ascii_digit()
            && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_'));
        if !starts_number {
            out.push(chars[i]);
            i += 1;
            continue;
        }
        let mut j = i;
        while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.') {
            j += 1;
        }
        let token: String = chars[i..j].iter().collect();
        let digits = token.chars().filter(char::is_ascii_digit).count();
        match token.parse::<f64>() {
            Ok(x) if digits > 20 => out.push_str(&short(x)),
            _ => out.push_str(&token),
        }
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_in_messages_are_shortened_and_others_kept() {
        let huge = format!("must be finite, got {}", 1e308_f64);
        assert!(huge.len() > 300);
        assert_eq!(tidy(&huge), "must be finite, got 1e308");
        let tiny = format!("got {}", 1.5e-300_f64);
        assert_eq!(tidy(&tiny), "got 1.5e-300");
        let kept = "seed 18446744073709551615, 0.30000000000000004 s, [1, 2.5], x2 1e5";
        assert_eq!(tidy(kept), kept);
        assert_eq!(list(&[1.0, 1e300, -0.5]), "[1, 1e300, -0.5]");
    }
}
