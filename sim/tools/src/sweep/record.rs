//! The case records: what became of each case, one JSON file per finished case
//! (`cases/NNNNNN.json`), the truth a resumed run, a merge and the tables are made from.

use super::Case;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What became of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStatus {
    /// The run completed (rolled over or not).
    Ok,
    /// The run started and diverged.
    Failed,
    /// The case could not be run: its scenario is invalid, or does not fit the chassis.
    Error,
}

impl CaseStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Failed => "failed",
            Self::Error => "error",
        }
    }
}

/// One finished case: `cases/NNNNNN.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    pub fingerprint: String,
    pub case: Case,
    pub status: CaseStatus,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    pub rollover: Option<bool>,
    /// Every numeric summary figure (`None` where the run has none). Written as exact decimal
    /// strings (shortest round trip), since a JSON reader need not read a number back to the
    /// same bits and results merged from records must equal results of the run itself.
    #[serde(with = "exact")]
    pub figures: BTreeMap<String, Option<f64>>,
    pub result_hash: Option<String>,
    /// Wall time of the case, s (the one thing that differs between two runs of it).
    pub wall_s: f64,
}

impl CaseRecord {
    /// The value of a figure, if the case has it.
    pub fn figure(&self, name: &str) -> Option<f64> {
        self.figures.get(name).copied().flatten()
    }
}

/// f64 values as the strings Rust prints and parses exactly.
mod exact {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use std::collections::BTreeMap;

    pub fn serialize<S: Serializer>(
        m: &BTreeMap<String, Option<f64>>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let text: BTreeMap<&String, Option<String>> = m
            .iter()
            .map(|(k, v)| (k, v.map(|v| v.to_string())))
            .collect();
        text.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<BTreeMap<String, Option<f64>>, D::Error> {
        let text = BTreeMap::<String, Option<String>>::deserialize(d)?;
        text.into_iter()
            .map(|(k, v)| {
                let v = v
                    .map(|t| t.parse::<f64>().map_err(serde::de::Error::custom))
                    .transpose()?;
                Ok((k, v))
            })
            .collect()
    }
}

/// Two records of one case agree (everything but the wall time).
pub(super) fn same_result(a: &CaseRecord, b: &CaseRecord) -> bool {
    a.status == b.status
        && a.rollover == b.rollover
        && a.result_hash == b.result_hash
        && a.error == b.error
}
