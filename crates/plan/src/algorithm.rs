//! Which of the paper's tree-building algorithms grows a tree.

/// Which tree-building algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// Algorithm 1: random trees (RRT).
    Rrt,
    /// Algorithm 2: energy-efficient random trees (RRT*-style choose-parent and rewire).
    EnergyRrtStar,
}
