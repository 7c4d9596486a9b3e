//! The digests a manifest vouches for its files with: BLAKE3 for every file a run writes now,
//! SHA-256 still read and verified in manifests written before (their records say `sha256`).
//!
//! A record names its algorithm by its key (`"blake3": "<hex>"` or `"sha256": "<hex>"`), so a
//! reader checks a file with the algorithm its manifest used, and a folder of any age verifies.

use serde::{Deserialize, Serialize};
use sha2::Digest as _;

/// A file's digest, lower-case hex, with its algorithm.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum FileDigest {
    /// BLAKE3 (256-bit output): what runs write.
    #[serde(rename = "blake3")]
    Blake3(String),
    /// SHA-256: what manifests written before BLAKE3 hold.
    #[serde(rename = "sha256")]
    Sha256(String),
}

impl FileDigest {
    /// The BLAKE3 digest of `bytes`, as a run records a file.
    pub fn of(bytes: &[u8]) -> FileDigest {
        let mut hasher = FileHasher::new();
        hasher.update(bytes);
        hasher.finalize()
    }

    /// A hasher of this digest's algorithm, to check a file against it.
    pub fn hasher(&self) -> FileHasher {
        match self {
            FileDigest::Blake3(_) => FileHasher::new(),
            FileDigest::Sha256(_) => FileHasher::Sha256(sha2::Sha256::new()),
        }
    }

    /// The digest of `bytes` by this digest's algorithm.
    pub fn of_like(&self, bytes: &[u8]) -> FileDigest {
        let mut hasher = self.hasher();
        hasher.update(bytes);
        hasher.finalize()
    }

    /// The algorithm's name, for messages.
    pub fn algorithm(&self) -> &'static str {
        match self {
            FileDigest::Blake3(_) => "BLAKE3",
            FileDigest::Sha256(_) => "SHA-256",
        }
    }

    /// The digest in lower-case hex.
    pub fn hex(&self) -> &str {
        match self {
            FileDigest::Blake3(hex) | FileDigest::Sha256(hex) => hex,
        }
    }
}

/// A streaming hasher of a [`FileDigest`]'s algorithm (BLAKE3 unless checking an older record).
#[derive(Debug, Clone)]
pub enum FileHasher {
    /// BLAKE3.
    Blake3(Box<blake3::Hasher>),
    /// SHA-256.
    Sha256(sha2::Sha256),
}

impl Default for FileHasher {
    fn default() -> Self {
        FileHasher::new()
    }
}

impl FileHasher {
    /// A BLAKE3 hasher, the algorithm runs record files with.
    pub fn new() -> FileHasher {
        FileHasher::Blake3(Box::default())
    }

    /// Hashes `bytes` next.
    pub fn update(&mut self, bytes: &[u8]) {
        match self {
            FileHasher::Blake3(h) => {
                h.update(bytes);
            }
            FileHasher::Sha256(h) => h.update(bytes),
        }
    }

    /// The digest of everything hashed.
    pub fn finalize(self) -> FileDigest {
        match self {
            FileHasher::Blake3(h) => FileDigest::Blake3(h.finalize().to_hex().to_string()),
            FileHasher::Sha256(h) => {
                FileDigest::Sha256(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The published test vectors of "abc": BLAKE3's from its reference implementation's
    // test_vectors (input "abc"), SHA-256's from FIPS 180-2, Appendix B.1.
    const BLAKE3_ABC: &str = "6437b3ac38465133ffb63b75273a8db548c558465d79db03fd359c6cd5bd9d85";
    const SHA256_ABC: &str = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";

    #[test]
    fn both_algorithms_give_their_published_digests() {
        assert_eq!(
            FileDigest::of(b"abc"),
            FileDigest::Blake3(BLAKE3_ABC.into())
        );
        let old = FileDigest::Sha256(String::new());
        assert_eq!(old.of_like(b"abc"), FileDigest::Sha256(SHA256_ABC.into()));
    }

    #[test]
    fn streaming_equals_one_call_whatever_the_pieces() {
        // Pieces below, at and above BLAKE3's 1 KiB chunk and 64-byte block.
        let bytes: Vec<u8> = (0..50_000u32)
            .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
            .collect();
        for like in [
            FileDigest::Blake3(String::new()),
            FileDigest::Sha256(String::new()),
        ] {
            let whole = like.of_like(&bytes);
            for piece in [1, 63, 64, 1024, 1025, 7000] {
                let mut hasher = like.hasher();
                for part in bytes.chunks(piece) {
                    hasher.update(part);
                }
                assert_eq!(
                    hasher.finalize(),
                    whole,
                    "{} in pieces of {piece}",
                    like.algorithm()
                );
            }
        }
    }

    #[test]
    fn a_record_names_its_algorithm_by_its_key() {
        let new = serde_json::to_value(FileDigest::Blake3("ab".into())).unwrap();
        assert_eq!(new, serde_json::json!({"blake3": "ab"}));
        let old: FileDigest = serde_json::from_value(serde_json::json!({"sha256": "cd"})).unwrap();
        assert_eq!(old, FileDigest::Sha256("cd".into()));
        assert_eq!((old.algorithm(), old.hex()), ("SHA-256", "cd"));
    }
}
