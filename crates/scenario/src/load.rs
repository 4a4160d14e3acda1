//! Reading a scenario: a file or a preset, `--set` overrides, key checks, then [`resolve`].

use std::path::Path;

use crate::error::{KeyError, Problem, ScenarioError};
use crate::examples::{EXAMPLES, Example};
use crate::expr::{escape_controls, quote};
use crate::file::ScenarioFile;
use crate::presets::{PRESETS, Preset};
use crate::{Scenario, keys, resolve};

/// Where a scenario comes from.
#[derive(Debug, Clone)]
pub enum Source<'a> {
    /// A TOML file.
    File(&'a Path),
    /// Scenario text in memory, with a label for errors.
    Text {
        /// What errors call it (`scenario`, a notebook cell, a file's path, …).
        label: &'a str,
        /// The TOML text.
        text: &'a str,
        /// The run's name when the text gives none.
        name: &'a str,
    },
    /// One of the report's presets.
    Preset(&'static Preset),
    /// A named example rig.
    Example(&'static Example),
}

impl Source<'static> {
    /// The preset `--preset` names: a report scenario by number (`3`) or name (`report-03`), or
    /// an example by name (`spin-up`); the error lists them all.
    pub fn preset(spec: &str) -> Result<Self, String> {
        let spec = spec.trim();
        if let Ok(n) = spec.parse::<u8>() {
            return Preset::get(n).map(Source::Preset);
        }
        if let Some(p) = PRESETS.iter().find(|p| p.name() == spec) {
            return Ok(Source::Preset(p));
        }
        if let Some(e) = Example::get(spec) {
            return Ok(Source::Example(e));
        }
        let names: Vec<&str> = EXAMPLES.iter().map(|e| e.name).collect();
        Err(format!(
            "--preset: no preset \"{}\"; give 1 to 10 (the report's scenarios) or one of {}",
            quote(spec),
            names.join(", ")
        ))
    }
}

impl Source<'_> {
    /// How messages name the source: its path, `preset 3`, `preset spin-up`, or a text's label.
    pub fn label(&self) -> String {
        match self {
            Source::File(p) => p.display().to_string(),
            Source::Text { label, .. } => label.to_string(),
            Source::Preset(p) => format!("preset {}", p.number),
            Source::Example(e) => format!("preset {}", e.name),
        }
    }
}

/// How an error in an override names its origin: `--set KEY=VALUE`, the flag that gave it.
const OVERRIDE_ORIGIN: &str = "--set ";

impl ScenarioError {
    /// Whether the error is in one of [`load`]'s overrides (its origin the `--set` flag) rather
    /// than in the source, so that a caller without flags can name the source instead.
    pub fn is_in_an_override(&self) -> bool {
        self.origin.starts_with(OVERRIDE_ORIGIN)
    }
}

/// Reads, overrides, checks and resolves a scenario. `overrides` are `(dotted.key, value)` pairs
/// applied in order on top of the source.
pub fn load(source: &Source, overrides: &[(String, String)]) -> Result<Scenario, ScenarioError> {
    let label = source.label();
    let fail = |problem: Problem| ScenarioError { origin: label.clone(), problem };
    let (text, default_name) = match source {
        Source::File(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| fail(Problem::Unreadable(e)))?;
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scenario".into());
            (text, stem)
        }
        Source::Text { text, name, .. } => (text.to_string(), name.to_string()),
        Source::Preset(p) => (p.to_toml(), p.name()),
        Source::Example(e) => (e.toml.to_string(), e.name.to_string()),
    };
    let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| fail(toml_problem(&text, &e)))?;
    for (key, value) in overrides {
        apply_override(&mut table, key, value)
            .map_err(|e| ScenarioError::key(format!("{OVERRIDE_ORIGIN}{}={}", quote(key), quote(value)), e))?;
    }
    keys::check(&table, "").map_err(|e| fail(e.into()))?;
    let file: ScenarioFile = serde_path_to_error::deserialize(toml::Value::Table(table))
        .map_err(|e| fail(KeyError::new(quote(&e.path().to_string()), library_message(e.inner().message())).into()))?;
    resolve(file, &default_name).map_err(|e| fail(e.into()))
}

/// Where a TOML syntax error is, and what it says.
fn toml_problem(text: &str, e: &toml::de::Error) -> Problem {
    let message = escape_controls(&e.message().trim().replace('\n', " "));
    let (line, column) = e.span().map_or((1, 1), |span| {
        let before = &text[..span.start.min(text.len())];
        (before.matches('\n').count() + 1, before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1)
    });
    Problem::MalformedToml { line, column, message }
}

/// Sets `key` (a dotted path to a known value) to `raw`, read as a TOML value when it is one
/// (`0.5`, `true`, `[[1, 0], [0, 1]]`) and as a string otherwise (`2*pi`, `joint`). Setting a
/// key of `[model.pole]` drops a `model.pole_rate` shorthand, and the other way round; setting
/// `model.pole.kind`, `model.pole.torque.kind` or `model.damping.kind` drops the keys the new
/// kind does not use.
pub fn apply_override(table: &mut toml::Table, key: &str, raw: &str) -> Result<(), KeyError> {
    keys::find(key)?;
    keys::displace_shorthand_in(table, key);
    let value = format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.trim().to_string()));
    let mut parts: Vec<&str> = key.split('.').collect();
    let leaf = parts.pop().unwrap_or(key);
    let mut node = &mut *table;
    for part in parts {
        let entry = node.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        node = match entry {
            toml::Value::Table(t) => t,
            _ => return Err(KeyError::new(part, "is not a table")),
        };
    }
    let kind = value.as_str().map(str::to_string);
    node.insert(leaf.to_string(), value);
    if let Some(kind) = kind {
        keys::prune_for_kind(table, key, &kind);
    }
    Ok(())
}

/// Longest library message kept in an error, characters: serde quotes the whole offending value.
const MAX_MESSAGE: usize = 200;

/// A library's message, shortened to [`MAX_MESSAGE`] characters with `…`.
fn library_message(message: &str) -> String {
    let mut chars = message.chars();
    let head: String = chars.by_ref().take(MAX_MESSAGE).collect();
    if chars.next().is_some() { format!("{head}…") } else { head }
}
