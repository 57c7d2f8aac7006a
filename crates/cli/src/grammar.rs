//! The one grammar of values on the command line: a number, a list `a,b,c`, a range
//! `A:B:N` (N evenly spaced values from A to B) or `A:B:Nlog` (log-spaced), and `A:B`, a range
//! of the option's own count and spacing (each option's help states them). Every command reads
//! its lists, ranges and bounds through here, so `--theta-j 0:60` means the same everywhere.

use anyhow::{bail, Context, Result};

/// How `A:B` expands for an option: how many values, and whether log-spaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Spacing {
    /// Values of the range.
    pub count: usize,
    /// Log-spaced (both ends positive) rather than evenly.
    pub log: bool,
}

impl Spacing {
    /// `n` evenly spaced values.
    pub const fn lin(n: usize) -> Self {
        Self {
            count: n,
            log: false,
        }
    }

    /// `n` log-spaced values.
    pub const fn log(n: usize) -> Self {
        Self {
            count: n,
            log: true,
        }
    }
}

/// A finite number; `what` names the option in the message.
pub fn number(s: &str, what: &str) -> Result<f64> {
    let v: f64 = s
        .trim()
        .parse()
        .with_context(|| format!("{what}: '{s}' is not a number"))?;
    if !v.is_finite() {
        bail!("{what}: '{s}' is not a finite number");
    }
    Ok(v)
}

/// The values of `s`: a list `a,b,c`, a range `A:B:N`, `A:B:Nlog` (or `A:B:Nlin`), or `A:B`
/// with `default`'s count and spacing.
pub fn values(s: &str, what: &str, default: Spacing) -> Result<Vec<f64>> {
    let parts: Vec<&str> = s.split(':').collect();
    let (a, b, spacing) = match parts.as_slice() {
        [_] => return s.split(',').map(|x| number(x, what)).collect(),
        [a, b] => (a, b, default),
        [a, b, n] => {
            let (n, log) = match n.strip_suffix("log") {
                Some(k) => (k, true),
                None => (n.strip_suffix("lin").unwrap_or(n), false),
            };
            let count = n
                .parse()
                .with_context(|| format!("{what}: range count in '{s}' must be an integer ≥ 2"))?;
            (a, b, Spacing { count, log })
        }
        _ => bail!("{what}: '{s}' is neither a list a,b,c nor a range A:B, A:B:N or A:B:Nlog"),
    };
    let (a, b) = (number(a, what)?, number(b, what)?);
    let Spacing { count: n, log } = spacing;
    if n < 2 {
        bail!("{what}: range count in '{s}' must be an integer ≥ 2");
    }
    if log && !(a > 0.0 && b > 0.0) {
        bail!("{what}: a log range needs positive ends, got '{s}'");
    }
    Ok((0..n)
        .map(|k| {
            let t = k as f64 / (n - 1) as f64;
            if log {
                (a.ln() + t * (b.ln() - a.ln())).exp()
            } else {
                a + t * (b - a)
            }
        })
        .collect())
}

/// The bounds (least, largest) of the values of `s` (`A:B`, a list or a range).
pub fn bounds(s: &str, what: &str) -> Result<(f64, f64)> {
    let v = values(s, what, Spacing::lin(2))?;
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok((lo, hi))
}

/// Radii `r_i,r_j` or `r_i,wall`: (r_i, Some(r_j)) or (r_i, None).
pub fn radii(s: &str) -> Result<(f64, Option<f64>)> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [a, b] = parts.as_slice() else {
        bail!("--radii: '{s}' must be two values r_i,r_j (or r_i,wall)");
    };
    let r_i = number(a, "--radii r_i")?;
    let r_j = if b.eq_ignore_ascii_case("wall") {
        None
    } else {
        Some(number(b, "--radii r_j")?)
    };
    Ok((r_i, r_j))
}

/// Two angles `θ_i,θ_j` [deg] (or `A:B`, the same two).
pub fn angles(s: &str) -> Result<(f64, f64)> {
    let v = values(s, "--theta", Spacing::lin(2))
        .context("--theta takes two angles in the valid range [0, 90) deg")?;
    let [a, b] = v.as_slice() else {
        bail!("--theta: '{s}' must be two angles θ_i,θ_j in degrees");
    };
    Ok((*a, *b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_ranges_and_default_ranges() {
        let lin = Spacing::lin(5);
        assert_eq!(values("1,2,3", "x", lin).unwrap(), vec![1.0, 2.0, 3.0]);
        let r = values("1e-4:1e-2:3log", "x", lin).unwrap();
        assert!((r[1] - 1e-3).abs() < 1e-15);
        assert_eq!(
            values("0:1:5", "x", lin).unwrap(),
            vec![0.0, 0.25, 0.5, 0.75, 1.0]
        );
        // A:B takes the option's own count and spacing
        assert_eq!(
            values("0:1", "x", lin).unwrap(),
            values("0:1:5", "x", lin).unwrap()
        );
        let v = values("1e-3:1e-1", "x", Spacing::log(3)).unwrap();
        assert!((v[1] - 1e-2).abs() < 1e-15, "{v:?}");
        assert!(values("0:1:1", "x", lin).is_err());
        assert!(values("0:1", "x", Spacing::log(3)).is_err(), "log from 0");
        assert!(values("a,b", "x", lin)
            .unwrap_err()
            .to_string()
            .contains("'a' is not a number"));
        assert!(values("1:2:3:4", "x", lin).is_err());
        assert_eq!(bounds("0:60", "x").unwrap(), (0.0, 60.0));
        assert_eq!(bounds("30,10,20", "x").unwrap(), (10.0, 30.0));
    }

    #[test]
    fn radii_parse_wall_and_reject_junk() {
        assert_eq!(radii("1.5,0.75").unwrap(), (1.5, Some(0.75)));
        assert_eq!(radii("1,wall").unwrap(), (1.0, None));
        assert!(radii("1").is_err());
        assert!(radii("1,2,3").is_err());
    }
}
