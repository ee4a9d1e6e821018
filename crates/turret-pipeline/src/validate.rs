//! Parameter validation: each stage's params say which values make sense.
//!
//! serde already rejects unknown fields and wrong types; these checks catch
//! what types cannot (a negative speed, a NaN, an empty grid). Each failure
//! names the field and the rule so the CLI can print one precise message.

/// A broken rule on one field of a stage's params.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Invalid {
    pub field: String,
    pub rule: String,
}

impl Invalid {
    pub fn new(field: impl Into<String>, rule: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            rule: rule.into(),
        }
    }
}

/// Implemented by every stage's params type.
pub trait Validate {
    fn validate(&self) -> Result<(), Invalid>;
}

pub fn ensure_finite(field: &str, x: f64) -> Result<(), Invalid> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!("must be a finite number, got {x}"),
        ))
    }
}

/// Strictly positive and finite (so NaN and infinity fail too).
pub fn ensure_positive(field: &str, x: f64) -> Result<(), Invalid> {
    ensure_finite(field, x)?;
    if x > 0.0 {
        Ok(())
    } else {
        Err(Invalid::new(field, format!("must be positive, got {x}")))
    }
}

pub fn ensure_nonnegative(field: &str, x: f64) -> Result<(), Invalid> {
    ensure_finite(field, x)?;
    if x >= 0.0 {
        Ok(())
    } else {
        Err(Invalid::new(field, format!("must be >= 0, got {x}")))
    }
}

/// Inclusive range `[lo, hi]`, finite.
pub fn ensure_range(field: &str, x: f64, lo: f64, hi: f64) -> Result<(), Invalid> {
    ensure_finite(field, x)?;
    if (lo..=hi).contains(&x) {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!("must lie in [{lo}, {hi}], got {x}"),
        ))
    }
}

pub fn ensure_at_least(field: &str, n: usize, min: usize) -> Result<(), Invalid> {
    if n >= min {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!("must be at least {min}, got {n}"),
        ))
    }
}

/// A count, grid size or iteration limit in `[min, max]`. The upper bound is
/// part of the rule: a value valid in type but absurd in size (a trillion
/// trials) must fail here, with its field named, and not abort the process
/// with an allocation failure half-way through a run.
pub fn ensure_count(field: &str, n: usize, min: usize, max: usize) -> Result<(), Invalid> {
    ensure_at_least(field, n, min)?;
    if n <= max {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!(
                "must be at most {max} (the bound that keeps one run within this machine's memory and hours), got {n}"
            ),
        ))
    }
}

/// A list of at most `max` entries (each entry is work to do).
pub fn ensure_len<T>(field: &str, xs: &[T], max: usize) -> Result<(), Invalid> {
    if xs.len() <= max {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!("must have at most {max} entries, got {}", xs.len()),
        ))
    }
}

pub fn ensure_nonempty<T>(field: &str, xs: &[T]) -> Result<(), Invalid> {
    if xs.is_empty() {
        Err(Invalid::new(field, "must not be empty"))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_rejects_nan_zero_negative_and_infinity() {
        assert!(ensure_positive("v", 1.0).is_ok());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = ensure_positive("v", bad).unwrap_err();
            assert_eq!(err.field, "v");
        }
    }

    #[test]
    fn range_and_counts() {
        assert!(ensure_range("xi", 0.5, 0.0, 1.0).is_ok());
        assert!(ensure_range("xi", 1.5, 0.0, 1.0).is_err());
        assert!(ensure_at_least("n", 0, 1).is_err());
        assert!(ensure_nonempty::<f64>("grid", &[]).is_err());
        assert!(ensure_count("n", 5, 1, 10).is_ok());
        let huge = ensure_count("mc_trials", 1_000_000_000_000, 2, 1_000_000).unwrap_err();
        assert_eq!(huge.field, "mc_trials");
        assert!(huge.rule.contains("at most 1000000"), "{}", huge.rule);
        assert!(ensure_len("xis", &[0.0; 3], 2).is_err());
    }
}
