//! Rockets as JSON, as the web page and Python's dict constructor send them: the generated
//! rocket files as JSON, with edits only JSON can make (a `null`, an integer past `i64`, a
//! value that is no object where a table is expected, nesting past what a JSON parser allows,
//! a top level that is no object).

use proptest::prelude::*;
use proptest::sample::{select, Index};
use serde_json::{json, Value};

use super::documents::document_at;

/// One edit of a JSON value, at the node of depth-first index `at` (modulo the node count).
#[derive(Debug, Clone)]
pub enum Edit {
    Set(Index, Value),
    /// The node wrapped in `depth` arrays.
    Deepen(Index, usize),
    /// A key added to the node if it is an object.
    AddKey(Index, String, Value),
    /// The node's first key removed if it is an object.
    RemoveKey(Index),
}

fn leaf() -> BoxedStrategy<Value> {
    prop_oneof![
        Just(Value::Null),
        Just(json!(u64::MAX)),
        (i64::MAX as u64 + 1..=u64::MAX).prop_map(|u| json!(u)),
        Just(json!(i64::MIN)),
        any::<f64>().prop_map(|x| json!(x)),
        Just(json!(1e308)),
        Just(json!(5e-324)),
        any::<bool>().prop_map(|b| json!(b)),
        "\\PC{0,20}".prop_map(|s| json!(s)),
        select(vec![
            "600 mL",
            "8 atm",
            "1e999 Pa",
            "nan",
            "",
            "normal(nominal, 1 g)"
        ])
        .prop_map(|s| json!(s)),
        Just(json!([])),
        Just(json!({})),
        Just(json!([1, "a", null])),
        Just(json!({ "a": { "b": 1 } })),
    ]
    .boxed()
}

fn edit() -> BoxedStrategy<Edit> {
    prop_oneof![
        4 => (any::<Index>(), leaf()).prop_map(|(i, v)| Edit::Set(i, v)),
        1 => (any::<Index>(), 1usize..300).prop_map(|(i, d)| Edit::Deepen(i, d)),
        2 => (
            any::<Index>(),
            select(vec!["colour", "stage", "dry_mass", "mends", "", "ключ", "a.b", "[x]"]),
            leaf()
        )
            .prop_map(|(i, k, v)| Edit::AddKey(i, k.to_owned(), v)),
        1 => any::<Index>().prop_map(Edit::RemoveKey),
    ]
    .boxed()
}

fn count(v: &Value) -> usize {
    1 + match v {
        Value::Array(items) => items.iter().map(count).sum(),
        Value::Object(map) => map.values().map(count).sum(),
        _ => 0,
    }
}

/// The node of depth-first index `n` (0 is `v` itself).
fn node(v: &mut Value, n: usize) -> Option<&mut Value> {
    if n == 0 {
        return Some(v);
    }
    let mut rest = n - 1;
    let children: Vec<&mut Value> = match v {
        Value::Array(items) => items.iter_mut().collect(),
        Value::Object(map) => map.values_mut().collect(),
        _ => return None,
    };
    for child in children {
        let size = count(child);
        if rest < size {
            return node(child, rest);
        }
        rest -= size;
    }
    None
}

fn apply(mut v: Value, edit: &Edit) -> Value {
    let at = |i: &Index, v: &Value| i.index(count(v));
    match edit {
        Edit::Set(i, new) => {
            let n = at(i, &v);
            if let Some(slot) = node(&mut v, n) {
                *slot = new.clone();
            }
        }
        Edit::Deepen(i, depth) => {
            let n = at(i, &v);
            if let Some(slot) = node(&mut v, n) {
                let mut inner = slot.take();
                for _ in 0..*depth {
                    inner = Value::Array(vec![inner]);
                }
                *slot = inner;
            }
        }
        Edit::AddKey(i, key, new) => {
            let n = at(i, &v);
            if let Some(Value::Object(map)) = node(&mut v, n) {
                map.insert(key.clone(), new.clone());
            }
        }
        Edit::RemoveKey(i) => {
            let n = at(i, &v);
            if let Some(Value::Object(map)) = node(&mut v, n) {
                if let Some(k) = map.keys().next().cloned() {
                    map.remove(&k);
                }
            }
        }
    }
    v
}

/// A generated rocket file (every value valid, or mostly) as the JSON it stands for, with 0 to
/// 4 edits.
pub fn json_rocket() -> BoxedStrategy<Value> {
    let document = prop_oneof![document_at(0), document_at(1)];
    (document, proptest::collection::vec(edit(), 0..=4))
        .prop_map(|(text, edits)| {
            let start = toml::from_str::<toml::Table>(&text)
                .ok()
                .and_then(|t| serde_json::to_value(t).ok())
                .unwrap_or_else(|| json!({}));
            edits.iter().fold(start, apply)
        })
        .boxed()
}
