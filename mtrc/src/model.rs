//! The compiler's in-memory result: the medial-axis graph, the MTRs and the
//! statistics. Produced by [`crate::compile`], drawn by [`crate::render`],
//! serialized by [`crate::mtrfile`].

use crate::map::{Grid, Point};
use core::time::Duration;

/// Kind of a medial-axis graph node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// Three or more edges meet here.
    Junction,
    /// A dead end of the skeleton.
    End,
    /// A node placed on a closed loop with no junction, so the loop is an edge.
    /// `mtrc::medial_axis` also uses it for every degree-2 split node: two per
    /// junction-free loop, one half-way along a loop through a single
    /// junction, and the cuts of edges longer than `MaParams::max_edge_length`.
    Loop,
}

/// A node of the approximate medial axis graph.
#[derive(Clone, Debug, PartialEq)]
pub struct MaNode {
    /// Position. [Unit: world units]
    pub pos: Point,
    /// Junction, end or loop node.
    pub kind: NodeKind,
}

/// An edge of the approximate medial axis: one supporting path π.
#[derive(Clone, Debug, PartialEq)]
pub struct MaEdge {
    /// Node ids at the two ends (equal for a loop).
    pub a: u32,
    /// See `a`.
    pub b: u32,
    /// The polyline from node `a` to node `b`. [Unit: world units]
    pub polyline: Vec<Point>,
    /// Arc length of the polyline. [Unit: world units]
    pub length: f64,
}

/// The approximate medial axis as a graph.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct MedialGraph {
    /// Nodes.
    pub nodes: Vec<MaNode>,
    /// Edges.
    pub edges: Vec<MaEdge>,
}

/// One cell of an MTR with its visibility interval on the supporting path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MtrCell {
    /// Cell index `r * width + c`.
    pub cell: u32,
    /// Start of the visible interval, by arc length. [Unit: fraction of |π|, 0..=1]
    pub s: f64,
    /// End of the visible interval, `s <= t`. [Unit: fraction of |π|, 0..=1]
    pub t: f64,
}

/// A monotonic tracking region.
#[derive(Clone, Debug, PartialEq)]
pub struct Mtr {
    /// Id after pruning: the index in [`Compiled::mtrs`].
    pub id: u32,
    /// The medial-axis edge it was built on.
    pub edge: u32,
    /// Supporting path π. [Unit: world units]
    pub path: Vec<Point>,
    /// Cumulative arc length at each path vertex, starting at 0. [Size: path.len()]
    pub cum_length: Vec<f64>,
    /// |π|. [Unit: world units]
    pub length: f64,
    /// Cells with their intervals, sorted by cell index.
    pub cells: Vec<MtrCell>,
}

/// Parameters of a compile; all of them go into the file's parameter hash.
#[derive(Clone, Debug, PartialEq)]
pub struct CompileParams {
    /// Medial-axis pruning parameter (see `medial_axis`). [Unit: world units]
    pub lambda: f64,
    /// Worker threads; `None` = rayon's default. Never changes the output.
    pub threads: Option<usize>,
}

impl Default for CompileParams {
    fn default() -> Self {
        CompileParams {
            lambda: 1.0,
            threads: None,
        }
    }
}

/// Statistics of one compile.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct CompileStats {
    /// All cells. [Unit: cells]
    pub cells: u64,
    /// Free cells. [Unit: cells]
    pub free_cells: u64,
    /// Medial-axis nodes.
    pub ma_nodes: u64,
    /// Medial-axis edges.
    pub ma_edges: u64,
    /// MTRs built, one per edge, before dominated ones were removed.
    pub mtrs_before_pruning: u64,
    /// Dominated MTRs removed.
    pub dominated_removed: u64,
    /// Free cells inside at least one MTR.
    pub covered_cells: u64,
    /// Interval entries (cell, MTR) over all MTRs.
    pub entries: u64,
    /// Wall time per phase, in order.
    pub phases: Vec<(String, Duration)>,
}

impl CompileStats {
    /// Fraction of free cells covered, 0..=1 (1 when there are no free cells).
    pub fn coverage(&self) -> f64 {
        if self.free_cells == 0 {
            1.0
        } else {
            self.covered_cells as f64 / self.free_cells as f64
        }
    }
}

/// Everything a compile produces.
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    /// The map's name.
    pub name: String,
    /// The occupancy grid the MTRs refer to.
    pub grid: Grid,
    /// The approximate medial axis.
    pub graph: MedialGraph,
    /// MTRs after pruning, ids 0..n.
    pub mtrs: Vec<Mtr>,
    /// Pairs `(i, j)`, `i < j`, of MTRs sharing at least one cell, sorted.
    pub overlaps: Vec<(u32, u32)>,
    /// Statistics.
    pub stats: CompileStats,
    /// Parameters used.
    pub params: CompileParams,
    /// 64-bit hash of the source map file's bytes (FNV-1a).
    pub source_hash: u64,
}
