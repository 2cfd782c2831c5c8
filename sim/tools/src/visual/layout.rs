//! The default layout: the machine on the slope with the step's numbers and the event log under
//! it, the plots beside.
//!
//! The SDK builds the layout but sets none of a view's own properties (the 3D eye, a plot's
//! axis range or legend). Those are added here: the layout is built into memory, its views
//! found by name, and the properties logged into the same layout store before it is sent.
//!
//! The 3D view's origin is [`paths::FOLLOW`], the ground point under the CM (its transform
//! logged with every frame), so its camera, set relative to the origin, follows the machine:
//! from behind, a little downhill and above, looking along the slope's level direction, so the
//! slope's fall line and the machine's roll are seen edge-on.

use super::paths;
use super::sdk as rerun;
use super::series::{STABILITY_ANGLE, SeriesGroup};
use rerun::RecordingStream;
use rerun::blueprint::components::{Corner2D, PanelState};
use rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial3DView, Tabs, TextDocumentView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::external::re_log_types::{LogMsg, StoreKind};
use rerun::external::re_sdk_types::AsComponents;
use rerun::external::re_sdk_types::blueprint::archetypes::{
    EyeControls3D, LineGrid3D, PlotLegend, ScalarAxis,
};
use sim::terrain::Terrain;

/// The plots always in view; every other plot is a tab below them.
const MAIN_PLOTS: [(&str, &str); 3] = [
    (
        STABILITY_ANGLE,
        "Stability angle γ = atan(index), ° (whole, front, rear, polygon)",
    ),
    (
        "wheel_load_n",
        "Wheel loads, N (front frame blue, rear orange)",
    ),
    (
        "cylinder_force_n",
        "Cylinder oil forces, N (front blue, bogies teal, rear orange)",
    ),
];

const SCENE_VIEW: &str = "Machine on the slope (the camera follows it)";

/// The stability angles' fixed range, °: tipping at 0, the static margin on the paper's slope
/// about 10°.
pub(crate) const STABILITY_ANGLE_RANGE_DEG: [f64; 2] = [-45.0, 45.0];

/// The fixed ranges of the load plots, from the machine's weight W: a wheel's load 0 to W (all of
/// it on one tyre), a cylinder's force ±2W, both rounded up to whole kilonewtons, so the static
/// loads are not squeezed to the bottom by a spike as the machine lands on its side.
pub(crate) fn load_ranges_n(weight_n: f64) -> ([f64; 2], [f64; 2]) {
    let kn = |f: f64| (f / 1000.0).ceil().max(1.0) * 1000.0;
    (
        [0.0, kn(weight_n)],
        [-kn(2.0 * weight_n), kn(2.0 * weight_n)],
    )
}

/// The camera relative to the followed point, in the slope's terms (m): behind along the level
/// direction, down the fall line, above the ground along its normal; and the point it looks at.
/// Low over the ground and looking along its level direction, it sees the slope's cross-section,
/// and the machine's roll, edge-on.
pub(crate) const EYE_M: [f64; 3] = [-7.0, -2.2, 1.5];
pub(crate) const LOOK_AT_M: [f64; 3] = [1.5, 0.3, 0.7];

/// A point given in the slope's terms ([`EYE_M`]) relative to the followed point, in the world's
/// axes.
pub(crate) fn in_slope_terms(terrain: &Terrain, [ahead, uphill, above]: [f64; 3]) -> [f32; 3] {
    let (level, up) = super::scene::slope_directions(terrain);
    let p = ahead * level + uphill * up + above * terrain.normal();
    [p.x as f32, p.y as f32, p.z as f32]
}

fn title(name: &str) -> String {
    match name {
        "stability_index" => "Stability index d/h (runs to ±∞ as h crosses 0)".into(),
        "ltr" => "Load transfer ratio".into(),
        "cylinder_stop_force_n" => "Cylinder stroke-end stop forces, N".into(),
        "cylinder_length_m" => "Cylinder lengths, m".into(),
        "cylinder_rate_m_s" => "Cylinder rates, m/s".into(),
        "saturation" => "Saturation (bits: 1 force, 2 speed, 4 stroke)".into(),
        "speed_m_s" => "Speed, m/s".into(),
        "articulation_deg" => "Articulation, °".into(),
        "attitude_deg" => "Roll and pitch on the slope, °".into(),
        "roll_rate_deg_s" => "Roll rates, °/s".into(),
        "controller" => "Controller".into(),
        other => other.trim_start_matches("other/").replace('_', " "),
    }
}

/// The layout for a recording with these plots.
pub(super) fn blueprint(groups: &[SeriesGroup]) -> Blueprint {
    let view = |g: &SeriesGroup, name: String| -> ContainerLike {
        TimeSeriesView::new(name).with_origin(g.path()).into()
    };
    let mut main = Vec::new();
    for (name, caption) in MAIN_PLOTS {
        if let Some(g) = groups.iter().find(|g| g.name == name) {
            main.push(view(g, caption.to_string()));
        }
    }
    // The indices d/h, which the angles replace, come last.
    let mut tabbed: Vec<&SeriesGroup> = groups
        .iter()
        .filter(|g| !MAIN_PLOTS.iter().any(|(n, _)| *n == g.name))
        .filter(|g| !g.name.starts_with("other/"))
        .collect();
    tabbed.sort_by_key(|g| g.name == "stability_index");
    let others: Vec<ContainerLike> = tabbed.iter().map(|g| view(g, title(&g.name))).collect();
    let mut right = main;
    let shares: Vec<f32> = std::iter::repeat_n(1.3, right.len()).chain([1.0]).collect();
    right.push(Tabs::new(others).into());
    let scene = Vertical::new([
        Spatial3DView::new(SCENE_VIEW)
            .with_origin(paths::FOLLOW)
            .with_contents([format!("{}/**", paths::WORLD)])
            .into(),
        Horizontal::new([
            TextDocumentView::new("Now")
                .with_origin(paths::OVERLAY)
                .into(),
            TextLogView::new("Events").with_origin(paths::EVENTS).into(),
        ])
        .with_column_shares([1.3, 1.0])
        .into(),
    ])
    .with_row_shares([3.0, 1.0]);
    Blueprint::new(
        Horizontal::new([
            scene.into(),
            Vertical::new(right).with_row_shares(shares).into(),
        ])
        .with_column_shares([3.0, 2.0]),
    )
    .with_time_panel(
        TimePanel::new()
            .with_timeline(paths::TIMELINE)
            .with_state(PanelState::Collapsed),
    )
    .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}

/// A view's own property: the archetype's name (the last part of its path under the view) and
/// its value.
type Property = (&'static str, Box<dyn AsComponents>);

/// The properties of the named views: the 3D eye and no grid (the ground is drawn), the
/// stability angles' fixed range, every plot's legend in its top-left corner (the plots start
/// near the middle or the bottom).
fn properties(
    groups: &[SeriesGroup],
    terrain: &Terrain,
    weight_n: f64,
) -> Vec<(String, Vec<Property>)> {
    let (wheel_range, cylinder_range) = load_ranges_n(weight_n);
    let eye = EyeControls3D::update_fields()
        .with_position(in_slope_terms(terrain, EYE_M))
        .with_look_target(in_slope_terms(terrain, LOOK_AT_M))
        .with_eye_up([0.0, 0.0, 1.0]);
    let mut views: Vec<(String, Vec<Property>)> = vec![(
        SCENE_VIEW.to_string(),
        vec![
            ("EyeControls3D", Box::new(eye)),
            (
                "LineGrid3D",
                Box::new(LineGrid3D::update_fields().with_visible(false)),
            ),
        ],
    )];
    let legend = || -> Property {
        (
            "PlotLegend",
            Box::new(PlotLegend::update_fields().with_corner(Corner2D::LeftTop)),
        )
    };
    for (name, caption) in MAIN_PLOTS {
        let range = match name {
            STABILITY_ANGLE => STABILITY_ANGLE_RANGE_DEG,
            "wheel_load_n" => wheel_range,
            _ => cylinder_range,
        };
        let axis: Property = (
            "ScalarAxis",
            Box::new(ScalarAxis::update_fields().with_range(range)),
        );
        views.push((caption.to_string(), vec![legend(), axis]));
    }
    for g in groups {
        if !MAIN_PLOTS.iter().any(|(n, _)| *n == g.name) {
            views.push((title(&g.name), vec![legend()]));
        }
    }
    views
}

/// Send the layout for these plots and this ground to the recording, with the views'
/// properties the SDK has no setters for.
pub(super) fn send(
    rec: &RecordingStream,
    groups: &[SeriesGroup],
    terrain: &Terrain,
    weight_n: f64,
) -> rerun::RecordingStreamResult<()> {
    let (scratch, storage) = rerun::RecordingStreamBuilder::new(super::APPLICATION_ID).memory()?;
    blueprint(groups).send(&scratch, BlueprintActivation::default())?;
    let mut msgs = Vec::new();
    let mut activation = None;
    for msg in storage.take() {
        if msg.store_id().kind() != StoreKind::Blueprint {
            continue;
        }
        match msg {
            LogMsg::BlueprintActivationCommand(cmd) => activation = Some(cmd),
            other => msgs.push(other),
        }
    }
    let Some(activation) = activation else {
        return Ok(());
    };
    let views = view_ids(&msgs);
    let (props, props_storage) = rerun::RecordingStreamBuilder::new(super::APPLICATION_ID)
        .recording_id(activation.blueprint_id.recording_id().clone())
        .blueprint()
        .memory()?;
    props.set_time_sequence("blueprint", 0);
    for (name, properties) in properties(groups, terrain, weight_n) {
        let Some(id) = views.iter().find(|(n, _)| *n == name).map(|(_, id)| id) else {
            continue;
        };
        for (archetype, value) in properties {
            props.log(format!("{id}/{archetype}"), value.as_ref())?;
        }
    }
    msgs.extend(
        props_storage
            .take()
            .into_iter()
            .filter(|m| matches!(m, LogMsg::ArrowMsg(..))),
    );
    rec.send_blueprint(msgs, activation);
    Ok(())
}

/// Every view of a layout's messages: its name and its path (`view/<id>`).
fn view_ids(msgs: &[LogMsg]) -> Vec<(String, String)> {
    let name = rerun::external::re_sdk_types::blueprint::archetypes::ViewBlueprint::descriptor_display_name()
        .component;
    let mut views = Vec::new();
    for msg in msgs {
        let LogMsg::ArrowMsg(_, arrow) = msg else {
            continue;
        };
        let Ok(chunk) = rerun::log::Chunk::from_arrow_msg(arrow) else {
            continue;
        };
        let path = chunk.entity_path().to_string();
        let path = path.trim_start_matches('/');
        if !path.starts_with("view/") || path.matches('/').count() != 1 {
            continue;
        }
        for names in chunk.iter_slices::<String>(name) {
            for n in names {
                views.push((n.as_str().to_string(), path.to_string()));
            }
        }
    }
    views
}
