//! CSV output: a header and rows of `f64`, through the `csv` crate, every
//! number in one format that parses back to the same bits (the shortest
//! round-trip representation of `ryu`, as `csv` writes floats: `0.001`,
//! `1e-7`, `NaN`, `inf`).

use std::io::Write;
use std::path::Path;

use crate::SimError;

/// Writes `header` and `rows` as CSV into `out`.
///
/// # Errors
/// A row whose length differs from the header's, an I/O error.
pub fn write<'a, W: Write>(
    out: W,
    header: &[&str],
    rows: impl IntoIterator<Item = &'a [f64]>,
) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(header)?;
    for r in rows {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}

/// The CSV text of [`write()`].
///
/// # Errors
/// A row whose length differs from the header's.
pub fn to_string<'a>(
    header: &[&str],
    rows: impl IntoIterator<Item = &'a [f64]>,
) -> Result<String, csv::Error> {
    let mut buf = Vec::new();
    write(&mut buf, header, rows)?;
    // The writer emits only the header's text and ASCII numbers.
    Ok(String::from_utf8_lossy(&buf).into_owned())
}

/// [`write()`] into the file `path` (created or truncated).
///
/// # Errors
/// [`SimError::Io`] if the file cannot be created, [`SimError::Csv`] if
/// writing fails.
pub fn write_file<'a>(
    path: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = &'a [f64]>,
) -> Result<(), SimError> {
    let f = std::fs::File::create(path).map_err(SimError::io(path))?;
    write(std::io::BufWriter::new(f), header, rows).map_err(|source| SimError::Csv {
        path: path.to_owned(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_parses_back_to_the_same_bits() {
        let vals = [
            0.0,
            -0.0,
            1.0,
            0.1 + 0.2,
            1e-300,
            -2.5e300,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            std::f64::consts::PI,
            f64::INFINITY,
            f64::NEG_INFINITY,
            123_456_789.123_456_78,
        ];
        let text = to_string(
            &["a", "b"],
            vals.chunks(1)
                .map(|c| [c[0], -c[0]])
                .collect::<Vec<_>>()
                .iter()
                .map(|r| &r[..]),
        )
        .unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("a,b"));
        for (line, v) in lines.zip(vals) {
            let mut it = line.split(',').map(|s| s.parse::<f64>().unwrap());
            assert_eq!(it.next().unwrap().to_bits(), v.to_bits(), "{line}");
            assert_eq!(it.next().unwrap().to_bits(), (-v).to_bits(), "{line}");
        }
        let nan = to_string(&["x"], [&[f64::NAN][..]]).unwrap();
        assert!(nan.lines().nth(1).unwrap().parse::<f64>().unwrap().is_nan());
    }

    #[test]
    fn a_short_row_is_an_error() {
        assert!(to_string(&["a", "b"], [&[1.0][..]]).is_err());
    }
}
