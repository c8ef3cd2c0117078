//! Undo and redo of every change to the material.

use texcore::Material;

/// Snapshots of the material before each change.
#[derive(Default)]
pub struct History {
    undo: Vec<Material>,
    redo: Vec<Material>,
    /// What the last recorded change edited, so one slider drag is one step.
    last_key: Option<String>,
}

/// Most snapshots kept.
const LIMIT: usize = 500;

impl History {
    /// Records `before` as the state to return to, unless this change
    /// continues the previous one (the same `key`, e.g. one slider drag).
    pub fn record(&mut self, before: &Material, key: &str, continuing: bool) {
        if continuing && self.last_key.as_deref() == Some(key) {
            return;
        }
        self.undo.push(before.clone());
        if self.undo.len() > LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
        self.last_key = Some(key.to_string());
    }

    /// Steps back: returns the material to show, given the current one.
    pub fn undo(&mut self, current: &Material) -> Option<Material> {
        let previous = self.undo.pop()?;
        self.redo.push(current.clone());
        self.last_key = None;
        Some(previous)
    }

    /// Steps forward again.
    pub fn redo(&mut self, current: &Material) -> Option<Material> {
        let next = self.redo.pop()?;
        self.undo.push(current.clone());
        self.last_key = None;
        Some(next)
    }

    /// Whether there is anything to undo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is anything to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}
