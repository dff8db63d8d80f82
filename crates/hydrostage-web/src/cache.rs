//! Answers of `POST /api/simulate` kept for requests that come again byte for byte.
//!
//! A flight is a pure function of its request (the rocket, the `?points=`, and this
//! server's limits), so an answer can be served again without flying: the page asks for
//! the same preset again and again, and a class of students loading the Table 1 rocket at
//! once costs one flight. The cache holds at most its budget in bytes (each entry counts
//! its answer and its request), evicting the least recently used answer first, and never
//! keeps an answer larger than [`MAX_SHARE`] of the budget (a `?points=all` answer can be
//! a hundred megabytes). Our own few lines rather than an LRU crate: the entries are few
//! (the budget over the size of an answer), so a scan of hashes costs nothing.

use std::collections::hash_map::DefaultHasher;
use std::collections::VecDeque;
use std::hash::{Hash, Hasher};
use std::sync::Mutex;

use axum::body::Bytes;

/// The largest answer kept is the budget divided by this.
pub const MAX_SHARE: usize = 8;

/// The request a cached answer is for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Key {
    hash: u64,
    body: Bytes,
    points: usize,
}

impl Key {
    /// The key of a request `body` asking for at most `points` samples a branch.
    pub fn new(body: &Bytes, points: usize) -> Self {
        let mut h = DefaultHasher::new();
        body.hash(&mut h);
        points.hash(&mut h);
        Self {
            hash: h.finish(),
            body: body.clone(),
            points,
        }
    }
}

/// Bytes an entry holds: its answer and its request.
fn size(key: &Key, answer: &Bytes) -> usize {
    key.body.len().saturating_add(answer.len())
}

#[derive(Debug, Default)]
struct Entries {
    /// Least recently used first.
    list: VecDeque<(Key, Bytes)>,
    /// The sum of [`size`] over `list`.
    bytes: usize,
}

/// The most recently used answers, by request, within a budget in bytes.
#[derive(Debug)]
pub struct AnswerCache {
    budget: usize,
    entries: Mutex<Entries>,
}

impl Default for AnswerCache {
    /// A cache of 256 MiB, as [`crate::Limits::default`] gives.
    fn default() -> Self {
        Self::new(256 * 1024 * 1024)
    }
}

impl AnswerCache {
    /// An empty cache that holds at most `budget` bytes.
    pub fn new(budget: usize) -> Self {
        Self {
            budget,
            entries: Mutex::new(Entries::default()),
        }
    }

    /// The answer to `key`, if it is kept (it becomes the most recently used).
    pub fn get(&self, key: &Key) -> Option<Bytes> {
        let mut entries = self.entries.lock().ok()?;
        let i = entries.list.iter().position(|(k, _)| k == key)?;
        let entry = entries.list.remove(i)?;
        let answer = entry.1.clone();
        entries.list.push_back(entry);
        Some(answer)
    }

    /// Keeps `answer` for `key`, dropping the least recently used answers until it fits;
    /// an answer larger than the budget over [`MAX_SHARE`] is not kept.
    pub fn put(&self, key: Key, answer: Bytes) {
        let bytes = size(&key, &answer);
        if bytes > self.budget / MAX_SHARE {
            return;
        }
        // A poisoned lock (a panic while holding it) only means no caching from then on.
        let Ok(mut entries) = self.entries.lock() else {
            return;
        };
        if entries.list.iter().any(|(k, _)| *k == key) {
            return;
        }
        while entries.bytes + bytes > self.budget {
            let Some((k, a)) = entries.list.pop_front() else {
                break;
            };
            entries.bytes -= size(&k, &a);
        }
        entries.bytes += bytes;
        entries.list.push_back((key, answer));
    }

    /// How many answers are kept.
    pub fn len(&self) -> usize {
        self.entries.lock().map_or(0, |e| e.list.len())
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Bytes kept (answers and their requests).
    pub fn bytes(&self) -> usize {
        self.entries.lock().map_or(0, |e| e.bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_come_back_for_the_same_request_only() {
        let cache = AnswerCache::default();
        let body = Bytes::from_static(b"{\"stage\": []}");
        cache.put(Key::new(&body, 1000), Bytes::from_static(b"answer"));
        assert_eq!(
            cache.get(&Key::new(&body, 1000)).as_deref(),
            Some(&b"answer"[..])
        );
        assert_eq!(cache.get(&Key::new(&body, 10)), None, "other points");
        let other = Bytes::from_static(b"{\"stage\": [] }");
        assert_eq!(cache.get(&Key::new(&other, 1000)), None, "other bytes");
    }

    fn key(i: usize) -> Key {
        Key::new(&Bytes::from(format!("{i:04}")), 1)
    }

    #[test]
    fn the_cache_stays_within_its_bytes_and_drops_the_least_recently_used() {
        // Entries of 4 + 96 = 100 bytes in a budget of 1000: ten fit.
        let cache = AnswerCache::new(1000);
        let answer = Bytes::from(vec![b'x'; 96]);
        for i in 0..10 {
            cache.put(key(i), answer.clone());
        }
        assert_eq!((cache.len(), cache.bytes()), (10, 1000));
        // Using 0 makes 1 the least recently used, so the eleventh answer drops 1.
        assert!(cache.get(&key(0)).is_some());
        cache.put(key(10), answer.clone());
        assert_eq!((cache.len(), cache.bytes()), (10, 1000));
        assert!(cache.get(&key(1)).is_none());
        assert!(cache.get(&key(0)).is_some());
        assert!(cache.get(&key(10)).is_some());
        // A larger answer drops as many as it needs.
        cache.put(key(11), Bytes::from(vec![b'x'; 121]));
        assert!(cache.bytes() <= 1000, "{}", cache.bytes());
        assert_eq!(cache.len(), 9);
    }

    #[test]
    fn an_answer_over_its_share_of_the_budget_is_not_kept() {
        let cache = AnswerCache::new(8000);
        cache.put(key(0), Bytes::from(vec![b'x'; 997]));
        assert_eq!(cache.len(), 0, "1001 bytes > 8000 / 8");
        cache.put(key(1), Bytes::from(vec![b'x'; 996]));
        assert_eq!(cache.len(), 1, "1000 bytes fit");
    }
}
