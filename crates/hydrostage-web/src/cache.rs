//! Answers of `POST /api/simulate` kept for requests that come again byte for byte.
//!
//! A flight is a pure function of its request (the rocket, the `?points=`, and this
//! server's limits), so an answer can be served again without flying: the page asks for
//! the same preset again and again, and a class of students loading the Table 1 rocket at
//! once costs one flight. The cache holds the last [`CAPACITY`] answers, oldest out first.
//! Our own dozen lines rather than an LRU crate: at this size a scan of hashes costs
//! nothing and the order of eviction does not matter.

use std::collections::hash_map::DefaultHasher;
use std::collections::VecDeque;
use std::hash::{Hash, Hasher};
use std::sync::Mutex;

use axum::body::Bytes;

/// Answers kept.
pub const CAPACITY: usize = 64;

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

/// The last answers, by request.
#[derive(Debug, Default)]
pub struct AnswerCache {
    entries: Mutex<VecDeque<(Key, Bytes)>>,
}

impl AnswerCache {
    /// The answer to `key`, if it is kept.
    pub fn get(&self, key: &Key) -> Option<Bytes> {
        let entries = self.entries.lock().ok()?;
        entries
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, answer)| answer.clone())
    }

    /// Keeps `answer` for `key`, dropping the oldest answer when full.
    pub fn put(&self, key: Key, answer: Bytes) {
        // A poisoned lock (a panic while holding it) only means no caching from then on.
        let Ok(mut entries) = self.entries.lock() else {
            return;
        };
        if entries.iter().any(|(k, _)| *k == key) {
            return;
        }
        if entries.len() == CAPACITY {
            entries.pop_front();
        }
        entries.push_back((key, answer));
    }

    /// How many answers are kept.
    pub fn len(&self) -> usize {
        self.entries.lock().map_or(0, |e| e.len())
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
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

    #[test]
    fn the_oldest_answer_goes_first() {
        let cache = AnswerCache::default();
        let key = |i: usize| Key::new(&Bytes::from(format!("{i}")), 1);
        for i in 0..=CAPACITY {
            cache.put(key(i), Bytes::from(format!("answer {i}")));
        }
        assert_eq!(cache.len(), CAPACITY);
        assert_eq!(cache.get(&key(0)), None);
        assert_eq!(cache.get(&key(1)).as_deref(), Some(&b"answer 1"[..]));
        assert_eq!(
            cache.get(&key(CAPACITY)).as_deref(),
            Some(format!("answer {CAPACITY}").as_bytes())
        );
    }
}
