//! The planning methods a run can use, each with the one name that files,
//! flags and columns spell it with, its label for people and its colour in
//! every figure and page.

use crate::trees::Algorithm;

/// A planning method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Method {
    /// Algorithm 1: random trees (RRT), chained leg by leg.
    Rrt,
    /// Algorithm 2: energy-efficient random trees (choose-parent and rewire),
    /// on the same samples as Algorithm 1.
    RrtStar,
    /// Algorithm 3: Algorithm 2's tour shortened backwards.
    Shortened,
}

impl Method {
    /// Every method, in the order tables, files and figures list them.
    pub const ALL: [Method; 3] = [Method::Rrt, Method::RrtStar, Method::Shortened];

    /// The name in files, flags and JSON keys: `rrt`, `rrt_star`, `shortened`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Rrt => "rrt",
            Method::RrtStar => "rrt_star",
            Method::Shortened => "shortened",
        }
    }

    /// The method of a name given by [`Method::name`], if any.
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The trees a tree method grows (Algorithm 1 or 2); `None` for
    /// Algorithm 3, which works on Algorithm 2's trees.
    pub fn trees(self) -> Option<Algorithm> {
        match self {
            Method::Rrt => Some(Algorithm::Rrt),
            Method::RrtStar => Some(Algorithm::EnergyRrtStar),
            Method::Shortened => None,
        }
    }

    /// The label in figures and pages, e.g. `Algorithm 2 (energy RRT*)`.
    pub fn label(self) -> &'static str {
        match self {
            Method::Rrt => "Algorithm 1 (RRT)",
            Method::RrtStar => "Algorithm 2 (energy RRT*)",
            Method::Shortened => "Algorithm 3 (shortened)",
        }
    }

    /// The column heading in the printed Table 3, e.g. `rrt_star (2)`.
    pub fn column_heading(self) -> String {
        let number = match self {
            Method::Rrt => 1,
            Method::RrtStar => 2,
            Method::Shortened => 3,
        };
        format!("{} ({number})", self.name())
    }

    /// Colour in every figure and page [sRGB]: blue, yellow, black — distinct
    /// on the terrain's greens and browns, and nested legibly where tours
    /// coincide (see [`Method::line_width_px`]).
    pub fn rgb(self) -> [u8; 3] {
        match self {
            Method::Rrt => [20, 90, 255],
            Method::RrtStar => [245, 180, 0],
            Method::Shortened => [0, 0, 0],
        }
    }

    /// Line width of a tour in the mission figures [px]: Algorithm 3 widest
    /// and drawn first, Algorithm 1 thinnest and drawn last, so that where
    /// tours coincide all stay visible as nested stripes.
    pub fn line_width_px(self) -> u32 {
        match self {
            Method::Rrt => 2,
            Method::RrtStar => 4,
            Method::Shortened => 7,
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_back_and_names_are_distinct() {
        for m in Method::ALL {
            assert_eq!(Method::from_name(m.name()), Some(m));
        }
        assert_eq!(Method::from_name("rrt*"), None);
        let mut names: Vec<_> = Method::ALL.iter().map(|m| m.name()).collect();
        names.dedup();
        assert_eq!(names.len(), Method::ALL.len());
    }
}
