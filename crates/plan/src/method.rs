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
    /// The time-optimal method beyond the paper: a route through the
    /// neighbourhoods flown by a steering law within the bounds and repaired
    /// where its replay fails (docs/PLANNER.md); the method to pick for the
    /// earliest finish.
    Fastest,
}

impl Method {
    /// Every method, in the order tables, files and figures list them.
    pub const ALL: [Method; 4] = [
        Method::Rrt,
        Method::RrtStar,
        Method::Shortened,
        Method::Fastest,
    ];

    /// The name in files, flags and JSON keys: `rrt`, `rrt_star`, `shortened`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Rrt => "rrt",
            Method::RrtStar => "rrt_star",
            Method::Shortened => "shortened",
            Method::Fastest => "fastest",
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
            Method::Shortened | Method::Fastest => None,
        }
    }

    /// The label in figures and pages, e.g. `Algorithm 2 (energy RRT*)`.
    pub fn label(self) -> &'static str {
        match self {
            Method::Rrt => "Algorithm 1 (RRT)",
            Method::RrtStar => "Algorithm 2 (energy RRT*)",
            Method::Shortened => "Algorithm 3 (shortened)",
            Method::Fastest => "fastest (time-optimal)",
        }
    }

    /// The column heading in the printed Table 3: the name, with the
    /// algorithm's number in the paper, e.g. `rrt_star (2)`.
    pub fn column_heading(self) -> String {
        match self {
            Method::Rrt => "rrt (1)".to_string(),
            Method::RrtStar => "rrt_star (2)".to_string(),
            Method::Shortened => "shortened (3)".to_string(),
            Method::Fastest => self.name().to_string(),
        }
    }

    /// Colour in every figure and page [sRGB]: blue, yellow, black, magenta —
    /// distinct on the terrain's greens and browns, and nested legibly where
    /// tours coincide (see [`Method::line_width_px`]).
    pub fn rgb(self) -> [u8; 3] {
        match self {
            Method::Rrt => [20, 90, 255],
            Method::RrtStar => [245, 180, 0],
            Method::Shortened => [0, 0, 0],
            Method::Fastest => [220, 0, 170],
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
            Method::Fastest => 3,
        }
    }
}

/// The methods a run uses: a set of [`Method`]s, each at most once, that a
/// run can honour (Algorithm 3 shortens Algorithm 2's tour, so it comes
/// with Algorithm 2).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MethodSet(Vec<Method>);

impl MethodSet {
    /// Every method.
    pub fn all() -> MethodSet {
        MethodSet(Method::ALL.to_vec())
    }

    /// The paper's three methods: Algorithms 1, 2 and 3.
    pub fn paper() -> MethodSet {
        MethodSet(vec![Method::Rrt, Method::RrtStar, Method::Shortened])
    }

    /// The set of `methods`, refused with a reason if Algorithm 3 comes without Algorithm 2.
    pub fn new(methods: &[Method]) -> Result<MethodSet, String> {
        let mut v: Vec<Method> = Method::ALL
            .into_iter()
            .filter(|m| methods.contains(m))
            .collect();
        v.dedup();
        if v.is_empty() {
            return Err("at least one method".to_string());
        }
        if v.contains(&Method::Shortened) && !v.contains(&Method::RrtStar) {
            return Err(format!(
                "{} shortens the tour of {}, so it needs {} in the list too",
                Method::Shortened.name(),
                Method::RrtStar.name(),
                Method::RrtStar.name()
            ));
        }
        Ok(MethodSet(v))
    }

    /// The set a comma-separated list of names gives (`rrt,rrt_star`), or why not.
    pub fn parse(list: &str) -> Result<MethodSet, String> {
        if list.trim().is_empty() {
            return Err(format!(
                "at least one method, comma-separated: {}",
                Method::ALL.map(Method::name).join(", ")
            ));
        }
        let mut methods = Vec::new();
        for name in list.split(',').map(str::trim) {
            let m = Method::from_name(name).ok_or_else(|| {
                format!(
                    "{name:?} is not a method; the methods are {}",
                    Method::ALL.map(Method::name).join(", ")
                )
            })?;
            methods.push(m);
        }
        MethodSet::new(&methods)
    }

    /// Whether `m` is in the set.
    pub fn contains(&self, m: Method) -> bool {
        self.0.contains(&m)
    }

    /// The methods, in the order of [`Method::ALL`].
    pub fn methods(&self) -> &[Method] {
        &self.0
    }

    /// The names, comma-separated (what [`MethodSet::parse`] reads).
    pub fn names(&self) -> String {
        self.0
            .iter()
            .map(|m| m.name())
            .collect::<Vec<_>>()
            .join(",")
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

    #[test]
    fn method_lists_read_in_canonical_order_and_refuse_shortened_alone() {
        let s = MethodSet::parse("shortened, rrt_star,rrt,rrt").unwrap();
        assert_eq!(
            s.methods(),
            [Method::Rrt, Method::RrtStar, Method::Shortened]
        );
        assert_eq!(s.names(), "rrt,rrt_star,shortened");
        assert_eq!(
            MethodSet::parse(&MethodSet::all().names()),
            Ok(MethodSet::all())
        );
        let e = MethodSet::parse("rrt,shortened").unwrap_err();
        assert!(
            e.contains("shortened") && e.contains("needs rrt_star"),
            "{e}"
        );
        let e = MethodSet::parse("rrt,astar").unwrap_err();
        assert!(e.contains("\"astar\" is not a method"), "{e}");
        assert!(MethodSet::parse("").is_err());
    }
}
