//! The rows of `results.csv` as the ranking sees them: the `--by` axes checked, the columns
//! found, each row's candidate, training case and figures.

use super::{INDEX_FIGURE, SPEED_FIGURE, TuneError};
use crate::sweep::{CaseStatus, ResultsRow, ResultsTable};

/// One row of `results.csv` as the ranking sees it.
#[derive(Debug)]
pub(super) struct Row {
    /// The values of the `--by` axes.
    pub candidate: Vec<String>,
    /// The values of the other axes, and the sample.
    pub case: Vec<String>,
    /// Ran to the end (`status` ok).
    pub ok: bool,
    pub rollover: bool,
    pub index: Option<f64>,
    pub speed: Option<f64>,
}

/// The columns the ranking reads.
#[derive(Debug)]
pub(super) struct Columns {
    by: Vec<usize>,
    training: Vec<usize>,
    pub sample: Option<usize>,
    rollover: usize,
    index: usize,
    pub speed: Option<usize>,
}

/// The `--by` list itself: not empty, no empty name, no name twice.
pub(super) fn check_by(by: &[String]) -> Result<(), TuneError> {
    if by.iter().all(String::is_empty) {
        return Err(TuneError::NoAxisNamed);
    }
    for (i, name) in by.iter().enumerate() {
        if name.is_empty() {
            return Err(TuneError::EmptyAxisName {
                list: by.join(","),
                place: i + 1,
            });
        }
        if by[..i].contains(name) {
            return Err(TuneError::RepeatedAxis { name: name.clone() });
        }
    }
    Ok(())
}

/// The columns of the `--by` axes, of the training axes and of the figures; every `--by` name
/// must be one of `axes`.
pub(super) fn columns(
    table: &ResultsTable,
    axes: &[String],
    by: &[String],
) -> Result<Columns, TuneError> {
    if let Some(name) = by.iter().find(|n| !axes.contains(n)) {
        return Err(TuneError::UnknownAxis {
            path: table.path.clone(),
            name: name.clone(),
            axes: axes.to_vec(),
        });
    }
    let need = |name: &String| table.column(name);
    Ok(Columns {
        by: by.iter().map(need).collect::<Result<_, _>>()?,
        training: axes
            .iter()
            .filter(|a| !by.contains(a))
            .map(need)
            .collect::<Result<_, _>>()?,
        sample: table.find("sample"),
        rollover: table.column("rollover")?,
        index: table.column(INDEX_FIGURE)?,
        speed: table.find(SPEED_FIGURE),
    })
}

/// One row of the table as the ranking sees it. A case that ran to the end must say whether
/// it rolled over, and its figures must be numbers (empty where the run has none).
pub(super) fn row(
    table: &ResultsTable,
    columns: &Columns,
    r: &ResultsRow,
) -> Result<Row, TuneError> {
    let ok = r.status == CaseStatus::Ok;
    let rollover = match (ok, r.rollover) {
        (_, Some(rolled)) => rolled,
        (false, None) => false,
        (true, None) => {
            return Err(table
                .bad_field(
                    r,
                    columns.rollover,
                    "empty for a case that ran to the end (expected true or false)",
                )
                .into());
        }
    };
    let mut case: Vec<String> = columns
        .training
        .iter()
        .map(|&i| r.field(i).to_owned())
        .collect();
    if let Some(s) = columns.sample {
        case.push(r.field(s).to_owned());
    }
    Ok(Row {
        candidate: columns.by.iter().map(|&i| r.field(i).to_owned()).collect(),
        case,
        ok,
        rollover,
        index: if ok {
            table.figure(r, columns.index)?
        } else {
            None
        },
        speed: match columns.speed {
            Some(i) if ok => table.figure(r, i)?,
            _ => None,
        },
    })
}
