//! Checkpoints of a run (`--checkpoint-every`, `nwt resume`): the full solver
//! state in a compact little-endian binary file, written atomically, and the
//! run's description (`run.json`: the case and the options) beside it.
//!
//! Format of `checkpoint.bin`: the magic `NWTCKPT1`, a u32 format version, the
//! solver's name (u64 length + UTF-8), then the solver's fields in the order its
//! writer puts them (u64, f64 as IEEE-754 bits, and vectors as a u64 length
//! followed by the elements), and at the end the u64 byte length of everything
//! before it, so that a truncated file is refused rather than misread.

use std::path::Path;

use crate::math::{Real, Vec2};

/// The checkpoint's file name in a run's directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";
/// The run description's file name in a run's directory.
pub const RUN_FILE: &str = "run.json";

const MAGIC: &[u8; 8] = b"NWTCKPT1";
/// Format version; 2: the BEM also keeps its breaker's steps, first mark, work and
/// last step's marks; 3: the SPH and the BEM keep the length of their last step (a
/// step shortened to land on an output time enters the next work trapezoid).
const VERSION: u32 = 3;

/// A checkpoint that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a checkpoint of this program, or is damaged.
    #[error("{path}: not a valid checkpoint: {reason}")]
    Invalid {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
}

/// Builds the bytes of a checkpoint.
#[derive(Debug, Default)]
pub struct Encoder {
    buf: Vec<u8>,
}

impl Encoder {
    /// A checkpoint of `solver` ("sph", "bem").
    pub fn new(solver: &str) -> Self {
        let mut e = Self { buf: Vec::new() };
        e.buf.extend_from_slice(MAGIC);
        e.buf.extend_from_slice(&VERSION.to_le_bytes());
        e.str(solver);
        e
    }
    /// An unsigned integer.
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// A float, bit for bit.
    pub fn f64(&mut self, v: Real) {
        self.u64(v.to_bits());
    }
    /// An optional float (a flag, then the value).
    pub fn opt_f64(&mut self, v: Option<Real>) {
        self.u64(u64::from(v.is_some()));
        self.f64(v.unwrap_or(0.0));
    }
    /// A string.
    pub fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.buf.extend_from_slice(s.as_bytes());
    }
    /// A vector of floats.
    pub fn f64s(&mut self, v: &[Real]) {
        self.u64(v.len() as u64);
        for &x in v {
            self.f64(x);
        }
    }
    /// A vector of 2D vectors.
    pub fn vec2s(&mut self, v: &[Vec2]) {
        self.u64(v.len() as u64);
        for p in v {
            self.f64(p.x);
            self.f64(p.y);
        }
    }
    /// A vector of u32.
    pub fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        for &x in v {
            self.buf.extend_from_slice(&x.to_le_bytes());
        }
    }
    /// The finished bytes (with the trailing length).
    pub fn finish(mut self) -> Vec<u8> {
        let n = self.buf.len() as u64;
        self.u64(n);
        self.buf
    }
    /// Writes the finished checkpoint to `path` atomically.
    pub fn write(self, path: &Path) -> Result<(), CheckpointError> {
        let bytes = self.finish();
        crate::output::write_atomic(path, &bytes).map_err(|source| CheckpointError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}

/// Reads the fields of a checkpoint back, in the order they were written.
#[derive(Debug)]
pub struct Decoder {
    buf: Vec<u8>,
    pos: usize,
    end: usize,
    path: String,
    /// The solver that wrote it.
    pub solver: String,
}

impl Decoder {
    /// Reads and checks a checkpoint file (magic, version, total length).
    pub fn open(path: &Path) -> Result<Self, CheckpointError> {
        let p = path.display().to_string();
        let buf = std::fs::read(path).map_err(|source| CheckpointError::Io {
            path: p.clone(),
            source,
        })?;
        Self::from_bytes(buf, p)
    }

    /// Checks the bytes of a checkpoint (`path` names it in errors).
    pub fn from_bytes(buf: Vec<u8>, path: String) -> Result<Self, CheckpointError> {
        let bad = |reason: String| CheckpointError::Invalid {
            path: path.clone(),
            reason,
        };
        if buf.len() < 20 || &buf[..8] != MAGIC {
            return Err(bad(format!(
                "{} bytes, without the magic {:?}",
                buf.len(),
                String::from_utf8_lossy(MAGIC)
            )));
        }
        let n = buf.len();
        let mut tail = [0u8; 8];
        tail.copy_from_slice(&buf[n - 8..]);
        let declared = u64::from_le_bytes(tail);
        if declared != (n - 8) as u64 {
            return Err(bad(format!(
                "length {} does not match the declared {declared} (truncated?)",
                n - 8
            )));
        }
        let mut ver = [0u8; 4];
        ver.copy_from_slice(&buf[8..12]);
        let version = u32::from_le_bytes(ver);
        if version != VERSION {
            return Err(bad(format!(
                "format version {version}, this program reads {VERSION}"
            )));
        }
        let mut d = Self {
            buf,
            pos: 12,
            end: n - 8,
            path,
            solver: String::new(),
        };
        d.solver = d.str()?;
        Ok(d)
    }

    fn take(&mut self, k: usize) -> Result<&[u8], CheckpointError> {
        if self.pos + k > self.end {
            return Err(CheckpointError::Invalid {
                path: self.path.clone(),
                reason: format!("ends at byte {} while {k} more were expected", self.pos),
            });
        }
        let s = &self.buf[self.pos..self.pos + k];
        self.pos += k;
        Ok(s)
    }
    /// An unsigned integer.
    pub fn u64(&mut self) -> Result<u64, CheckpointError> {
        let mut b = [0u8; 8];
        b.copy_from_slice(self.take(8)?);
        Ok(u64::from_le_bytes(b))
    }
    /// A float.
    pub fn f64(&mut self) -> Result<Real, CheckpointError> {
        Ok(Real::from_bits(self.u64()?))
    }
    /// An optional float.
    pub fn opt_f64(&mut self) -> Result<Option<Real>, CheckpointError> {
        let some = self.u64()? != 0;
        let v = self.f64()?;
        Ok(some.then_some(v))
    }
    fn len(&mut self, elem: usize) -> Result<usize, CheckpointError> {
        let n = self.u64()? as usize;
        if n.saturating_mul(elem) > self.end - self.pos {
            return Err(CheckpointError::Invalid {
                path: self.path.clone(),
                reason: format!("a vector of {n} elements does not fit in the file"),
            });
        }
        Ok(n)
    }
    /// A string.
    pub fn str(&mut self) -> Result<String, CheckpointError> {
        let n = self.len(1)?;
        let b = self.take(n)?.to_vec();
        String::from_utf8(b).map_err(|e| CheckpointError::Invalid {
            path: self.path.clone(),
            reason: format!("a string is not UTF-8: {e}"),
        })
    }
    /// A vector of floats.
    pub fn f64s(&mut self) -> Result<Vec<Real>, CheckpointError> {
        let n = self.len(8)?;
        (0..n).map(|_| self.f64()).collect()
    }
    /// A vector of 2D vectors.
    pub fn vec2s(&mut self) -> Result<Vec<Vec2>, CheckpointError> {
        let n = self.len(16)?;
        (0..n)
            .map(|_| Ok(Vec2::new(self.f64()?, self.f64()?)))
            .collect()
    }
    /// A vector of u32.
    pub fn u32s(&mut self) -> Result<Vec<u32>, CheckpointError> {
        let n = self.len(4)?;
        (0..n)
            .map(|_| {
                let mut b = [0u8; 4];
                b.copy_from_slice(self.take(4)?);
                Ok(u32::from_le_bytes(b))
            })
            .collect()
    }
    /// Fails unless every byte was read.
    pub fn done(&self) -> Result<(), CheckpointError> {
        if self.pos == self.end {
            Ok(())
        } else {
            Err(CheckpointError::Invalid {
                path: self.path.clone(),
                reason: format!("{} bytes left unread", self.end - self.pos),
            })
        }
    }
    /// Reads a solver's clock (time, steps, time step) and checks that the time
    /// step is the one the case gives now: returns (t, steps).
    pub fn clock(&mut self, dt_now: Real) -> Result<(Real, u64), CheckpointError> {
        let t = self.f64()?;
        let steps = self.u64()?;
        let dt = self.f64()?;
        if dt.to_bits() != dt_now.to_bits() {
            return Err(self.invalid(format!("time step {dt} s, but the case gives {dt_now} s")));
        }
        Ok((t, steps))
    }

    /// An error about this file.
    pub fn invalid(&self, reason: impl Into<String>) -> CheckpointError {
        CheckpointError::Invalid {
            path: self.path.clone(),
            reason: reason.into(),
        }
    }
}

/// The byte lengths of the time series at the checkpoint, and the series'
/// truncation back to them on resume (rows written after the checkpoint are
/// written again by the resumed run, identically).
pub fn truncate_series(path: &Path, len: u64) -> Result<(), CheckpointError> {
    let io = |source| CheckpointError::Io {
        path: path.display().to_string(),
        source,
    };
    let f = std::fs::OpenOptions::new()
        .write(true)
        .open(path)
        .map_err(io)?;
    let now = f.metadata().map_err(io)?.len();
    if now < len {
        return Err(CheckpointError::Invalid {
            path: path.display().to_string(),
            reason: format!("{now} bytes, shorter than the {len} the checkpoint recorded"),
        });
    }
    f.set_len(len).map_err(io)?;
    f.sync_all().map_err(io)
}

/// The size of a file (0 if absent).
pub fn file_len(path: &Path) -> u64 {
    std::fs::metadata(path).map_or(0, |m| m.len())
}

/// What `nwt resume` needs to continue a run: the case as run (every override
/// applied, as TOML) and the options, stored in `DIR/run.json` when the run starts.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunDescription {
    /// "sph" or "bem".
    pub solver: String,
    /// The case, every override applied, as TOML.
    pub case_toml: String,
    /// Threads of the original run.
    pub threads: usize,
    /// Interval of the ParaView snapshots (s), if any.
    pub vtk_every: Option<Real>,
    /// The SPH's ghosts in the ParaView snapshots too.
    #[serde(default)]
    pub vtk_ghosts: bool,
    /// Interval of the checkpoints (s).
    pub checkpoint_every: Option<Real>,
}

impl RunDescription {
    /// Writes `dir/run.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<(), CheckpointError> {
        let path = dir.join(RUN_FILE);
        let text = serde_json::to_string_pretty(self).map_err(|e| CheckpointError::Invalid {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        crate::output::write_atomic(&path, format!("{text}\n").as_bytes()).map_err(|source| {
            CheckpointError::Io {
                path: path.display().to_string(),
                source,
            }
        })
    }
    /// Reads `dir/run.json`.
    pub fn read(dir: &Path) -> Result<Self, CheckpointError> {
        let path = dir.join(RUN_FILE);
        let text = std::fs::read_to_string(&path).map_err(|source| CheckpointError::Io {
            path: path.display().to_string(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|e| CheckpointError::Invalid {
            path: path.display().to_string(),
            reason: e.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_truncation_refused() {
        let mut e = Encoder::new("sph");
        e.u64(7);
        e.f64(-0.1);
        e.opt_f64(None);
        e.opt_f64(Some(3.5));
        e.f64s(&[1.0, Real::NAN]);
        e.vec2s(&[Vec2::new(1.0, 2.0)]);
        e.u32s(&[4, 5]);
        e.str("x");
        let bytes = e.finish();
        let mut d = Decoder::from_bytes(bytes.clone(), "t".into()).expect("valid");
        assert_eq!(d.solver, "sph");
        assert_eq!(d.u64().expect("u64"), 7);
        assert_eq!(d.f64().expect("f64").to_bits(), (-0.1f64).to_bits());
        assert_eq!(d.opt_f64().expect("opt"), None);
        assert_eq!(d.opt_f64().expect("opt"), Some(3.5));
        let v = d.f64s().expect("f64s");
        assert_eq!(v[0], 1.0);
        assert!(v[1].is_nan());
        assert_eq!(d.vec2s().expect("vec2s"), vec![Vec2::new(1.0, 2.0)]);
        assert_eq!(d.u32s().expect("u32s"), vec![4, 5]);
        assert_eq!(d.str().expect("str"), "x");
        d.done().expect("all read");
        // Every truncation is refused, none panics.
        for k in 0..bytes.len() {
            assert!(Decoder::from_bytes(bytes[..k].to_vec(), "t".into()).is_err());
        }
    }
}
