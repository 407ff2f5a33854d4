//! Logged joint data as CSV: a header naming the columns, then one sample per line.
//!
//! Columns: `t` (s), `q1..qn`, optionally `qd1..qdn` and `qdd1..qddn`, and `tau1..taun` (the
//! joint torques or forces, in the description's units). Any order; lines starting with `#`
//! and blank lines are skipped; other columns are ignored and named once on standard error.
//! The file is read one line at a time, so an hour of 1 kHz data never sits in memory.

use std::fmt;
use std::io::BufRead;

/// Bad data: the file, the line (1-based) where known, and what is wrong and accepted.
#[derive(Debug, Clone, PartialEq)]
pub struct DataError {
    /// The file.
    pub file: String,
    /// The line, 1-based, if the problem is on one.
    pub line: Option<usize>,
    /// What is wrong, and what is accepted.
    pub message: String,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for DataError {}

/// Which columns a reader must find.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    /// A trajectory: `t`, `q`, `qd`, `qdd` (what `excite` writes, `simulate` reads).
    Trajectory,
    /// Measurements: `t`, `q`, `tau`; `qd` and `qdd` if given (what `identify` reads).
    Measurements,
}

/// One line of data.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Row {
    /// The line it was read from (1-based).
    pub line: usize,
    /// Time (s).
    pub t: f64,
    /// Positions.
    pub q: Vec<f64>,
    /// Velocities (empty if the file has none).
    pub qd: Vec<f64>,
    /// Accelerations (empty if the file has none).
    pub qdd: Vec<f64>,
    /// Torques (empty if the file has none).
    pub tau: Vec<f64>,
}

/// Where each quantity is in a line.
#[derive(Debug, Clone)]
struct Layout {
    t: usize,
    q: Vec<usize>,
    qd: Option<Vec<usize>>,
    qdd: Option<Vec<usize>>,
    tau: Option<Vec<usize>>,
    names: Vec<String>,
}

/// Reads rows from CSV text; see the module documentation.
pub struct Reader<R> {
    input: R,
    file: String,
    line: usize,
    text: String,
    layout: Layout,
    last_t: Option<f64>,
    values: Vec<f64>,
    /// Columns in the header that are not read.
    pub ignored: Vec<String>,
}

impl<R: BufRead> Reader<R> {
    /// Reads the header of `input` (named `file` in errors) for a robot of `dof` joints.
    pub fn new(mut input: R, file: &str, dof: usize, needs: Needs) -> Result<Self, DataError> {
        let mut text = String::new();
        let mut line = 0;
        let err = |line: Option<usize>, message: String| DataError {
            file: file.to_string(),
            line,
            message,
        };
        loop {
            text.clear();
            line += 1;
            let read = input
                .read_line(&mut text)
                .map_err(|e| err(Some(line), format!("cannot read: {e}")))?;
            if read == 0 {
                return Err(err(
                    None,
                    "no header line; accepted: a first line naming the columns, such as `t,q1,q2,tau1,tau2`".into(),
                ));
            }
            let trimmed = text.trim();
            if !trimmed.is_empty() && !trimmed.starts_with('#') {
                break;
            }
        }
        let names: Vec<String> = text
            .trim()
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let find = |name: &str| names.iter().position(|n| n == name);
        for (k, name) in names.iter().enumerate() {
            if names[..k].contains(name) {
                return Err(err(Some(line), format!("column `{name}` appears twice")));
            }
        }
        let joint_columns = |prefix: &str| -> Result<Option<Vec<usize>>, DataError> {
            let found: Vec<Option<usize>> =
                (1..=dof).map(|j| find(&format!("{prefix}{j}"))).collect();
            if found.iter().all(Option::is_none) {
                return Ok(None);
            }
            let missing: Vec<String> = (1..=dof)
                .filter(|&j| found[j - 1].is_none())
                .map(|j| format!("{prefix}{j}"))
                .collect();
            if !missing.is_empty() {
                return Err(err(
                    Some(line),
                    format!(
                        "missing column(s) {}; accepted: all of {prefix}1..{prefix}{dof} for this {dof}-joint robot, or none",
                        missing.join(", ")
                    ),
                ));
            }
            Ok(Some(found.into_iter().flatten().collect()))
        };
        let required = |prefix: &str, cols: Option<Vec<usize>>| {
            cols.ok_or_else(|| {
                err(
                    Some(line),
                    format!(
                        "no `{prefix}` columns; accepted: {prefix}1..{prefix}{dof} for this {dof}-joint robot (header: {})",
                        names.join(",")
                    ),
                )
            })
        };
        let t = find("t").ok_or_else(|| {
            err(
                Some(line),
                format!("no time column `t`; the header is `{}`", names.join(",")),
            )
        })?;
        let q = required("q", joint_columns("q")?)?;
        let (qd, qdd) = (joint_columns("qd")?, joint_columns("qdd")?);
        let tau = joint_columns("tau")?;
        let (qd, qdd, tau) = match needs {
            Needs::Trajectory => (Some(required("qd", qd)?), Some(required("qdd", qdd)?), None),
            Needs::Measurements => {
                if qd.is_some() != qdd.is_some() {
                    return Err(err(
                        Some(line),
                        "velocities without accelerations or the other way round; accepted: both qd and qdd columns, or neither (then they are found by filtering q)".into(),
                    ));
                }
                (qd, qdd, Some(required("tau", tau)?))
            }
        };
        let mut used = vec![t];
        used.extend(&q);
        for cols in [&qd, &qdd, &tau].into_iter().flatten() {
            used.extend(cols);
        }
        let ignored = names
            .iter()
            .enumerate()
            .filter(|(k, _)| !used.contains(k))
            .map(|(_, n)| n.clone())
            .collect();
        Ok(Reader {
            input,
            file: file.to_string(),
            line,
            text,
            layout: Layout {
                t,
                q,
                qd,
                qdd,
                tau,
                names,
            },
            last_t: None,
            values: Vec::new(),
            ignored,
        })
    }

    /// Whether the file gives velocities and accelerations.
    pub fn has_derivatives(&self) -> bool {
        self.layout.qd.is_some()
    }

    fn error(&self, message: String) -> DataError {
        DataError {
            file: self.file.clone(),
            line: Some(self.line),
            message,
        }
    }

    /// Reads the next sample into `row`; `false` at the end of the file.
    pub fn next_into(&mut self, row: &mut Row) -> Result<bool, DataError> {
        loop {
            self.text.clear();
            self.line += 1;
            let read = self
                .input
                .read_line(&mut self.text)
                .map_err(|e| self.error(format!("cannot read: {e}")))?;
            if read == 0 {
                return Ok(false);
            }
            let trimmed = self.text.trim();
            if !trimmed.is_empty() && !trimmed.starts_with('#') {
                break;
            }
        }
        let mut values = std::mem::take(&mut self.values);
        let parsed = parse_fields(self.text.trim(), &self.layout.names, &mut values);
        self.values = values;
        parsed.map_err(|m| self.error(m))?;
        let (layout, values) = (&self.layout, &self.values);
        let t = values[layout.t];
        if let Some(last) = self.last_t
            && t <= last
        {
            return Err(DataError {
                file: self.file.clone(),
                line: Some(self.line),
                message: format!(
                    "time {t} s does not come after the previous line's {last} s; accepted: strictly increasing time"
                ),
            });
        }
        self.last_t = Some(t);
        row.line = self.line;
        row.t = t;
        let fill = |into: &mut Vec<f64>, cols: Option<&Vec<usize>>| {
            into.clear();
            if let Some(cols) = cols {
                into.extend(cols.iter().map(|&c| values[c]));
            }
        };
        fill(&mut row.q, Some(&layout.q));
        fill(&mut row.qd, layout.qd.as_ref());
        fill(&mut row.qdd, layout.qdd.as_ref());
        fill(&mut row.tau, layout.tau.as_ref());
        Ok(true)
    }
}

/// Parses one line's fields into `values`, one per column of `names`.
fn parse_fields(text: &str, names: &[String], values: &mut Vec<f64>) -> Result<(), String> {
    values.clear();
    for field in text.split(',') {
        let k = values.len();
        if k >= names.len() {
            values.push(0.0);
            continue;
        }
        let field = field.trim();
        let v: f64 = field.parse().map_err(|_| {
            format!(
                "column `{}`: `{field}` is not a number; accepted: a decimal number such as 0.125 or -1.5e-3",
                names[k]
            )
        })?;
        if !v.is_finite() {
            return Err(format!(
                "column `{}`: {v} is not a finite number; accepted: finite values only (drop or repair the sample)",
                names[k]
            ));
        }
        values.push(v);
    }
    if values.len() != names.len() {
        return Err(format!(
            "{} values where the header names {} columns",
            values.len(),
            names.len()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, needs: Needs) -> Result<Vec<Row>, DataError> {
        let mut r = Reader::new(text.as_bytes(), "log.csv", 2, needs)?;
        let mut out = Vec::new();
        let mut row = Row::default();
        while r.next_into(&mut row)? {
            out.push(row.clone());
        }
        Ok(out)
    }

    #[test]
    fn reads_columns_in_any_order_and_skips_comments() {
        let rows = read(
            "# a log\ntau2,t,q1,current,q2,tau1\n\n1,0.0,0.1,9,0.2,3\n# pause\n2,0.001,0.11,9,0.21,4\n",
            Needs::Measurements,
        )
        .unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[1].line, 6);
        assert_eq!(rows[1].q, vec![0.11, 0.21]);
        assert_eq!(rows[1].tau, vec![4.0, 2.0]);
        assert!(rows[1].qd.is_empty());
    }

    #[test]
    fn names_the_line_and_column_of_bad_values() {
        let head = "t,q1,q2,tau1,tau2\n";
        let cases = [
            ("0,0,0,0,0\n0.001,0,nan,0,0\n", 3, "`q2`"),
            ("0,0,0,0,0\n0.001,0,x,0,0\n", 3, "not a number"),
            ("0,0,0,0,0\n0,0,0,0,0\n", 3, "strictly increasing"),
            ("0,0,0,0,0\n0.001,0,0,0\n", 3, "4 values"),
            ("0,0,0,0,inf\n", 2, "finite"),
        ];
        for (body, line, says) in cases {
            let e = read(&format!("{head}{body}"), Needs::Measurements).unwrap_err();
            assert_eq!(e.line, Some(line), "{e}");
            assert!(e.to_string().contains(says), "{e}");
            assert!(
                e.to_string().starts_with(&format!("log.csv:{line}: ")),
                "{e}"
            );
        }
    }

    #[test]
    fn missing_columns_are_named() {
        for (header, says) in [
            ("t,q1,tau1,tau2\n", "missing column(s) q2"),
            ("q1,q2,tau1,tau2\n", "no time column"),
            ("t,q1,q2\n", "no `tau` columns"),
            ("t,q1,q2,qd1,qd2,tau1,tau2\n", "both qd and qdd"),
            ("t,q1,q1,tau1,tau2\n", "appears twice"),
            ("", "no header"),
        ] {
            let e = read(header, Needs::Measurements).unwrap_err();
            assert!(e.to_string().contains(says), "{header}: {e}");
        }
        let e = read("t,q1,q2,qd1,qd2\n", Needs::Trajectory).unwrap_err();
        assert!(e.to_string().contains("no `qdd` columns"), "{e}");
    }
}
