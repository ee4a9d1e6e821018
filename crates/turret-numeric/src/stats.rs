//! Summary statistics of a sample: mean, sample standard deviation, median,
//! interpolated quantiles, five-number summary, and an ordinary least-squares
//! line.

/// Arithmetic mean; 0 for an empty sample (callers that must tell an empty
/// sample apart check its length).
pub fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len().max(1) as f64
}

/// Mean and sample (n - 1) standard deviation; needs at least two values for
/// a finite deviation.
pub fn mean_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let m = mean(xs);
    let v = xs.iter().map(|y| (y - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

/// Median (the mean of the two middle values for an even count); NaN for an
/// empty sample.
pub fn median(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Five-number summary of a sample, quartiles by linear interpolation
/// between ranks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quartiles {
    pub min: f64,
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub max: f64,
}

impl Quartiles {
    /// The summary of `sorted` (ascending, non-empty).
    pub fn of(sorted: &[f64]) -> Quartiles {
        let q = |f: f64| quantile(sorted, f);
        Quartiles {
            min: sorted[0],
            q1: q(0.25),
            median: q(0.5),
            q3: q(0.75),
            max: sorted[sorted.len() - 1],
        }
    }
}

/// Quantile `q` in [0, 1] of `sorted` (ascending, non-empty), interpolating
/// linearly between the order statistics at ranks `q (len - 1)`.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let x = q * (sorted.len() - 1) as f64;
    let (i, t) = (x.floor() as usize, x - x.floor());
    if i + 1 < sorted.len() {
        sorted[i] * (1.0 - t) + sorted[i + 1] * t
    } else {
        sorted[i]
    }
}

/// Ordinary least squares `y = m x + c`; returns `(m, c, R^2)`.
pub fn least_squares(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let k = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / k, y.iter().sum::<f64>() / k);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let m = sxy / sxx;
    let c = my - m * mx;
    let ss_res: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - (m * a + c)).powi(2))
        .sum();
    let ss_tot: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    (m, c, 1.0 - ss_res / ss_tot)
}

/// [`least_squares`] of `ln y` on `ln x`: the exponent of a power law
/// `y = e^c x^slope`, returned as `(slope, c, R^2)` on the log-log axes.
pub fn log_log_least_squares(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let ln = |v: &[f64]| v.iter().map(|a| a.ln()).collect::<Vec<_>>();
    least_squares(&ln(x), &ln(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_sample_deviation_by_hand() {
        // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, squared deviations sum to 32.
        let x = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        let (m, s) = mean_std(&x);
        assert_eq!(m, 5.0);
        assert!((s - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
        assert_eq!(mean(&[]), 0.0);
    }

    #[test]
    fn median_of_odd_even_and_empty_samples() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn quartiles_of_a_small_sample() {
        let q = Quartiles::of(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(
            (q.min, q.q1, q.median, q.q3, q.max),
            (1.0, 2.0, 3.0, 4.0, 5.0)
        );
        // Interpolated: ranks 0.75, 1.5 and 2.25 of four values.
        let q = Quartiles::of(&[0.0, 10.0, 20.0, 30.0]);
        assert_eq!((q.q1, q.median, q.q3), (7.5, 15.0, 22.5));
    }

    #[test]
    fn least_squares_recovers_a_line() {
        let x: Vec<f64> = (1..20).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 * v - 2.0).collect();
        let (m, c, r2) = least_squares(&x, &y);
        assert!((m - 3.0).abs() < 1e-12 && (c + 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn log_log_least_squares_recovers_a_power_law() {
        // y = 2.5 x^0.7: slope 0.7, intercept ln 2.5.
        let x: Vec<f64> = [3.0, 8.0, 20.0, 55.0, 140.0].to_vec();
        let y: Vec<f64> = x.iter().map(|v| 2.5 * v.powf(0.7)).collect();
        let (slope, c, r2) = log_log_least_squares(&x, &y);
        assert!((slope - 0.7).abs() < 1e-12, "{slope}");
        assert!((c - 2.5f64.ln()).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    }
}
