//! Seeded random streams: a scene seed -> one named ChaCha stream per purpose.
//!
//! Every random draw of the crate comes from here. A stream is
//! `ChaCha20Rng::from_seed(seed_bytes(seed))` with `set_stream(purpose id)`,
//! so streams of one seed are independent and adding a new purpose never
//! shifts the draws of an existing one. Nothing depends on thread count,
//! wall clock or hash-map order.
//!
//! A stream's full state is `(seed, stream id, word position)`: see
//! [`StreamState`], which serialises with serde for checkpoints.

use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use serde::{Deserialize, Serialize};

/// What a stream is for. Closed set; the id of each purpose is fixed
/// forever (changing one changes every seeded result).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Purpose {
    /// Initial disk positions (random sequential addition).
    InitialPositions,
    /// Initial Maxwellian velocities.
    InitialVelocities,
    /// Re-emission at thermal wall number `i` (0 = inner, 1 = outer).
    ThermalWall(u8),
    /// Seeds derived for sub-runs of a scene (e.g. replica `i`).
    Replica(u32),
    /// Anything else a scene needs, by a fixed small id.
    Other(u16),
}

impl Purpose {
    /// The ChaCha stream id of this purpose.
    pub fn stream_id(self) -> u64 {
        match self {
            Purpose::InitialPositions => 1,
            Purpose::InitialVelocities => 2,
            Purpose::ThermalWall(i) => 0x100 + i as u64,
            Purpose::Replica(i) => 0x1_0000_0000 + i as u64,
            Purpose::Other(i) => 0x1000 + i as u64,
        }
    }
}

/// The 32-byte ChaCha key of a 64-bit scene seed (little-endian, zero padded).
pub fn seed_bytes(seed: u64) -> [u8; 32] {
    let mut b = [0u8; 32];
    b[..8].copy_from_slice(&seed.to_le_bytes());
    b
}

/// The stream for `purpose` under `seed`.
pub fn stream(seed: u64, purpose: Purpose) -> ChaCha20Rng {
    let mut rng = ChaCha20Rng::from_seed(seed_bytes(seed));
    rng.set_stream(purpose.stream_id());
    rng
}

/// A derived 64-bit seed for replica `i` of a scene seeded with `seed`
/// (the first word of the `Replica(i)` stream).
pub fn replica_seed(seed: u64, i: u32) -> u64 {
    use rand::Rng;
    stream(seed, Purpose::Replica(i)).next_u64()
}

/// Serialisable state of a ChaCha stream, for checkpoint and restart.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StreamState {
    /// The 32-byte key.
    pub seed: [u8; 32],
    /// The stream id.
    pub stream: u64,
    /// Position in the stream, in 32-bit words.
    pub word_pos: u128,
}

impl StreamState {
    /// Capture the state of `rng`.
    pub fn capture(rng: &ChaCha20Rng) -> Self {
        Self {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            word_pos: rng.get_word_pos(),
        }
    }

    /// Rebuild a generator that continues exactly where the captured one was.
    pub fn restore(&self) -> ChaCha20Rng {
        let mut rng = ChaCha20Rng::from_seed(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos(self.word_pos);
        rng
    }
}

/// Uniform draw in the open-closed interval (0, 1]: `1 - U[0,1)`, safe for `ln`.
pub fn uniform_open0(rng: &mut ChaCha20Rng) -> f64 {
    use rand::RngExt;
    1.0 - rng.random::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_are_distinct_and_reproducible() {
        let a: Vec<u64> = (0..4)
            .map({
                let mut r = stream(7, Purpose::InitialPositions);
                move |_| r.next_u64()
            })
            .collect();
        let b: Vec<u64> = (0..4)
            .map({
                let mut r = stream(7, Purpose::InitialPositions);
                move |_| r.next_u64()
            })
            .collect();
        let c: Vec<u64> = (0..4)
            .map({
                let mut r = stream(7, Purpose::InitialVelocities);
                move |_| r.next_u64()
            })
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn state_round_trip_continues_the_stream() {
        let mut r = stream(42, Purpose::ThermalWall(0));
        for _ in 0..37 {
            r.next_u32();
        }
        let s = StreamState::capture(&r);
        let mut q = s.restore();
        for _ in 0..100 {
            assert_eq!(r.next_u64(), q.next_u64());
        }
    }
}
