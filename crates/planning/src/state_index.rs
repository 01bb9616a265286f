//! The states an exploration has met, numbered in the order met: each
//! state is a key of a fixed number of 64-bit words (for the local Büchi
//! WTS of Def. 5.4: system state, TBA location, clock ticks), stored once
//! in one flat array; a hash table of the numbers finds a key's number
//! without a second copy of the key or an allocation per state.

use std::hash::{BuildHasher, Hasher};

use hashbrown::HashTable;
use mitl::graph::StateMap;

use crate::budget::{table_bytes, table_growth, vec_bytes, vec_growth};

/// The hasher of the products' state tables (a multiply-rotate over words).
type Words = <StateMap<u64, u32> as HashLike>::Build;

/// Names the hasher builder of a map type.
trait HashLike {
    type Build: BuildHasher + Default;
}

impl<K, V, S: BuildHasher + Default> HashLike for std::collections::HashMap<K, V, S> {
    type Build = S;
}

/// Keys of `width` words, numbered `0, 1, …` in the order interned.
pub(crate) struct StateIndex {
    width: usize,
    words: Vec<u64>,
    table: HashTable<u32>,
    build: Words,
}

impl StateIndex {
    /// An empty index of keys of `width` words (`width ≥ 1`).
    pub(crate) fn new(width: usize) -> StateIndex {
        assert!(width > 0, "a state key has at least one word");
        StateIndex {
            width,
            words: Vec::new(),
            table: HashTable::new(),
            build: Words::default(),
        }
    }

    /// The number of keys.
    pub(crate) fn len(&self) -> usize {
        self.words.len() / self.width
    }

    /// The key numbered `id`.
    pub(crate) fn key(&self, id: u32) -> &[u64] {
        let at = id as usize * self.width;
        &self.words[at..at + self.width]
    }

    /// The number of `key`, interning it when it is new.
    ///
    /// # Panics
    /// When `key` is not `width` words long.
    pub(crate) fn intern(&mut self, key: &[u64]) -> u32 {
        assert_eq!(key.len(), self.width, "a state key of the wrong width");
        let hash = self.hash(key);
        let (width, words) = (self.width, &self.words);
        // Word by word: keys are a few words, shorter than a call to memcmp.
        let same = |&id: &u32| {
            let stored = &words[id as usize * width..(id as usize + 1) * width];
            stored.iter().zip(key).all(|(x, y)| x == y)
        };
        if let Some(&id) = self.table.find(hash, same) {
            return id;
        }
        let id = self.len() as u32;
        self.words.extend_from_slice(key);
        let (build, words) = (&self.build, &self.words);
        let rehash = |&id: &u32| {
            hash_words(
                build,
                &words[id as usize * width..(id as usize + 1) * width],
            )
        };
        self.table.insert_unique(hash, id, rehash);
        id
    }

    /// The keys one after another, numbered as interned (the table dropped).
    pub(crate) fn into_words(self) -> Vec<u64> {
        self.words
    }

    fn hash(&self, key: &[u64]) -> u64 {
        hash_words(&self.build, key)
    }

    /// The bytes stored.
    pub(crate) fn bytes(&self) -> usize {
        vec_bytes::<u64>(self.words.capacity()) + table_bytes::<u32, ()>(self.table.capacity())
    }

    /// The bytes of the new allocations when `more` keys are added.
    pub(crate) fn growth(&self, more: usize) -> usize {
        vec_growth::<u64>(self.words.len(), self.words.capacity(), more * self.width)
            + table_growth::<u32, ()>(self.table.len(), self.table.capacity(), more)
    }
}

fn hash_words(build: &Words, key: &[u64]) -> u64 {
    let mut h = build.build_hasher();
    key.iter().for_each(|&w| h.write_u64(w));
    h.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keys_in_the_order_met_and_finds_them_again() {
        let mut index = StateIndex::new(3);
        let keys: Vec<[u64; 3]> = (0..1000u64).map(|i| [i % 7, i / 7, i * i]).collect();
        for (n, k) in keys.iter().enumerate() {
            assert_eq!(index.intern(k), n as u32);
        }
        for (n, k) in keys.iter().enumerate().rev() {
            assert_eq!(index.intern(k), n as u32);
            assert_eq!(index.key(n as u32), k);
        }
        assert_eq!(index.len(), 1000);
        assert!(index.bytes() >= 1000 * 3 * 8 + 1000 * 4);
    }
}
