//! Which points one process runs: a [`Shard`] (`I/K`: the points with `index % K == I`),
//! given explicitly or read from the SLURM job-array variables, and the worker threads from
//! `SLURM_CPUS_PER_TASK` ([`threads_from_env`]).

use crate::{FlagellaError, Result};

/// A subset of the points: those with `index % count == index_of_shard`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0..count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Shard::ALL
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// Every point.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// A checked shard.
    pub fn new(index: usize, count: usize) -> Result<Self> {
        if count == 0 || index >= count {
            return Err(FlagellaError::invalid(
                "shard",
                format!("{index}/{count}"),
                "I/K with 0 <= I < K (0-based)",
            ));
        }
        Ok(Shard { index, count })
    }

    /// Parses `I/K`.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = || {
            FlagellaError::invalid(
                "shard",
                format!("\"{text}\""),
                "I/K with 0 <= I < K (0-based), e.g. 3/8",
            )
        };
        let (i, k) = text.trim().split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse::<usize>().map_err(|_| bad())?;
        let k = k.trim().parse::<usize>().map_err(|_| bad())?;
        Shard::new(i, k)
    }

    /// From SLURM array variables read by `get`: `SLURM_ARRAY_TASK_ID` with
    /// `SLURM_ARRAY_TASK_COUNT`, or with `SLURM_ARRAY_TASK_MIN`/`_MAX` (K = MAX - MIN + 1,
    /// I = ID - MIN). `None` outside a job array.
    pub fn from_vars(get: &dyn Fn(&str) -> Option<String>) -> Result<Option<Self>> {
        let num =
            |name: &str| -> Result<Option<usize>> {
                match get(name) {
                    None => Ok(None),
                    Some(s) if s.trim().is_empty() => Ok(None),
                    Some(s) => s.trim().parse::<usize>().map(Some).map_err(|_| {
                        FlagellaError::invalid(name, format!("\"{s}\""), "a non-negative integer")
                    }),
                }
            };
        let Some(id) = num("SLURM_ARRAY_TASK_ID")? else {
            return Ok(None);
        };
        let min = num("SLURM_ARRAY_TASK_MIN")?;
        let max = num("SLURM_ARRAY_TASK_MAX")?;
        if let (Some(min), Some(max)) = (min, max) {
            if max < min || id < min || id > max {
                return Err(FlagellaError::invalid(
                    "SLURM_ARRAY_TASK_ID",
                    id,
                    format!("must lie in SLURM_ARRAY_TASK_MIN..=MAX = {min}..={max}"),
                ));
            }
            let count = max - min + 1;
            if let Some(c) = num("SLURM_ARRAY_TASK_COUNT")? {
                if c != count {
                    return Err(FlagellaError::invalid(
                        "SLURM_ARRAY_TASK_COUNT",
                        c,
                        format!(
                            "the array {min}..={max} is not contiguous: give --shard I/K explicitly \
                             (shards need ids 0..K or MIN..=MAX without gaps)"
                        ),
                    ));
                }
            }
            return Shard::new(id - min, count).map(Some);
        }
        match num("SLURM_ARRAY_TASK_COUNT")? {
            Some(count) => Shard::new(id, count).map(Some),
            None => Err(FlagellaError::invalid(
                "SLURM_ARRAY_TASK_ID",
                id,
                "set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MIN/MAX: give --shard I/K",
            )),
        }
    }

    /// [`from_vars`](Self::from_vars) on the process environment.
    pub fn from_env() -> Result<Option<Self>> {
        Shard::from_vars(&|name| std::env::var(name).ok())
    }

    /// Whether point `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.count == self.index
    }
}

/// Threads from `SLURM_CPUS_PER_TASK`, if set.
pub fn threads_from_env() -> Result<Option<usize>> {
    match std::env::var("SLURM_CPUS_PER_TASK") {
        Ok(s) if !s.trim().is_empty() => match s.trim().parse::<usize>() {
            Ok(n) if n > 0 => Ok(Some(n)),
            _ => Err(FlagellaError::invalid(
                "SLURM_CPUS_PER_TASK",
                format!("\"{s}\""),
                "a positive integer",
            )),
        },
        _ => Ok(None),
    }
}
