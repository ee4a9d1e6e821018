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
    }
}
