//! Small numeric helpers of the charts: round scale-bar lengths, label precision, clipping
//! segments to the plotted range (plotters does not clip lines), and readable counts.

use std::ops::Range;

/// The largest 1, 2 or 5 times a power of ten not above `limit` (> 0).
///
/// ```
/// # use boxgrasp_render::plot_math::round_length_below;
/// assert_eq!(round_length_below(73.0), 50.0);
/// assert_eq!(round_length_below(0.3), 0.2);
/// ```
pub fn round_length_below(limit: f64) -> f64 {
    if !(limit.is_finite() && limit > 0.0) {
        return 1.0;
    }
    let power = 10f64.powf(limit.log10().floor());
    let mantissa = limit / power;
    let step = if mantissa >= 5.0 {
        5.0
    } else if mantissa >= 2.0 {
        2.0
    } else {
        1.0
    };
    step * power
}

/// Decimals that keep about `labels` evenly spaced labels over `span` distinct.
pub fn label_decimals(span: f64, labels: usize) -> usize {
    let step = span / labels.max(1) as f64;
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    (-step.log10().floor()).clamp(0.0, 6.0) as usize
}

/// The part of segment `a`-`b` inside the rectangle `x` by `y` (Liang-Barsky), if any.
pub fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    x: &Range<f64>,
    y: &Range<f64>,
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - x.start), (dx, x.end - a.0), (-dy, a.1 - y.start), (dy, y.end - a.1)]
    {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
}

/// `12345` as `12,345`.
pub fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_lengths() {
        assert_eq!(round_length_below(1.0), 1.0);
        assert_eq!(round_length_below(19.9), 10.0);
        assert_eq!(round_length_below(20.0), 20.0);
        assert_eq!(round_length_below(999.0), 500.0);
        assert_eq!(round_length_below(0.0), 1.0);
        assert_eq!(round_length_below(f64::NAN), 1.0);
    }

    #[test]
    fn decimals_follow_the_span() {
        assert_eq!(label_decimals(300.0, 6), 0);
        assert_eq!(label_decimals(3.0, 6), 1);
        assert_eq!(label_decimals(0.0, 6), 0);
    }

    #[test]
    fn clipping() {
        let r = -1.0..1.0;
        assert_eq!(clip_segment((-2.0, 0.0), (2.0, 0.0), &r, &r), Some(((-1.0, 0.0), (1.0, 0.0))));
        assert_eq!(clip_segment((-2.0, 2.0), (2.0, 2.0), &r, &r), None);
        assert_eq!(clip_segment((0.0, 0.0), (0.5, 0.5), &r, &r), Some(((0.0, 0.0), (0.5, 0.5))));
        assert_eq!(clip_segment((1.5, 1.5), (1.5, 1.5), &r, &r), None);
        let ((x0, y0), (x1, y1)) = clip_segment((0.0, -3.0), (0.0, 3.0), &r, &r).unwrap();
        assert_eq!((x0, y0, x1, y1), (0.0, -1.0, 0.0, 1.0));
    }

    #[test]
    fn counts() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1,000");
        assert_eq!(thousands(1234567), "1,234,567");
    }
}
