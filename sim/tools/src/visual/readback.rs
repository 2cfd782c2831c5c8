//! Reading a recording back with rerun's own decoder: what is in it, per entity, as plain data.
//! For tests and checks; the viewer is the way to look at one.

use super::paths;
use rerun::external::arrow::array::Array as _;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::external::re_log_types::{LogMsg, StoreKind};
use rerun::log::Chunk;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Why a recording could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{}: {source}", path.display())]
    Open {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: not a readable recording: {message}", path.display())]
    Decode { path: PathBuf, message: String },
}

/// The recording store of a `.rrd` file (the layout's store is counted, not kept).
#[derive(Debug)]
pub struct Recording {
    /// The recording ids of the recording stores found (one for a file of one run).
    pub recording_ids: Vec<String>,
    pub application_ids: Vec<String>,
    chunks: Vec<Chunk>,
    /// Messages of the layout (blueprint) store.
    pub blueprint_messages: usize,
    /// Whether the file ends with its footer (the index a finished file carries).
    pub has_footer: bool,
}

impl Recording {
    /// Decode a whole file.
    pub fn read(path: &Path) -> Result<Self, ReadError> {
        let file = std::fs::File::open(path).map_err(|source| ReadError::Open {
            path: path.to_path_buf(),
            source,
        })?;
        let decode = |message: String| ReadError::Decode {
            path: path.to_path_buf(),
            message,
        };
        let mut it = DecoderApp::decode_eager(std::io::BufReader::new(file))
            .map_err(|e| decode(e.to_string()))?;
        let mut r = Self {
            recording_ids: Vec::new(),
            application_ids: Vec::new(),
            chunks: Vec::new(),
            blueprint_messages: 0,
            has_footer: false,
        };
        for msg in &mut it {
            let msg = msg.map_err(|e| decode(e.to_string()))?;
            let id = msg.store_id();
            if id.kind() != StoreKind::Recording {
                r.blueprint_messages += 1;
                continue;
            }
            match &msg {
                LogMsg::SetStoreInfo(info) => {
                    let id = &info.info.store_id;
                    r.recording_ids.push(id.recording_id().to_string());
                    r.application_ids.push(id.application_id().to_string());
                }
                LogMsg::ArrowMsg(_, arrow) => {
                    let chunk = Chunk::from_arrow_msg(arrow).map_err(|e| decode(e.to_string()))?;
                    r.chunks.push(chunk);
                }
                LogMsg::BlueprintActivationCommand(_) => {}
            }
        }
        r.has_footer = !it
            .rrd_manifests()
            .map_err(|e| decode(e.to_string()))?
            .is_empty();
        Ok(r)
    }

    fn of(&self, entity: &str) -> impl Iterator<Item = &Chunk> {
        let entity = entity.trim_start_matches('/').to_string();
        self.chunks
            .iter()
            .filter(move |c| c.entity_path().to_string().trim_start_matches('/') == entity)
    }

    /// Every entity with data, without the leading `/`.
    pub fn entities(&self) -> BTreeSet<String> {
        self.chunks
            .iter()
            .map(|c| {
                c.entity_path()
                    .to_string()
                    .trim_start_matches('/')
                    .to_string()
            })
            .collect()
    }

    /// Static rows of an entity.
    pub fn static_rows(&self, entity: &str) -> usize {
        self.of(entity)
            .filter(|c| c.is_static())
            .map(Chunk::num_rows)
            .sum()
    }

    /// The `sim_time` of every temporal row of an entity, s, in time order.
    pub fn times_s(&self, entity: &str) -> Vec<f64> {
        let mut t: Vec<i64> = self
            .of(entity)
            .filter_map(|c| {
                c.timelines()
                    .get(&rerun::TimelineName::from_static_str(paths::TIMELINE))
            })
            .flat_map(|col| col.times_raw().iter().copied())
            .collect();
        t.sort_unstable();
        t.into_iter().map(|ns| ns as f64 * 1e-9).collect()
    }

    /// The rows of a plot: `sim_time` (s) and the values of its series, in time order.
    pub fn scalars(&self, entity: &str) -> Vec<(f64, Vec<f64>)> {
        let component = rerun::Scalars::descriptor_scalars().component;
        let mut rows = Vec::new();
        for c in self.of(entity) {
            let Some(col) = c
                .timelines()
                .get(&rerun::TimelineName::from_static_str(paths::TIMELINE))
            else {
                continue;
            };
            for (t, v) in col.times_raw().iter().zip(c.iter_slices::<f64>(component)) {
                rows.push((*t, v.to_vec()));
            }
        }
        rows.sort_by_key(|(t, _)| *t);
        rows.into_iter()
            .map(|(t, v)| (t as f64 * 1e-9, v))
            .collect()
    }

    /// The series' names of a plot.
    pub fn series_names(&self, entity: &str) -> Vec<String> {
        let component = rerun::SeriesLines::descriptor_names().component;
        self.of(entity)
            .filter(|c| c.is_static())
            .flat_map(|c| c.iter_slices::<String>(component).collect::<Vec<_>>())
            .flatten()
            .map(|s| s.as_str().to_string())
            .collect()
    }

    /// The text log: `sim_time` (s) and the text, in time order.
    pub fn events(&self) -> Vec<(f64, String)> {
        let component = rerun::TextLog::descriptor_text().component;
        let mut rows = Vec::new();
        for c in self.of(paths::EVENTS) {
            let Some(col) = c
                .timelines()
                .get(&rerun::TimelineName::from_static_str(paths::TIMELINE))
            else {
                continue;
            };
            for (t, texts) in col
                .times_raw()
                .iter()
                .zip(c.iter_slices::<String>(component))
            {
                for s in texts {
                    rows.push((*t, s.as_str().to_string()));
                }
            }
        }
        rows.sort_by_key(|(t, _)| *t);
        rows.into_iter()
            .map(|(t, s)| (t as f64 * 1e-9, s))
            .collect()
    }

    /// Every row of every entity as text (entity, static or the row's times, each component's
    /// values), sorted: equal for two recordings that hold the same data, whatever their row
    /// and chunk ids and however the rows were cut into chunks.
    pub fn content(&self) -> Vec<String> {
        let mut rows = Vec::new();
        for c in &self.chunks {
            let timelines: BTreeMap<String, &[i64]> = c
                .timelines()
                .iter()
                .map(|(name, col)| (name.to_string(), col.times_raw()))
                .collect();
            let mut columns: Vec<_> = c
                .components()
                .0
                .values()
                .map(|col| (col.descriptor.to_string(), &col.list_array))
                .collect();
            columns.sort_by(|a, b| a.0.cmp(&b.0));
            for i in 0..c.num_rows() {
                let when: Vec<String> = timelines
                    .iter()
                    .map(|(name, t)| format!("{name}={}", t[i]))
                    .collect();
                for (descriptor, list) in &columns {
                    if list.is_null(i) {
                        continue;
                    }
                    rows.push(format!(
                        "{} [{}] {descriptor}: {:?}",
                        c.entity_path(),
                        if c.is_static() {
                            "static".to_string()
                        } else {
                            when.join(" ")
                        },
                        list.value(i)
                    ));
                }
            }
        }
        rows.sort();
        rows
    }
}
