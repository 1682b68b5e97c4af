//! The checkpoint file: everything a simulation needs to continue bit for bit, in one
//! little-endian binary file with a format version and a checksum (docs/EMBEDDING.md,
//! "Checkpoint and restart").
//!
//! Layout (offsets in bytes; every field 8-byte aligned):
//!
//! | offset | field |
//! |---|---|
//! | 0 | magic `HOULECKP` |
//! | 8 | format version (u32), dim (u32) |
//! | 16 | flags (u32; bit 0: the Verlet previous state follows; bit 1, from version 2: the wavemaker's state follows the scene; bit 2, from version 3: the clock's compensation follows the scene), A: the words of the analyses' samples (u32; version 1: 0) |
//! | 24 | particles n (u64), scene text length L (u64) |
//! | 40 | time, last dt (f64) |
//! | 56 | steps, evaluations, pair interactions, ghosts, wall reflections (u64; summed over ranks) |
//! | 96 | the scene as TOML (L bytes, zero-padded to a multiple of 8) |
//! | … | with flag 2: the clock's compensation (f64): the exact sum of the steps is time + it |
//! | … | with flag 1: the wavemaker's state: W (u64), then W f64 (Wavemaker::state: the host's paddle, or the absorbing paddle and its history) |
//! | … | ids (n u64, ascending), x (n·dim f64), u (n·dim), ρ (n); then, with flag 0, the previous step's x, u, ρ |
//! | … | the in-run analyses' samples (A f64: per analysis in scene order, its next sampling time, n, n times, n values per gauge) |
//! | end − 8 | checksum: FNV-1a over the 64-bit little-endian words of everything before it |
//!
//! Particles are stored in id order, so a checkpoint does not depend on the thread count
//! or on the number of ranks that wrote it.

use crate::error::{HouleError, Result};

const MAGIC: &[u8; 8] = b"HOULECKP";
/// The format this build writes (it reads versions 1 to 3; version 1 has no wavemaker,
/// versions 1 and 2 no clock compensation).
pub const FORMAT_VERSION: u32 = 3;
/// Most f64 words of a wavemaker's state.
pub const MAX_WAVEMAKER_WORDS: u64 = 1 << 24;
const HEADER: usize = 96;

/// The contents of a checkpoint, independent of the dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    pub dim: usize,
    /// The scene, as TOML.
    pub scene: String,
    pub time: f64,
    /// The clock's compensation: the exact sum of the steps is time + clock_low (0 in
    /// files of versions 1 and 2).
    pub clock_low: f64,
    pub last_dt: f64,
    /// steps, evaluations, pair interactions, ghosts, wall reflections
    pub counters: [u64; 5],
    /// Global ids, ascending.
    pub ids: Vec<u64>,
    /// Positions, velocities (dim values per particle) and densities.
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub rho: Vec<f64>,
    /// The Verlet integrator's previous step (x, u, ρ), when it carries one.
    pub prev: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    /// The wavemaker's state (Wavemaker::state), when it has one.
    pub wavemaker: Option<Vec<f64>>,
    /// The in-run analyses' samples (Recorder::to_words, one after the other).
    pub analyses: Vec<f64>,
}

/// FNV-1a over 64-bit words (the length is a multiple of 8).
fn checksum(bytes: &[u8]) -> u64 {
    bytes
        .chunks_exact(8)
        .fold(0xcbf2_9ce4_8422_2325u64, |h, w| {
            (h ^ u64::from_le_bytes(w.try_into().expect("8 bytes")))
                .wrapping_mul(0x0000_0100_0000_01b3)
        })
}

fn padded(len: usize) -> usize {
    len.div_ceil(8) * 8
}

/// Words of f64 and u64 after the scene: the clock's compensation, the wavemaker, ids, x,
/// v, rho, the previous state and the analyses' samples.
fn body_words(
    n: u64,
    dim: u64,
    (prev, clock): (bool, bool),
    wavemaker: Option<u64>,
    analyses: u64,
) -> Option<u64> {
    let state = n.checked_mul(2 * dim + 1)?;
    let prev_words = if prev { state } else { 0 };
    let wm = wavemaker.map_or(0, |w| 1 + w);
    n.checked_add(state)?
        .checked_add(clock as u64)?
        .checked_add(prev_words)?
        .checked_add(wm)?
        .checked_add(analyses)
}

impl Checkpoint {
    fn corrupt(path: &str, why: String) -> HouleError {
        HouleError::Io(format!("checkpoint {path}: {why}"))
    }

    /// The file's bytes.
    pub fn encode(&self) -> Vec<u8> {
        let n = self.ids.len();
        let clock = self.clock_low.to_bits() != 0;
        let words = body_words(
            n as u64,
            self.dim as u64,
            (self.prev.is_some(), clock),
            self.wavemaker.as_ref().map(|w| w.len() as u64),
            self.analyses.len() as u64,
        )
        .expect("sizes");
        let mut b = Vec::with_capacity(HEADER + padded(self.scene.len()) + 8 * words as usize + 8);
        b.extend_from_slice(MAGIC);
        b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        b.extend_from_slice(&(self.dim as u32).to_le_bytes());
        let flags = self.prev.is_some() as u32
            | (self.wavemaker.is_some() as u32) << 1
            | (clock as u32) << 2;
        b.extend_from_slice(&flags.to_le_bytes());
        let a = u32::try_from(self.analyses.len()).expect("analyses' samples fit in u32 words");
        b.extend_from_slice(&a.to_le_bytes());
        for w in [n as u64, self.scene.len() as u64] {
            b.extend_from_slice(&w.to_le_bytes());
        }
        for f in [self.time, self.last_dt] {
            b.extend_from_slice(&f.to_le_bytes());
        }
        for c in self.counters {
            b.extend_from_slice(&c.to_le_bytes());
        }
        b.extend_from_slice(self.scene.as_bytes());
        b.resize(HEADER + padded(self.scene.len()), 0);
        if clock {
            b.extend_from_slice(&self.clock_low.to_le_bytes());
        }
        if let Some(w) = &self.wavemaker {
            b.extend_from_slice(&(w.len() as u64).to_le_bytes());
            for f in w {
                b.extend_from_slice(&f.to_le_bytes());
            }
        }
        for id in &self.ids {
            b.extend_from_slice(&id.to_le_bytes());
        }
        let mut floats = |v: &[f64]| {
            for f in v {
                b.extend_from_slice(&f.to_le_bytes());
            }
        };
        floats(&self.x);
        floats(&self.v);
        floats(&self.rho);
        if let Some((x, v, rho)) = &self.prev {
            floats(x);
            floats(v);
            floats(rho);
        }
        floats(&self.analyses);
        let sum = checksum(&b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    /// Decodes and checks the bytes of a checkpoint file; `path` names it in errors. Every
    /// damage is an error: the magic, a newer format, the dimension, the length (a
    /// truncated file), the checksum, ids out of order.
    pub fn decode(bytes: &[u8], path: &str) -> Result<Checkpoint> {
        let bad = |why: String| Err(Self::corrupt(path, why));
        if bytes.len() < HEADER + 8 || &bytes[..8] != MAGIC {
            return bad(format!(
                "not a houle checkpoint ({} bytes, no HOULECKP header)",
                bytes.len()
            ));
        }
        let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().expect("4"));
        let u64_at = |o: usize| u64::from_le_bytes(bytes[o..o + 8].try_into().expect("8"));
        let version = u32_at(8);
        if !(1..=FORMAT_VERSION).contains(&version) {
            return bad(format!(
                "format version {version}; this houle ({}) reads versions 1 to {FORMAT_VERSION}{}",
                env!("CARGO_PKG_VERSION"),
                if version > FORMAT_VERSION {
                    " (the file comes from a newer houle)"
                } else {
                    ""
                }
            ));
        }
        let dim = u32_at(12);
        if dim != 2 && dim != 3 {
            return bad(format!("dim = {dim} in the header: must be 2 or 3"));
        }
        let flags = u32_at(16);
        let known = [1, 3, 7][version as usize - 1];
        let analysis_words = u32_at(20) as u64;
        if flags & !known != 0 || (version == 1 && analysis_words != 0) {
            return bad(format!("unknown flags {flags:#x} in the header"));
        }
        let prev = flags & 1 == 1;
        let has_wavemaker = flags & 2 == 2;
        let clock = flags & 4 == 4;
        let (n, scene_len) = (u64_at(24), u64_at(32));
        let scene_end =
            (HEADER as u64).saturating_add(padded(scene_len.min(u64::MAX / 2) as usize) as u64);
        let wavemaker_words = if has_wavemaker {
            let at = (scene_end as usize).saturating_add(8 * clock as usize);
            if bytes.len() < at + 8 {
                return bad(format!(
                    "{} bytes: truncated before the wavemaker's state",
                    bytes.len()
                ));
            }
            let w = u64_at(at);
            if w > MAX_WAVEMAKER_WORDS {
                return bad(format!("a wavemaker state of {w} words (damaged)"));
            }
            Some(w)
        } else {
            None
        };
        let expected = body_words(
            n,
            dim as u64,
            (prev, clock),
            wavemaker_words,
            analysis_words,
        )
        .and_then(|w| w.checked_mul(8))
        .and_then(|w| w.checked_add(padded(scene_len.min(u64::MAX / 2) as usize) as u64))
        .and_then(|w| w.checked_add(HEADER as u64 + 8));
        if expected != Some(bytes.len() as u64) {
            return bad(format!(
                "{} bytes, but its header ({n} particles, a scene of {scene_len} bytes) needs {} \
                 (truncated or damaged)",
                bytes.len(),
                expected.map_or("more than 2^64".to_string(), |e| e.to_string())
            ));
        }
        let end = bytes.len() - 8;
        let stored = u64_at(end);
        let computed = checksum(&bytes[..end]);
        if stored != computed {
            return bad(format!(
                "checksum {computed:#018x} does not match the stored {stored:#018x} (damaged)"
            ));
        }
        let scene = std::str::from_utf8(&bytes[HEADER..HEADER + scene_len as usize])
            .map_err(|e| Self::corrupt(path, format!("the scene is not UTF-8: {e}")))?
            .to_string();
        let (n, d) = (n as usize, dim as usize);
        let mut at = HEADER + padded(scene_len as usize);
        let mut take = |count: usize| {
            let words: Vec<u64> = bytes[at..at + 8 * count]
                .chunks_exact(8)
                .map(|w| u64::from_le_bytes(w.try_into().expect("8")))
                .collect();
            at += 8 * count;
            words
        };
        let clock_low = if clock {
            f64::from_bits(take(1)[0])
        } else {
            0.0
        };
        let wavemaker = wavemaker_words.map(|w| {
            take(1);
            take(w as usize).into_iter().map(f64::from_bits).collect()
        });
        let ids = take(n);
        let mut floats =
            |count: usize| -> Vec<f64> { take(count).into_iter().map(f64::from_bits).collect() };
        let (x, v, rho) = (floats(n * d), floats(n * d), floats(n));
        let prev = prev.then(|| (floats(n * d), floats(n * d), floats(n)));
        let analyses = floats(analysis_words as usize);
        if ids.windows(2).any(|w| w[0] >= w[1]) {
            return bad("particle ids are not in ascending order".into());
        }
        Ok(Checkpoint {
            dim: d,
            scene,
            time: f64::from_le_bytes(bytes[40..48].try_into().expect("8")),
            clock_low,
            last_dt: f64::from_le_bytes(bytes[48..56].try_into().expect("8")),
            counters: std::array::from_fn(|k| u64_at(56 + 8 * k)),
            ids,
            x,
            v,
            rho,
            prev,
            wavemaker,
            analyses,
        })
    }

    /// Reads and decodes a checkpoint file.
    pub fn read(path: &std::path::Path) -> Result<Checkpoint> {
        let name = path.display().to_string();
        let io = |e: std::io::Error| HouleError::Io(format!("cannot read checkpoint {name}: {e}"));
        let size = std::fs::metadata(path).map_err(io)?.len();
        let (limit, from) = crate::limits::memory_limit()?;
        if size > limit {
            return Err(Self::corrupt(
                &name,
                format!("{size} bytes: more than the memory limit {limit} ({from})"),
            ));
        }
        let bytes = std::fs::read(path).map_err(io)?;
        Self::decode(&bytes, &name)
    }

    /// Writes the checkpoint atomically: into a temporary file next to `path`, flushed to
    /// disk, then renamed over `path`, so that a process killed while writing leaves the
    /// previous checkpoint whole. On failure `path` is untouched and the temporary removed.
    pub fn write(&self, path: &std::path::Path) -> Result<()> {
        let bytes = self.encode();
        let name = path.display().to_string();
        let io = |what: &str, e: std::io::Error| {
            HouleError::Io(format!("cannot write checkpoint {name}: {what}: {e}"))
        };
        let mut tmp_name = path.file_name().unwrap_or_default().to_os_string();
        tmp_name.push(format!(".tmp-{}", std::process::id()));
        let tmp = path.with_file_name(tmp_name);
        let result = (|| {
            use std::io::Write;
            let mut f = std::fs::File::create(&tmp).map_err(|e| io("create", e))?;
            let half = bytes.len() / 2;
            f.write_all(&bytes[..half]).map_err(|e| io("write", e))?;
            test_pause(&f);
            f.write_all(&bytes[half..]).map_err(|e| io("write", e))?;
            f.sync_all().map_err(|e| io("sync", e))?;
            std::fs::rename(&tmp, path).map_err(|e| io("rename", e))
        })();
        if result.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        result
    }
}

/// Test hook: with HOULE_TEST_CHECKPOINT_PAUSE_MS set, a write stops that long half-way
/// through its temporary file (flushed), so that a test can kill the process mid-write.
fn test_pause(f: &std::fs::File) {
    if let Some(ms) = std::env::var("HOULE_TEST_CHECKPOINT_PAUSE_MS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        let _ = f.sync_all();
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(prev: bool) -> Checkpoint {
        let n = 3;
        let f = |k: usize| (0..k).map(|i| i as f64 * 0.25 - 1.0).collect::<Vec<_>>();
        Checkpoint {
            dim: 2,
            scene: "dim = 2\n# é\n".into(),
            time: 0.125,
            clock_low: if prev { 1.5e-18 } else { 0.0 },
            last_dt: 1e-4,
            counters: [7, 14, 1000, 3, 1],
            ids: vec![0, 64, 128],
            x: f(2 * n),
            v: f(2 * n),
            rho: f(n),
            prev: prev.then(|| (f(2 * n), f(2 * n), f(n))),
            wavemaker: prev.then(|| vec![0.1, 0.2, 1.0, 0.3, 0.4, 0.5]),
            analyses: if prev {
                vec![1.0, 2.0, 3.0]
            } else {
                Vec::new()
            },
        }
    }

    #[test]
    fn round_trips() {
        for prev in [false, true] {
            let c = sample(prev);
            let b = c.encode();
            assert_eq!(b.len() % 8, 0);
            assert_eq!(Checkpoint::decode(&b, "t").unwrap(), c);
        }
    }

    #[test]
    fn every_damage_is_refused() {
        let b = sample(true).encode();
        // every truncation
        for len in 0..b.len() {
            let e = Checkpoint::decode(&b[..len], "t").unwrap_err().to_string();
            assert!(e.contains("checkpoint t"), "{e}");
        }
        // every single-bit flip, in the header, the body and the checksum
        for i in 0..b.len() {
            let mut c = b.clone();
            c[i] ^= 0x10;
            assert!(Checkpoint::decode(&c, "t").is_err(), "flip at byte {i}");
        }
    }

    #[test]
    fn a_newer_format_is_named() {
        let mut b = sample(false).encode();
        b[8] = 4;
        let e = Checkpoint::decode(&b, "t").unwrap_err().to_string();
        assert!(e.contains("version 4") && e.contains("newer"), "{e}");
    }

    #[test]
    fn version_1_files_are_read() {
        // a version-1 file: no wavemaker, no analyses (flags and A zero), the same layout
        let c = sample(false);
        let mut b = c.encode();
        b[8] = 1;
        let end = b.len() - 8;
        let sum = checksum(&b[..end]);
        b[end..].copy_from_slice(&sum.to_le_bytes());
        assert_eq!(Checkpoint::decode(&b, "t").unwrap(), c);
    }
}
