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

#[cfg(test)]
mod tests {
    use super::*;

    fn vars(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let pairs: Vec<(String, String)> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |name| pairs.iter().find(|(k, _)| k == name).map(|(_, v)| v.clone())
    }

    const ID: &str = "SLURM_ARRAY_TASK_ID";
    const COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
    const MIN: &str = "SLURM_ARRAY_TASK_MIN";
    const MAX: &str = "SLURM_ARRAY_TASK_MAX";

    #[test]
    fn parse_accepts_i_over_k_with_spaces_and_refuses_the_rest() {
        assert_eq!(Shard::parse("0/1").unwrap(), Shard::ALL);
        assert_eq!(Shard::parse(" 2 / 5 ").unwrap(), Shard { index: 2, count: 5 });
        assert_eq!(Shard::parse("7/8").unwrap(), Shard { index: 7, count: 8 });
        let syntax = |text: &str| {
            FlagellaError::invalid(
                "shard",
                format!("\"{text}\""),
                "I/K with 0 <= I < K (0-based), e.g. 3/8",
            )
        };
        for text in ["", "3", "3/", "/8", "a/8", "3/b", "-1/8", "1/2/3", "3.0/8", "3 8"] {
            assert_eq!(Shard::parse(text).unwrap_err(), syntax(text), "{text:?}");
        }
        // Well-formed but out of range: the range message, with the numbers as read.
        let range = |text: &str| FlagellaError::invalid("shard", text, "I/K with 0 <= I < K (0-based)");
        assert_eq!(Shard::parse("8/8").unwrap_err(), range("8/8"));
        assert_eq!(Shard::parse("0/0").unwrap_err(), range("0/0"));
        assert_eq!(Shard::parse(" 09 / 4").unwrap_err(), range("9/4"));
    }

    #[test]
    fn shards_partition_the_points_and_display_as_i_over_k() {
        let shards: Vec<Shard> = (0..3).map(|i| Shard::new(i, 3).unwrap()).collect();
        for index in 0..10 {
            let owners: Vec<usize> = shards
                .iter()
                .filter(|s| s.contains(index))
                .map(|s| s.index)
                .collect();
            assert_eq!(owners, vec![index % 3]);
        }
        assert!((0..10).all(|i| Shard::ALL.contains(i)));
        assert_eq!(Shard::default(), Shard::ALL);
        assert_eq!(shards[2].to_string(), "2/3");
        assert_eq!(Shard::parse(&shards[1].to_string()).unwrap(), shards[1]);
    }

    #[test]
    fn slurm_id_with_count() {
        assert_eq!(Shard::from_vars(&vars(&[])).unwrap(), None);
        // Empty or blank variables count as unset.
        assert_eq!(Shard::from_vars(&vars(&[(ID, " "), (COUNT, "4")])).unwrap(), None);
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "0"), (COUNT, "1")])).unwrap(),
            Some(Shard::ALL)
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, " 3 "), (COUNT, "4\n")])).unwrap(),
            Some(Shard { index: 3, count: 4 })
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "4"), (COUNT, "4")])).unwrap_err(),
            FlagellaError::invalid("shard", "4/4", "I/K with 0 <= I < K (0-based)")
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "2"), (COUNT, "")])).unwrap_err(),
            FlagellaError::invalid(
                ID,
                2,
                "set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MIN/MAX: give --shard I/K",
            )
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "x"), (COUNT, "4")])).unwrap_err(),
            FlagellaError::invalid(ID, "\"x\"", "a non-negative integer")
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "1"), (COUNT, "-4")])).unwrap_err(),
            FlagellaError::invalid(COUNT, "\"-4\"", "a non-negative integer")
        );
    }

    #[test]
    fn slurm_id_with_min_and_max() {
        // K = MAX - MIN + 1, I = ID - MIN; a consistent COUNT is accepted.
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "10"), (MIN, "10"), (MAX, "13")])).unwrap(),
            Some(Shard { index: 0, count: 4 })
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "13"), (MIN, "10"), (MAX, "13"), (COUNT, "4")])).unwrap(),
            Some(Shard { index: 3, count: 4 })
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "7"), (MIN, "7"), (MAX, "7")])).unwrap(),
            Some(Shard::ALL)
        );
        // A COUNT that disagrees: the array has gaps (e.g. --array=1,3,5).
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "3"), (MIN, "1"), (MAX, "5"), (COUNT, "3")])).unwrap_err(),
            FlagellaError::invalid(
                COUNT,
                3,
                "the array 1..=5 is not contiguous: give --shard I/K explicitly \
                 (shards need ids 0..K or MIN..=MAX without gaps)",
            )
        );
        let outside = |id: usize, min: usize, max: usize| {
            FlagellaError::invalid(
                ID,
                id,
                format!("must lie in SLURM_ARRAY_TASK_MIN..=MAX = {min}..={max}"),
            )
        };
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "9"), (MIN, "10"), (MAX, "13")])).unwrap_err(),
            outside(9, 10, 13)
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "14"), (MIN, "10"), (MAX, "13")])).unwrap_err(),
            outside(14, 10, 13)
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "5"), (MIN, "6"), (MAX, "4")])).unwrap_err(),
            outside(5, 6, 4)
        );
        // MIN or MAX alone is ignored: COUNT decides.
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "2"), (MIN, "1"), (COUNT, "3")])).unwrap(),
            Some(Shard { index: 2, count: 3 })
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "2"), (MAX, "9")])).unwrap_err(),
            FlagellaError::invalid(
                ID,
                2,
                "set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MIN/MAX: give --shard I/K",
            )
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "2"), (MIN, "0"), (MAX, "z")])).unwrap_err(),
            FlagellaError::invalid(MAX, "\"z\"", "a non-negative integer")
        );
    }
}
