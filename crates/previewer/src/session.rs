//! The session: what the next start restores (the material being edited,
//! unsaved changes included, its file, the view). Written atomically to
//! `session.toml` in the data folder, so a full disk or a crash never
//! leaves half a session; read back with every value checked, so a damaged
//! or hand-edited session never stops the app from starting. A session
//! that cannot be used is kept beside it as a backup and reported, never
//! silently replaced.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use texcore::glam::Vec3;
use texcore::render::{Channel, Geometry, Light};

/// The session file's name in the data folder.
pub const SESSION_FILE: &str = "session.toml";

/// Largest session read (it holds one preset's text).
const SESSION_SIZE_LIMIT: u64 = texcore::file::PRESET_SIZE_LIMIT + (64 << 10);

/// What is remembered between sessions.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default)]
pub struct Session {
    /// The material being edited, as preset text (unsaved changes included).
    pub preset_text: String,
    /// The file it belongs to.
    pub path: Option<PathBuf>,
    /// The selected layer.
    pub selected: usize,
    /// Preview shape name.
    pub geometry: String,
    /// Showing the map the bake writes instead of the shape.
    pub map_view: bool,
    /// The map view repeated 2×2.
    pub tiled: bool,
    /// The channel shown ("lit", "color", ...).
    pub channel: String,
    /// Direction toward the light.
    pub light: [f32; 3],
    /// Animation time.
    pub time: f32,
    /// Show the unprojected bump mapping instead of the correct one.
    pub naive_bump: bool,
    /// How far randomize may go beyond the suggested ranges (0 to 1).
    pub beyond: f32,
    /// The UI zoom factor.
    pub zoom: f32,
}

impl Default for Session {
    fn default() -> Self {
        Self {
            preset_text: String::new(),
            path: None,
            selected: 0,
            geometry: Geometry::Sphere.name().into(),
            map_view: false,
            tiled: false,
            channel: Channel::Lit.name().into(),
            light: Light::default().direction.to_array(),
            time: 0.0,
            naive_bump: false,
            beyond: 0.0,
            zoom: 1.0,
        }
    }
}

/// Zoom factors the UI accepts from a session.
pub const ZOOM_RANGE: std::ops::RangeInclusive<f32> = 0.5..=3.0;

impl Session {
    /// The session with every value made usable: a zoom factor outside
    /// [`ZOOM_RANGE`] (or NaN) back to 1, a light that is not a direction
    /// back to the default, time finite, `beyond` within 0 to 1. The layer
    /// index is checked against the material when it is loaded.
    #[must_use]
    pub fn validated(mut self) -> Self {
        let d = Session::default();
        if !ZOOM_RANGE.contains(&self.zoom) {
            self.zoom = d.zoom;
        }
        let light = Vec3::from_array(self.light);
        self.light = if light.is_finite() {
            light.try_normalize().unwrap_or(Vec3::from_array(d.light))
        } else {
            Vec3::from_array(d.light)
        }
        .to_array();
        if !self.time.is_finite() || self.time.abs() > 1e6 {
            self.time = 0.0;
        }
        self.beyond = if self.beyond.is_finite() { self.beyond.clamp(0.0, 1.0) } else { 0.0 };
        if Geometry::from_name(&self.geometry).is_none() {
            self.geometry = d.geometry;
        }
        if !Channel::ALL.iter().any(|c| c.name() == self.channel) {
            self.channel = d.channel;
        }
        self
    }

    /// The session as saved.
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Writes the session into `dir` atomically.
    ///
    /// # Errors
    /// When it cannot be written; the previous session is then intact.
    pub fn save(&self, dir: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(dir)?;
        texcore::file::write_atomically(&dir.join(SESSION_FILE), self.to_toml().as_bytes())
    }
}

/// What reading the session found.
#[derive(Debug, Default)]
pub struct Restored {
    /// The session, validated; None when there was none or it was unusable.
    pub session: Option<Session>,
    /// The material it held, when that parses.
    pub material: Option<texcore::Material>,
    /// What went wrong, for the user (each names the backup kept).
    pub problems: Vec<String>,
}

/// Reads the session in `dir`. A session file that does not parse, or
/// whose material does not, is copied to a backup beside it and reported;
/// the view settings of a session whose material is broken are still used.
#[must_use]
pub fn restore(dir: &Path) -> Restored {
    let path = dir.join(SESSION_FILE);
    let mut restored = Restored::default();
    let text = match texcore::file::read_text_limited(&path, SESSION_SIZE_LIMIT) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return restored,
        Err(e) => {
            restored.problems.push(format!("The last session could not be read ({e}); {}", keep_backup(&path)));
            return restored;
        }
    };
    let session = match toml::from_str::<Session>(&text) {
        Ok(s) => s.validated(),
        Err(e) => {
            let reason = e.message().trim().to_string();
            restored.problems.push(format!("The last session is damaged ({reason}); {}", keep_backup(&path)));
            return restored;
        }
    };
    if !session.preset_text.trim().is_empty() {
        match texcore::parse_preset(&session.preset_text, "last session") {
            Ok(parsed) => restored.material = Some(parsed.material),
            Err(e) => restored
                .problems
                .push(format!("The last session's material could not be restored ({e}); {}", keep_backup(&path))),
        }
    }
    restored.session = Some(session);
    restored
}

/// Copies the session at `path` to a new backup file beside it and says
/// where; the backup is never overwritten by a later one.
fn keep_backup(path: &Path) -> String {
    let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    for n in 0..1000 {
        let suffix = if n == 0 { String::new() } else { format!("-{n}") };
        let backup = path.with_file_name(format!("session-unrestored-{stamp}{suffix}.toml"));
        if backup.exists() {
            continue;
        }
        return match std::fs::copy(path, &backup) {
            Ok(_) => format!("it was kept as {}", backup.display()),
            Err(e) => format!("a backup could not be made ({e}); the file is still at {}", path.display()),
        };
    }
    format!("the file is still at {}", path.display())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_that_would_crash_or_mislead_are_replaced() {
        let unknown = Session { channel: "infrared".into(), ..Session::default() }.validated();
        assert_eq!(unknown.channel, "lit", "an unknown channel shows the lit surface");
        for zoom in [0.0, f32::NAN, 1e6, -1.0] {
            assert_eq!(Session { zoom, ..Session::default() }.validated().zoom, 1.0, "zoom {zoom}");
        }
        let s = Session { time: f32::INFINITY, light: [f32::NAN, 0.0, 0.0], beyond: 7.0, ..Session::default() };
        let s = s.validated();
        assert_eq!(s.time, 0.0);
        assert_eq!(s.light, Session::default().light);
        assert_eq!(s.beyond, 1.0);
    }

    #[test]
    fn a_broken_session_is_reported_and_kept_as_a_backup() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(SESSION_FILE);
        let broken = "preset_text = \"format = 1\\nname = 'x'\\n[[layers]]\\ntexture = 'nope'\\n\"\nzoom = 0.0\n";
        std::fs::write(&path, broken).unwrap();
        let r = restore(dir.path());
        assert!(r.material.is_none());
        assert_eq!(r.session.as_ref().map(|s| s.zoom), Some(1.0), "the view still loads, validated");
        assert_eq!(r.problems.len(), 1, "{:?}", r.problems);
        assert!(r.problems[0].contains("unknown texture"), "{}", r.problems[0]);
        let backups: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().starts_with("session-unrestored-"))
            .collect();
        assert_eq!(backups.len(), 1);
        assert_eq!(std::fs::read_to_string(backups[0].path()).unwrap(), broken);
        // Not TOML at all.
        std::fs::write(&path, "\u{0}\u{1} not toml [[[").unwrap();
        let r = restore(dir.path());
        assert!(r.session.is_none() && r.problems[0].contains("damaged"), "{:?}", r.problems);
    }

    #[test]
    fn sessions_round_trip_through_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let s = Session { preset_text: String::new(), time: 2.5, zoom: 1.5, ..Session::default() };
        s.save(dir.path()).unwrap();
        assert_eq!(restore(dir.path()).session, Some(s));
    }
}
