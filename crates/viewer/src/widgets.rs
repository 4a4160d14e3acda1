//! Small widgets the panels share.

use std::ops::RangeInclusive;

use eframe::egui;

/// A labelled number field; true when it changed.
pub(crate) fn number(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut f64,
    speed: f64,
    range: RangeInclusive<f64>,
    unit: &str,
) -> bool {
    ui.horizontal(|ui| {
        ui.label(label);
        ui.add(egui::DragValue::new(value).speed(speed).range(range).suffix(unit).max_decimals(6)).changed()
    })
    .inner
}
