//! Bounds on what an input may make the program allocate or compute, checked before the
//! allocation or the loop: one [`Limits`] for every crate that reads inputs.
//!
//! It lives here, in the lowest crate, so that the map loaders (grid), the log readers
//! (vehicle-sim), the scenario loader (perform) and the planners take the same type and the
//! CLI sets it once from its `--max-*` flags. A file never raises its own limits: a map's
//! `max_cells` can only lower the bound in force. Each exceeded limit is a [`LimitError`]
//! naming the limit, the value asked for and the flag that raises it.
//!
//! ```
//! use grid::{Limit, Limits};
//! let limits = Limits { max_cells: 1000, ..Limits::default() };
//! assert!(limits.check(Limit::Cells, 1000).is_ok());
//! let e = limits.check(Limit::Cells, 1001).unwrap_err();
//! assert_eq!(e.to_string(), "1001 cells exceed the limit of 1000 (raise it with --max-cells)");
//! ```

use std::io::Read;
use std::path::Path;

/// The limits in force. Every field has a generous default (see each), and the defaults
/// keep any accepted input within about 2 GiB of memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Cells in one grid. By default 2^26 (67 million, 8192 x 8192).
    pub max_cells: u64,
    /// Bytes the memory-proportional structures of one input may take (a map's grids, a
    /// run's layers, a planner's index), estimated before they are allocated. By default
    /// 2 GiB.
    pub max_memory: u64,
    /// Nodes a sampling planner may place. By default 1,000,000.
    pub max_nodes: u64,
    /// Neighbours a roadmap node may connect to. By default 1,000.
    pub max_neighbors: u64,
    /// Iterations of a tree planner (RRT, RRT*, RRT-Connect): a time budget, each
    /// iteration drawing one sample and placing at most one node, so the default
    /// (30,000,000) keeps the nodes within the default memory limit. By default 30,000,000.
    pub max_iterations: u64,
    /// Values along one input of a fuzzy surface or sweep. By default 2,048.
    pub max_steps: u64,
    /// Samples in one log (rows of a CSV log, records of a MOOS alog). By default
    /// 10,000,000.
    pub max_samples: u64,
    /// Bytes of one input file (scenario, map, image, fuzzy system, log). By default
    /// 256 MiB.
    pub max_file_bytes: u64,
    /// Tasks (with subtasks and objectives) in one scenario. By default 10,000.
    pub max_tasks: u64,
    /// Obstacles in one map or scenario. By default 10,000.
    pub max_obstacles: u64,
}

impl Limits {
    /// The defaults, as a constant.
    pub const DEFAULT: Limits = Limits {
        max_cells: 1 << 26,
        max_memory: 2 << 30,
        max_nodes: 1_000_000,
        max_neighbors: 1_000,
        max_iterations: 30_000_000,
        max_steps: 2_048,
        max_samples: 10_000_000,
        max_file_bytes: 256 << 20,
        max_tasks: 10_000,
        max_obstacles: 10_000,
    };

    /// The bound on `limit`.
    pub fn max(&self, limit: Limit) -> u64 {
        match limit {
            Limit::Cells => self.max_cells,
            Limit::Memory => self.max_memory,
            Limit::Nodes => self.max_nodes,
            Limit::Neighbors => self.max_neighbors,
            Limit::Iterations => self.max_iterations,
            Limit::Steps => self.max_steps,
            Limit::Samples => self.max_samples,
            Limit::FileBytes => self.max_file_bytes,
            Limit::Tasks => self.max_tasks,
            Limit::Obstacles => self.max_obstacles,
        }
    }

    /// `Ok` if `value` is within `limit`.
    ///
    /// # Errors
    /// [`LimitError`] naming the limit, the value and the flag that raises it.
    pub fn check(&self, limit: Limit, value: u64) -> Result<(), LimitError> {
        let max = self.max(limit);
        if value <= max {
            Ok(())
        } else {
            Err(LimitError { limit, value, max })
        }
    }

    /// `Ok` if `count` items of `bytes_each` bytes fit [`Limits::max_memory`] (the product
    /// saturating, so a huge count cannot wrap round to a small estimate).
    ///
    /// # Errors
    /// [`LimitError`] for [`Limit::Memory`].
    pub fn check_memory(&self, count: u64, bytes_each: u64) -> Result<(), LimitError> {
        self.check(Limit::Memory, count.saturating_mul(bytes_each))
    }

    /// The bytes of the file at `path`, refused once they pass
    /// [`Limits::max_file_bytes`]: a regular file by its size before reading, anything
    /// else (a pipe, `/dev/zero`) by reading at most one byte more than the limit.
    ///
    /// ```
    /// use grid::{Limit, Limits, ReadError};
    /// let limits = Limits { max_file_bytes: 4096, ..Limits::default() };
    /// let Err(ReadError::Limit(e)) = limits.read_file("/dev/zero".as_ref()) else { panic!() };
    /// assert_eq!(e.limit, Limit::FileBytes);
    /// ```
    ///
    /// # Errors
    /// [`ReadError::Io`] when the file cannot be read, [`ReadError::Limit`] when it is too
    /// large.
    pub fn read_file(&self, path: &Path) -> Result<Vec<u8>, ReadError> {
        let file = std::fs::File::open(path)?;
        let max = self.max_file_bytes;
        let too_large = |value| {
            ReadError::Limit(LimitError {
                limit: Limit::FileBytes,
                value,
                max,
            })
        };
        let meta = file.metadata()?;
        if meta.is_file() && meta.len() > max {
            return Err(too_large(meta.len()));
        }
        let mut bytes = Vec::new();
        file.take(max.saturating_add(1)).read_to_end(&mut bytes)?;
        if bytes.len() as u64 > max {
            return Err(too_large(bytes.len() as u64));
        }
        Ok(bytes)
    }
}

impl Default for Limits {
    fn default() -> Self {
        Limits::DEFAULT
    }
}

/// One of the [`Limits`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Limit {
    /// [`Limits::max_cells`].
    Cells,
    /// [`Limits::max_memory`].
    Memory,
    /// [`Limits::max_nodes`].
    Nodes,
    /// [`Limits::max_neighbors`].
    Neighbors,
    /// [`Limits::max_iterations`].
    Iterations,
    /// [`Limits::max_steps`].
    Steps,
    /// [`Limits::max_samples`].
    Samples,
    /// [`Limits::max_file_bytes`].
    FileBytes,
    /// [`Limits::max_tasks`].
    Tasks,
    /// [`Limits::max_obstacles`].
    Obstacles,
}

impl Limit {
    /// What the limit counts, plural: `"cells"`, `"bytes of memory"`, ...
    pub fn unit(self) -> &'static str {
        match self {
            Limit::Cells => "cells",
            Limit::Memory => "bytes of memory",
            Limit::Nodes => "nodes",
            Limit::Neighbors => "neighbours",
            Limit::Iterations => "iterations",
            Limit::Steps => "steps",
            Limit::Samples => "samples",
            Limit::FileBytes => "bytes",
            Limit::Tasks => "tasks",
            Limit::Obstacles => "obstacles",
        }
    }

    /// The `perform-cli` flag that raises it.
    pub fn flag(self) -> &'static str {
        match self {
            Limit::Cells => "--max-cells",
            Limit::Memory => "--max-memory-mib",
            Limit::Nodes => "--max-nodes",
            Limit::Neighbors => "--max-neighbors",
            Limit::Iterations => "--max-iterations",
            Limit::Steps => "--max-steps",
            Limit::Samples => "--max-samples",
            Limit::FileBytes => "--max-file-mib",
            Limit::Tasks => "--max-tasks",
            Limit::Obstacles => "--max-obstacles",
        }
    }
}

/// A value over one of the [`Limits`]. Make the input smaller, or raise the limit with the
/// flag the message names if the machine has the memory and time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{value} {} exceed the limit of {max} (raise it with {})", limit.unit(), limit.flag())]
pub struct LimitError {
    /// Which limit.
    pub limit: Limit,
    /// What was asked for.
    pub value: u64,
    /// The limit in force.
    pub max: u64,
}

/// Why [`Limits::read_file`] failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The file is larger than [`Limits::max_file_bytes`].
    #[error(transparent)]
    Limit(#[from] LimitError),
}
