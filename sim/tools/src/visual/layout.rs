//! The default layout: the machine on the slope with the event log under it, the plots beside.

use super::paths;
use super::series::SeriesGroup;
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel, Spatial3DView, Tabs,
    TextLogView, TimePanel, TimeSeriesView, Vertical,
};

/// The plots always in view; every other plot is a tab below them.
const MAIN_PLOTS: [(&str, &str); 3] = [
    (
        "stability_index",
        "Stability index (whole, front, rear, polygon)",
    ),
    ("ltr", "Load transfer ratio"),
    ("wheel_load_n", "Wheel loads, N"),
];

fn title(name: &str) -> String {
    match name {
        "cylinder_force_n" => "Cylinder oil forces, N".into(),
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
    let others: Vec<ContainerLike> = groups
        .iter()
        .filter(|g| !MAIN_PLOTS.iter().any(|(n, _)| *n == g.name))
        .filter(|g| !g.name.starts_with("other/"))
        .map(|g| view(g, title(&g.name)))
        .collect();
    let mut right = main;
    let shares: Vec<f32> = std::iter::repeat_n(1.0, right.len()).chain([1.4]).collect();
    right.push(Tabs::new(others).into());
    let scene = Vertical::new([
        Spatial3DView::new("Machine on the slope")
            .with_origin(paths::WORLD)
            .into(),
        TextLogView::new("Events").with_origin(paths::EVENTS).into(),
    ])
    .with_row_shares([4.0, 1.0]);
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
