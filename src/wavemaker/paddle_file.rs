//! The paddle file of `motion = "file"`: rows of time, displacement [, velocity], read and
//! checked, and interpolated linearly.

use crate::error::{HouleError, Result};

/// Linear interpolation in a paddle file; before the first row and after the last the
/// piston is at rest at the first or last displacement.
pub(super) fn interpolate(ts: &[f64], xs: &[f64], us: Option<&[f64]>, t: f64) -> (f64, f64) {
    let n = ts.len();
    if t <= ts[0] {
        return (xs[0], 0.0);
    }
    if t >= ts[n - 1] {
        return (xs[n - 1], 0.0);
    }
    let j = ts.partition_point(|&v| v <= t).clamp(1, n - 1);
    let (t0, t1) = (ts[j - 1], ts[j]);
    let s = (t - t0) / (t1 - t0);
    let x = xs[j - 1] + s * (xs[j] - xs[j - 1]);
    let u = match us {
        Some(u) => u[j - 1] + s * (u[j] - u[j - 1]),
        None => (xs[j] - xs[j - 1]) / (t1 - t0),
    };
    (x, u)
}

/// A paddle file's columns: times, displacements and, when given, velocities.
pub type PaddleRows = (Vec<f64>, Vec<f64>, Option<Vec<f64>>);

/// Most rows of a paddle file.
const MAX_ROWS: usize = 10_000_000;

/// Reads a paddle file: rows `time, displacement [, velocity]` (comma or blank separated;
/// a first line that is not numbers is a header; `#` starts a comment), times strictly
/// increasing, at least two rows. The error names the key, the file, the line.
pub fn read_paddle_file(path: &str) -> Result<PaddleRows> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        HouleError::Scene(format!(
            "wavemaker.path = {path:?}: cannot read the paddle file: {e}"
        ))
    })?;
    let bad = |line: usize, m: String| {
        HouleError::Scene(format!("wavemaker.path = {path:?}, line {line}: {m}"))
    };
    let (mut t, mut x, mut u) = (Vec::new(), Vec::new(), Vec::new());
    let mut columns = 0;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        let values: std::result::Result<Vec<f64>, _> =
            fields.iter().map(|f| f.parse::<f64>()).collect();
        let Ok(values) = values else {
            if t.is_empty() && columns == 0 {
                columns = usize::MAX; // the header; the first row of numbers sets the count
                continue;
            }
            return Err(bad(i + 1, format!("{line:?} is not 2 or 3 numbers")));
        };
        if columns == 0 || columns == usize::MAX {
            columns = values.len();
            if !(2..=3).contains(&columns) {
                return Err(bad(
                    i + 1,
                    format!(
                        "{} columns: need time, displacement [, velocity]",
                        values.len()
                    ),
                ));
            }
        }
        if values.len() != columns {
            return Err(bad(
                i + 1,
                format!("{} columns, the first row has {columns}", values.len()),
            ));
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(bad(i + 1, format!("{v}: must be a finite number")));
        }
        if let Some(&prev) = t.last()
            && values[0] <= prev
        {
            return Err(bad(
                i + 1,
                format!(
                    "time {} s does not increase (the row before: {prev} s)",
                    values[0]
                ),
            ));
        }
        if t.len() >= MAX_ROWS {
            return Err(bad(i + 1, format!("more than {MAX_ROWS} rows")));
        }
        t.push(values[0]);
        x.push(values[1]);
        if columns == 3 {
            u.push(values[2]);
        }
    }
    if t.len() < 2 {
        return Err(HouleError::Scene(format!(
            "wavemaker.path = {path:?}: {} rows of numbers; the paddle file needs at least 2",
            t.len()
        )));
    }
    Ok((t, x, if columns == 3 { Some(u) } else { None }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_interpolation_is_linear_with_rest_outside() {
        let (t, x) = (vec![0.0, 1.0, 3.0], vec![0.0, 0.01, -0.01]);
        assert_eq!(interpolate(&t, &x, None, 0.5), (0.005, 0.01));
        assert_eq!(interpolate(&t, &x, None, 2.0), (0.0, -0.01));
        assert_eq!(interpolate(&t, &x, None, 5.0), (-0.01, 0.0));
        assert_eq!(interpolate(&t, &x, None, -1.0), (0.0, 0.0));
    }
}
