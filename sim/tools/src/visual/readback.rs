//! Reading a recording back with rerun's own decoder: what is in it, per entity, as plain data.
//! For tests and checks; the viewer is the way to look at one.

use super::paths;
use super::sdk as rerun;
use rerun::external::arrow::array::Array as _;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::external::re_log_types::{LogMsg, StoreKind};
use rerun::log::Chunk;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Why a recording could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{}", path.display())]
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
    /// The layout (blueprint) store's chunks.
    layout: Vec<Chunk>,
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
            layout: Vec::new(),
            blueprint_messages: 0,
            has_footer: false,
        };
        for msg in &mut it {
            let msg = msg.map_err(|e| decode(e.to_string()))?;
            let id = msg.store_id();
            if id.kind() != StoreKind::Recording {
                r.blueprint_messages += 1;
                if let LogMsg::ArrowMsg(_, arrow) = &msg {
                    let chunk = Chunk::from_arrow_msg(arrow).map_err(|e| decode(e.to_string()))?;
                    r.layout.push(chunk);
                }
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
        in_store(&self.chunks, entity)
    }

    /// The layout's entities (`viewport`, `container/<id>`, `view/<id>`, `view/<id>/<property>`,
    /// …), without the leading `/`.
    pub fn layout_entities(&self) -> BTreeSet<String> {
        entity_names(&self.layout)
    }

    /// Texts of one component of a layout entity (a view's name or origin), per row.
    pub fn layout_texts(&self, entity: &str, component: rerun::ComponentIdentifier) -> Vec<String> {
        in_store(&self.layout, entity)
            .flat_map(|c| c.iter_slices::<String>(component).collect::<Vec<_>>())
            .flatten()
            .map(|s| s.as_str().to_string())
            .collect()
    }

    /// Three-vector values of one component of a layout entity (an eye's position), per row.
    pub fn layout_vec3s(
        &self,
        entity: &str,
        component: rerun::ComponentIdentifier,
    ) -> Vec<[f32; 3]> {
        in_store(&self.layout, entity)
            .flat_map(|c| c.iter_slices::<[f32; 3]>(component).collect::<Vec<_>>())
            .flat_map(<[[f32; 3]]>::to_vec)
            .collect()
    }

    /// Every entity with data, without the leading `/`.
    pub fn entities(&self) -> BTreeSet<String> {
        entity_names(&self.chunks)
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

    /// The `sim_time` (s; `None` on a static row) of each row of `entity` that holds
    /// `component`, and what `read` makes of that row's values, in time order (static first).
    fn component_rows<'a, T>(
        &'a self,
        entity: &str,
        component: rerun::ComponentIdentifier,
        read: impl Fn(&'a Chunk) -> Vec<Vec<T>>,
    ) -> Vec<(Option<f64>, Vec<T>)> {
        let timeline = rerun::TimelineName::from_static_str(paths::TIMELINE);
        let mut rows = Vec::new();
        for c in self.of(entity) {
            let Some(list) = c.components().get_array(component) else {
                continue;
            };
            // The slices skip null rows: keep the times of the others.
            let valid: Vec<usize> = (0..c.num_rows()).filter(|&i| !list.is_null(i)).collect();
            let times: Vec<Option<i64>> = match c.timelines().get(&timeline) {
                Some(col) if !c.is_static() => {
                    valid.iter().map(|&i| Some(col.times_raw()[i])).collect()
                }
                _ => vec![None; valid.len()],
            };
            rows.extend(times.into_iter().zip(read(c)));
        }
        rows.sort_by_key(|(t, _)| *t);
        rows.into_iter()
            .map(|(t, v)| (t.map(|ns| ns as f64 * 1e-9), v))
            .collect()
    }

    /// Three-vector values (positions, translations, vectors) of one component, per row.
    pub fn vec3s(
        &self,
        entity: &str,
        component: rerun::ComponentIdentifier,
    ) -> Vec<(Option<f64>, Vec<[f32; 3]>)> {
        self.component_rows(entity, component, |c| {
            c.iter_slices::<[f32; 3]>(component)
                .map(<[[f32; 3]]>::to_vec)
                .collect()
        })
    }

    /// Colours (`0xRRGGBBAA`) of one component, per row.
    pub fn colours(
        &self,
        entity: &str,
        component: rerun::ComponentIdentifier,
    ) -> Vec<(Option<f64>, Vec<[u8; 3]>)> {
        self.component_rows(entity, component, |c| {
            c.iter_slices::<u32>(component)
                .map(|s| {
                    s.iter()
                        .map(|rgba| {
                            let [r, g, b, _] = rgba.to_be_bytes();
                            [r, g, b]
                        })
                        .collect()
                })
                .collect()
        })
    }

    /// Texts (labels, documents) of one component, per row.
    pub fn texts(
        &self,
        entity: &str,
        component: rerun::ComponentIdentifier,
    ) -> Vec<(Option<f64>, Vec<String>)> {
        self.component_rows(entity, component, |c| {
            c.iter_slices::<String>(component)
                .map(|s| s.iter().map(|t| t.as_str().to_string()).collect())
                .collect()
        })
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

/// The entities of `chunks`, without the leading `/`.
fn entity_names(chunks: &[Chunk]) -> BTreeSet<String> {
    chunks
        .iter()
        .map(|c| {
            c.entity_path()
                .to_string()
                .trim_start_matches('/')
                .to_string()
        })
        .collect()
}

fn in_store<'a>(chunks: &'a [Chunk], entity: &str) -> impl Iterator<Item = &'a Chunk> {
    let entity = entity.trim_start_matches('/').to_string();
    chunks
        .iter()
        .filter(move |c| c.entity_path().to_string().trim_start_matches('/') == entity)
}
