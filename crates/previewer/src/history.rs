//! Undo and redo: snapshots of the whole document before each change.

/// Snapshots of `T` before each change.
pub struct History<T> {
    undo: Vec<T>,
    redo: Vec<T>,
    /// What the last recorded change edited, so one slider drag (or one
    /// typed value) is one step.
    last_key: Option<String>,
}

impl<T> Default for History<T> {
    fn default() -> Self {
        Self { undo: Vec::new(), redo: Vec::new(), last_key: None }
    }
}

/// Most snapshots kept.
const LIMIT: usize = 500;

impl<T: Clone> History<T> {
    /// Records `before` as the state to return to, unless this change
    /// continues the previous one (the same `key` while the same
    /// interaction goes on, e.g. one slider drag).
    pub fn record(&mut self, before: &T, key: &str, continuing: bool) {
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

    /// Ends the current interaction: the next change is a new step even if
    /// it edits the same thing.
    pub fn break_merge(&mut self) {
        self.last_key = None;
    }

    /// Steps back: returns the state to show, given the current one.
    pub fn undo(&mut self, current: &T) -> Option<T> {
        let previous = self.undo.pop()?;
        self.redo.push(current.clone());
        self.last_key = None;
        Some(previous)
    }

    /// Steps forward again.
    pub fn redo(&mut self, current: &T) -> Option<T> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_interaction_is_one_step_and_a_new_one_is_another() {
        let mut h = History::default();
        h.record(&1, "a", true);
        h.record(&2, "a", true);
        h.break_merge();
        h.record(&3, "a", true);
        assert_eq!(h.undo(&4), Some(3));
        assert_eq!(h.undo(&3), Some(1));
        assert_eq!(h.undo(&1), None);
        assert_eq!(h.redo(&1), Some(3));
    }
}
