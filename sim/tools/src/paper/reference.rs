//! The paper's reported values, each as the band it stands for, with where the paper says it
//! (Cheng, Wang, Liu and Huang; `docs/paper.txt` of the shared documents). The tables print
//! them and the figures shade them, from this one list.
//!
//! A value the paper gives to one decimal ("−0.2") stands for the interval it rounds from; a
//! value given with a ratio between the controllers ("0.371, fuzzy about 3 % above PID") spans
//! PID to fuzzy; a range ("58.5 cm to 59.6 cm") is itself.

/// One reported value or range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Reported {
    pub lo: f64,
    pub hi: f64,
    /// The band in words, for the figures' labels.
    pub text: &'static str,
    /// As the paper puts it, for the tables.
    pub said: &'static str,
    /// Where the paper says it.
    pub source: &'static str,
}

impl Reported {
    /// The label of its band in a figure.
    pub fn band_label(&self, what: &str) -> String {
        format!("paper, {what}: {}", self.text)
    }
}

/// The least index left alone at 9 m/s ("−0.2" at 25°, Fig. 5's text; at 30°, the abstract's
/// "from −0.2 to 0.3").
pub(super) const OPEN_LOOP_9MS_MIN_INDEX: Reported = Reported {
    lo: -0.25,
    hi: -0.15,
    text: "≈ −0.2",
    said: "≈ −0.2",
    source: "section 3 (Fig. 5, 25°) and the abstract (30°)",
};

/// The least index under control at 9 m/s and `articulation_deg`: 0.371 at 25° (fuzzy about
/// 3 % above PID), 0.214 at 30° (about 2 %).
pub(super) fn controlled_min_index(articulation_deg: u32) -> Option<Reported> {
    match articulation_deg {
        25 => Some(Reported {
            lo: 0.371 / 1.03,
            hi: 0.371,
            text: "0.36–0.37",
            said: "≈ 0.371 (fuzzy; PID about 3 % lower)",
            source: "section 4 and conclusion 3: 0.371, fuzzy about 3 % above PID",
        }),
        30 => Some(Reported {
            lo: 0.214 / 1.02,
            hi: 0.214,
            text: "0.21",
            said: "≈ 0.214 (fuzzy; PID about 2 % lower)",
            source: "section 4 and conclusion 3: 0.214, fuzzy about 2 % above PID",
        }),
        _ => None,
    }
}

/// The inner (uphill, the turn's inside) and outer cylinders' lengths under control at 9 m/s
/// and `articulation_deg`, cm: Fig. 9 (25°) and Fig. 11 (30°).
pub(super) fn cylinder_ranges_cm(articulation_deg: u32) -> Option<[Reported; 2]> {
    match articulation_deg {
        25 => Some([
            Reported {
                lo: 61.0,
                hi: 61.6,
                text: "inner 61.0–61.6 cm",
                said: "inner 61.0 to 61.6 cm",
                source: "section 4, Fig. 9",
            },
            Reported {
                lo: 58.7,
                hi: 59.8,
                text: "outer 58.7–59.8 cm",
                said: "outer 58.7 to 59.8 cm",
                source: "section 4, Fig. 9",
            },
        ]),
        30 => Some([
            Reported {
                lo: 61.2,
                hi: 61.8,
                text: "inner 61.2–61.8 cm",
                said: "inner 61.2 to 61.8 cm",
                source: "section 4, Fig. 11",
            },
            Reported {
                lo: 58.5,
                hi: 59.6,
                text: "outer 58.5–59.6 cm",
                said: "outer 58.5 to 59.6 cm",
                source: "section 4, Fig. 11",
            },
        ]),
        _ => None,
    }
}
