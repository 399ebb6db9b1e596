//! `--shard I/N`: one share of a sweep's cases, so that a batch system
//! (Slurm array jobs, GNU parallel, a cloud batch queue) can split a campaign
//! over machines; [`super::merge`] joins the shards again.
//!
//! A shard runs the cases [`Shard::cases`] gives, in the same way as the
//! unsharded sweep runs all of them (same rows, the same bytes except the
//! measured `computation_time_s`), and writes
//!
//! * `DIR/<sweep>.shard-I-of-N.csv`: a first line `# solar-uav-shard v1 …`
//!   (the [`ShardMeta`]: sweep, shard, the campaign's case count, its
//!   fingerprint and its grid), then the unsharded CSV's header and the
//!   shard's rows in case order, with exactly the unsharded CSV's columns;
//! * `DIR/<sweep>.shard-I-of-N.journal`: its own journal, so that shards can
//!   share one output folder and each resumes with `--resume`.
//!
//! A shard writes no summary and no plot: a summary of some of the cases is
//! not the campaign's, and `solar-uav merge` writes the real ones.

use std::path::Path;

use solar_uav_plan::MethodSet;
use solar_uav_setup::SharedMaps;

use super::{
    fnv1a64, hhmm, parse_hhmm, parse_u64_list, prepare, run_spec, start_methods, stopped,
    ExperimentError, KGrid, KSpec, RunOptions, Scenario, Spec, StartGrid, StartSpec, SweepEnd,
    World, K_HEADER, START_HEADER,
};

/// Shard `index` of `count` (1-based: 1/4, 2/4, 3/4, 4/4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    index: usize,
    count: usize,
}

/// What `--shard` allows, for error messages.
pub const SHARD_ALLOWED: &str =
    "I/N with whole numbers 1 <= I <= N, I 1-based (1/4, 2/4, 3/4, 4/4 split a campaign in four)";

impl Shard {
    /// Shard `index` of `count`; `None` unless 1 ≤ index ≤ count.
    pub fn new(index: usize, count: usize) -> Option<Shard> {
        (1..=count)
            .contains(&index)
            .then_some(Shard { index, count })
    }

    /// Parses `I/N` (digits only on both sides of one `/`). The error is the
    /// one-line message for `--shard`, naming the value and what is allowed.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let number = |s: &str| -> Option<usize> {
            if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            s.parse().ok()
        };
        text.split_once('/')
            .and_then(|(i, n)| Shard::new(number(i)?, number(n)?))
            .ok_or_else(|| format!("--shard {text:?}: allowed: {SHARD_ALLOWED}"))
    }

    /// I (1-based).
    pub fn index(&self) -> usize {
        self.index
    }

    /// N.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Whether case `case` (0-based, in the order of the unsharded CSV) is this shard's.
    pub fn owns(&self, case: usize) -> bool {
        shard_of(case, self.count) == self.index
    }

    /// This shard's cases of a campaign of `total` cases, in increasing order.
    pub fn cases(&self, total: usize) -> Vec<usize> {
        (0..total).filter(|&i| self.owns(i)).collect()
    }

    /// `<sweep_stem>.shard-I-of-N`: the stem of the shard's CSV and journal.
    pub fn file_stem(&self, sweep_stem: &str) -> String {
        format!("{sweep_stem}.shard-{}-of-{}", self.index, self.count)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The shard (1-based) of case `case` when a campaign is split into `count` shards.
///
/// Serpentine round-robin: the cases, in the order of the unsharded CSV, are
/// dealt in rounds of `count`, forwards in even rounds and backwards in odd
/// ones (shards 1, 2, …, N, then N, …, 2, 1, …). It depends on the case
/// index and N alone, so every shard computes the same partition without
/// talking to the others, and it gives every shard ⌊C/N⌋ or ⌈C/N⌉ of C cases.
/// Why not contiguous blocks: the case list is ordered K slowest (start time
/// slowest), so blocks would give the last shard every K = 10 000 case while
/// the first gets the cheap K = 500 ones. Why not plain `case mod N`: with an
/// even N and the two algorithms alternating in the list, odd shards would
/// get only Algorithm 1 and even shards only the costlier Algorithm 2; going
/// back in odd rounds alternates them, and also evens out a cost that grows
/// along the list (the shard that got the cheapest case of a round gets the
/// dearest of the next).
///
/// `count` must be at least 1.
pub fn shard_of(case: usize, count: usize) -> usize {
    let (round, pos) = (case / count, case % count);
    1 + if round % 2 == 0 { pos } else { count - 1 - pos }
}

/// A campaign's grid, as recorded in a shard's first line.
#[derive(Debug, Clone, PartialEq)]
pub enum ShardGrid {
    /// `sweep k`.
    K(KGrid),
    /// `sweep start-time`.
    Start(StartGrid),
}

impl ShardGrid {
    /// `sweep_k` or `sweep_start_time`.
    pub fn stem(&self) -> &'static str {
        match self {
            ShardGrid::K(_) => "sweep_k",
            ShardGrid::Start(_) => "sweep_start_time",
        }
    }

    /// The CSV header of the sweep.
    pub fn header(&self) -> &'static str {
        match self {
            ShardGrid::K(_) => K_HEADER,
            ShardGrid::Start(_) => START_HEADER,
        }
    }

    /// Cases of the campaign.
    pub fn cases(&self) -> usize {
        match self {
            ShardGrid::K(g) => g.k_values.len() * g.seeds.len() * 2,
            ShardGrid::Start(g) => g.starts_min.len() * g.seeds.len(),
        }
    }

    /// Rows a case writes.
    pub fn rows_per_case(&self) -> usize {
        match self {
            ShardGrid::K(_) => 1,
            ShardGrid::Start(g) => g.methods.methods().len(),
        }
    }

    /// The first three cells (`k,seed,algorithm` or `start_local,seed,algorithm`)
    /// of row `row` (0-based, `< rows_per_case`) of case `case`, as the sweep
    /// writes them: K (start time) slowest, then seed, then algorithm.
    pub fn key(&self, case: usize, row: usize) -> String {
        match self {
            ShardGrid::K(g) => {
                let per_k = g.seeds.len() * 2;
                let k = g.k_values[case / per_k];
                let seed = g.seeds[(case % per_k) / 2];
                let a = super::K_METHODS[case % 2].name();
                format!("{k},{seed},{a}")
            }
            ShardGrid::Start(g) => {
                let n = g.seeds.len();
                let (m, seed) = (g.starts_min[case / n], g.seeds[case % n]);
                let a = g.methods.methods()[row].name();
                format!("{},{seed},{a}", hhmm(m))
            }
        }
    }

    /// Case `case` for people: `k=40 seed=2 rrt_star` or `start=13:00 seed=2`.
    pub fn case_name(&self, case: usize) -> String {
        let key = self.key(case, 0);
        let f: Vec<&str> = key.split(',').collect();
        match self {
            ShardGrid::K(_) => format!("k={} seed={} {}", f[0], f[1], f[2]),
            ShardGrid::Start(_) => format!("start={} seed={}", f[0], f[1]),
        }
    }

    fn fields(&self) -> String {
        let list = |v: &[u64]| v.iter().map(u64::to_string).collect::<Vec<_>>().join(",");
        match self {
            ShardGrid::K(g) => format!("k={} seeds={}", list(&g.k_values), list(&g.seeds)),
            ShardGrid::Start(g) => {
                let mut text = format!(
                    "starts={} seeds={} k={}",
                    g.starts_min
                        .iter()
                        .map(|&m| hhmm(m))
                        .collect::<Vec<_>>()
                        .join(","),
                    list(&g.seeds),
                    g.k.map_or("scenario".to_string(), |k| k.to_string())
                );
                // Only other methods than the default's, as in the fingerprint.
                if g.methods_differ_from_default() {
                    text.push_str(&format!(" methods={}", g.methods.names()));
                }
                text
            }
        }
    }
}

/// The first line of a shard's CSV: which campaign and which share of it.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardMeta {
    /// The shard.
    pub shard: Shard,
    /// Cases of the whole campaign.
    pub cases: usize,
    /// FNV-1a of the scenario and grid: the fingerprint the unsharded sweep's journal records.
    pub fingerprint: u64,
    /// The campaign's grid.
    pub grid: ShardGrid,
}

/// The start of a shard's first line.
pub const SHARD_LINE_PREFIX: &str = "# solar-uav-shard v1 ";

impl ShardMeta {
    /// The line, without a newline:
    /// `# solar-uav-shard v1 sweep=sweep_k shard=2/3 cases=12 fingerprint=0123456789abcdef k=40,80,160 seeds=1,2`
    /// (`starts=06:00,13:00 seeds=1,2 k=scenario` for `sweep start-time`, then
    /// `methods=rrt_star,shortened,fastest` where they are not the default's).
    pub fn line(&self) -> String {
        format!(
            "{SHARD_LINE_PREFIX}sweep={} shard={} cases={} fingerprint={:016x} {}",
            self.grid.stem(),
            self.shard,
            self.cases,
            self.fingerprint,
            self.grid.fields()
        )
    }

    /// Parses [`ShardMeta::line`]; the error says what is wrong (without the file's name).
    pub fn parse(line: &str) -> Result<ShardMeta, String> {
        let rest = line.strip_prefix(SHARD_LINE_PREFIX).ok_or_else(|| {
            format!(
                "not a shard of a solar-uav sweep: the first line should start with {:?} (an unsharded sweep's CSV needs no merging)",
                SHARD_LINE_PREFIX.trim_end()
            )
        })?;
        let mut fields = std::collections::BTreeMap::new();
        for part in rest.split(' ') {
            let (key, value) = part
                .split_once('=')
                .ok_or_else(|| format!("{part:?} in the first line is not key=value"))?;
            if fields.insert(key, value).is_some() {
                return Err(format!("{key:?} twice in the first line"));
            }
        }
        let field = |key: &str| {
            fields
                .get(key)
                .copied()
                .ok_or_else(|| format!("the first line has no {key}="))
        };
        let bad = |key: &str, value: &str, allowed: &str| {
            format!("{key}={value:?} in the first line: allowed: {allowed}")
        };
        let shard = Shard::parse(field("shard")?).map_err(|_| {
            bad(
                "shard",
                fields.get("shard").copied().unwrap_or(""),
                SHARD_ALLOWED,
            )
        })?;
        let cases_text = field("cases")?;
        let cases: usize = cases_text
            .parse()
            .map_err(|_| bad("cases", cases_text, "a whole number"))?;
        let fp_text = field("fingerprint")?;
        let fingerprint = (fp_text.len() == 16)
            .then(|| u64::from_str_radix(fp_text, 16).ok())
            .flatten()
            .ok_or_else(|| bad("fingerprint", fp_text, "16 hexadecimal digits"))?;
        let list = |key: &str| -> Result<Vec<u64>, String> {
            let text = field(key)?;
            parse_u64_list(text).ok_or_else(|| bad(key, text, "a list of distinct whole numbers"))
        };
        let sweep = field("sweep")?;
        let (grid, keys): (ShardGrid, &[&str]) = match sweep {
            "sweep_k" => (
                ShardGrid::K(KGrid {
                    k_values: list("k")?,
                    seeds: list("seeds")?,
                }),
                &["sweep", "shard", "cases", "fingerprint", "k", "seeds"],
            ),
            "sweep_start_time" => {
                let starts_text = field("starts")?;
                let starts_min = starts_text
                    .split(',')
                    .map(parse_hhmm)
                    .collect::<Option<Vec<u32>>>()
                    .ok_or_else(|| bad("starts", starts_text, "a list of local times HH:MM"))?;
                let k_text = field("k")?;
                let k = match k_text {
                    "scenario" => None,
                    t => Some(
                        t.parse()
                            .map_err(|_| bad("k", t, "a whole number or \"scenario\""))?,
                    ),
                };
                // No methods= in the line: the default's (a shard of before `--methods`).
                let methods = match fields.get("methods") {
                    None => start_methods(),
                    Some(t) => MethodSet::parse(t).map_err(|why| bad("methods", t, &why))?,
                };
                (
                    ShardGrid::Start(StartGrid {
                        starts_min,
                        seeds: list("seeds")?,
                        k,
                        methods,
                    }),
                    &[
                        "sweep",
                        "shard",
                        "cases",
                        "fingerprint",
                        "starts",
                        "seeds",
                        "k",
                        "methods",
                    ],
                )
            }
            other => return Err(bad("sweep", other, "sweep_k or sweep_start_time")),
        };
        if let Some(extra) = fields.keys().find(|k| !keys.contains(k)) {
            return Err(format!("unknown field {extra:?} in the first line"));
        }
        if cases != grid.cases() {
            return Err(format!(
                "cases={cases} in the first line, but its grid has {} cases",
                grid.cases()
            ));
        }
        Ok(ShardMeta {
            shard,
            cases,
            fingerprint,
            grid,
        })
    }
}

/// A sweep restricted to one shard's cases: case `j` is the inner sweep's
/// case `cases[j]`. Its journal is the shard's, fingerprinted with the shard.
struct ShardSpec<'a> {
    inner: &'a dyn Spec,
    shard: Shard,
    cases: Vec<usize>,
}

impl Spec for ShardSpec<'_> {
    fn stem(&self) -> &'static str {
        self.inner.stem()
    }
    fn header(&self) -> &'static str {
        self.inner.header()
    }
    fn fingerprint_text(&self) -> String {
        format!("{}\nshard {}", self.inner.fingerprint_text(), self.shard)
    }
    fn cases(&self) -> usize {
        self.cases.len()
    }
    fn rows_per_case(&self) -> usize {
        self.inner.rows_per_case()
    }
    fn cost(&self, j: usize) -> f64 {
        self.inner.cost(self.cases[j])
    }
    fn run_case(&self, j: usize) -> Result<Vec<String>, ExperimentError> {
        self.inner.run_case(self.cases[j])
    }
    fn group_key(&self, j: usize) -> usize {
        self.inner.group_key(self.cases[j])
    }
    fn run_group(&self, js: &[usize]) -> Result<Vec<Vec<String>>, ExperimentError> {
        // A shard's cases are the inner sweep's in ascending order, so a group stays ascending.
        let cases: Vec<usize> = js.iter().map(|&j| self.cases[j]).collect();
        self.inner.run_group(&cases)
    }
    fn before_cases(&self) {
        self.inner.before_cases()
    }
    fn file_stem(&self) -> String {
        self.shard.file_stem(self.inner.stem())
    }
}

/// Runs `shard`'s cases of `inner` and writes the shard's CSV.
fn run_shard(
    inner: &dyn Spec,
    grid: ShardGrid,
    shard: Shard,
    opts: &RunOptions,
) -> Result<SweepEnd, ExperimentError> {
    let spec = ShardSpec {
        inner,
        shard,
        cases: shard.cases(inner.cases()),
    };
    let (rows, ran, journal) = run_spec(&spec, opts)?;
    let total = spec.cases();
    let Some(rows) = rows else {
        return Ok(stopped(&journal, opts, &spec, total));
    };
    let meta = ShardMeta {
        shard,
        cases: inner.cases(),
        fingerprint: fnv1a64(&inner.fingerprint_text()),
        grid,
    };
    let path = opts.out_dir.join(format!("{}.csv", spec.file_stem()));
    write_shard_csv(&path, &meta, &rows)?;
    Ok(SweepEnd::Complete {
        files: vec![path],
        figure: None,
        ran,
        total,
    })
}

/// Writes a shard's CSV atomically: the [`ShardMeta`] line, the sweep's header, the rows.
pub fn write_shard_csv(
    path: &Path,
    meta: &ShardMeta,
    rows: &[String],
) -> Result<(), ExperimentError> {
    let mut lines = vec![meta.line(), meta.grid.header().to_string()];
    lines.extend(rows.iter().cloned());
    solar_uav_io::write_atomically(path, |w| {
        for l in &lines {
            writeln!(w, "{l}")?;
        }
        Ok(())
    })
    .map_err(ExperimentError::from)
}

/// `sweep k --shard I/N`: the cases of `shard` of [`super::run_k_sweep`]'s
/// campaign; writes `sweep_k.shard-I-of-N.csv` (no summary, no plot).
/// [`SweepEnd`]'s counts are the shard's.
pub fn run_k_shard(
    scenario: &Scenario,
    world: &World,
    file: &str,
    grid: &KGrid,
    shard: Shard,
    opts: &RunOptions,
) -> Result<SweepEnd, ExperimentError> {
    super::check_k_grid(grid)?;
    let planning = prepare(scenario, world, file)?;
    let spec = KSpec::new(scenario, world, &planning, grid);
    run_shard(&spec, ShardGrid::K(grid.clone()), shard, opts)
}

/// `sweep start-time --shard I/N`: the cases of `shard` of
/// [`super::run_start_time_sweep`]'s campaign; writes
/// `sweep_start_time.shard-I-of-N.csv` (no summary, no plot).
pub fn run_start_time_shard(
    scenario: &Scenario,
    world: &World,
    file: &str,
    grid: &StartGrid,
    shard: Shard,
    opts: &RunOptions,
) -> Result<SweepEnd, ExperimentError> {
    super::check_start_grid(scenario, file, grid)?;
    let spec = StartSpec {
        scenario,
        world,
        file,
        grid,
        maps: SharedMaps::default(),
    };
    run_shard(&spec, ShardGrid::Start(grid.clone()), shard, opts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_is_in_exactly_one_shard_and_shares_differ_by_at_most_one() {
        for count in 1..=7 {
            for total in [0, 1, 2, 3, 5, 6, 7, 12, 13, 29, 70, 87, 100] {
                let shards: Vec<Vec<usize>> = (1..=count)
                    .map(|i| Shard::new(i, count).unwrap().cases(total))
                    .collect();
                let mut seen = vec![0usize; total];
                for (s, cases) in shards.iter().enumerate() {
                    assert!(cases.windows(2).all(|w| w[0] < w[1]), "increasing order");
                    for &c in cases {
                        seen[c] += 1;
                        assert_eq!(shard_of(c, count), s + 1);
                    }
                }
                assert!(
                    seen.iter().all(|&n| n == 1),
                    "N = {count}, {total} cases: {seen:?}"
                );
                let sizes: Vec<usize> = shards.iter().map(Vec::len).collect();
                // C cases in N shards: ⌊C/N⌋ or ⌈C/N⌉ each (so N > C leaves some empty).
                for &n in &sizes {
                    assert!(
                        n == total / count || n == total.div_ceil(count),
                        "N = {count}, {total} cases: {sizes:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_deal_goes_back_and_forth() {
        // Seven cases in three shards: rounds (0 1 2) forwards, (3 4 5) backwards, (6) forwards.
        let got: Vec<usize> = (0..7).map(|c| shard_of(c, 3)).collect();
        assert_eq!(got, [1, 2, 3, 3, 2, 1, 1]);
        assert_eq!(Shard::new(1, 3).unwrap().cases(7), [0, 5, 6]);
        assert_eq!(Shard::new(2, 3).unwrap().cases(7), [1, 4]);
        assert_eq!(Shard::new(3, 3).unwrap().cases(7), [2, 3]);
        // Two shards of a K sweep (algorithms alternate in the list): each gets both algorithms.
        assert_eq!(Shard::new(1, 2).unwrap().cases(8), [0, 3, 4, 7]);
    }

    #[test]
    fn shard_values_parse_and_refuse() {
        assert_eq!(Shard::parse("1/4"), Ok(Shard::new(1, 4).unwrap()));
        assert_eq!(Shard::parse("4/4"), Ok(Shard::new(4, 4).unwrap()));
        assert_eq!(Shard::parse("1/1"), Ok(Shard::new(1, 1).unwrap()));
        for bad in [
            "0/4",
            "5/4",
            "1/0",
            "x",
            "1/",
            "/4",
            "4",
            "",
            "1/4/4",
            "+1/4",
            " 1/4",
            "1/ 4",
            "-1/4",
            "1.0/4",
            "99999999999999999999999/1",
        ] {
            let e = Shard::parse(bad).unwrap_err();
            assert!(
                e.starts_with(&format!("--shard {bad:?}: allowed: I/N")),
                "{e}"
            );
            assert!(!e.contains('\n'), "{e}");
        }
        assert_eq!(
            Shard::new(2, 3).unwrap().file_stem("sweep_k"),
            "sweep_k.shard-2-of-3"
        );
    }

    #[test]
    fn the_first_line_reads_back() {
        let k = ShardMeta {
            shard: Shard::new(2, 3).unwrap(),
            cases: 12,
            fingerprint: 0x0123_4567_89ab_cdef,
            grid: ShardGrid::K(KGrid {
                k_values: vec![40, 80, 160],
                seeds: vec![1, 2],
            }),
        };
        assert_eq!(
            k.line(),
            "# solar-uav-shard v1 sweep=sweep_k shard=2/3 cases=12 fingerprint=0123456789abcdef k=40,80,160 seeds=1,2"
        );
        assert_eq!(ShardMeta::parse(&k.line()), Ok(k.clone()));
        let st = ShardMeta {
            shard: Shard::new(1, 1).unwrap(),
            cases: 6,
            fingerprint: 7,
            grid: ShardGrid::Start(StartGrid {
                starts_min: vec![360, 780, 1200],
                seeds: vec![1, 2],
                k: None,
                methods: start_methods(),
            }),
        };
        // The default methods are not named (the line of before `--methods`).
        assert_eq!(
            st.line(),
            "# solar-uav-shard v1 sweep=sweep_start_time shard=1/1 cases=6 fingerprint=0000000000000007 starts=06:00,13:00,20:00 seeds=1,2 k=scenario"
        );
        assert_eq!(ShardMeta::parse(&st.line()), Ok(st.clone()));
        // Named, the default reads back the same.
        assert_eq!(
            ShardMeta::parse(&format!("{} methods=shortened,rrt_star", st.line())),
            Ok(st.clone())
        );
        // Other methods are named and read back; a case has a row for each.
        let three = MethodSet::parse("rrt_star,shortened,fastest").unwrap();
        let mut st3 = st.clone();
        if let ShardGrid::Start(g) = &mut st3.grid {
            g.methods = three;
        }
        assert_eq!(
            st3.line(),
            format!("{} methods=rrt_star,shortened,fastest", st.line())
        );
        assert_eq!(ShardMeta::parse(&st3.line()), Ok(st3.clone()));
        assert_eq!(st3.grid.rows_per_case(), 3);
        assert_eq!(st3.grid.key(3, 2), "13:00,2,fastest");
        for (methods, needle) in [
            (
                "shortened",
                "methods=\"shortened\" in the first line: allowed: shortened shortens",
            ),
            ("rrt_star,astar", "\"astar\" is not a method"),
        ] {
            let e = ShardMeta::parse(&format!("{} methods={methods}", st.line())).unwrap_err();
            assert!(e.contains(needle), "{methods}: {e}");
        }
        // Keys of a K sweep: case 5 of K = 40, 80 × seeds 1, 2 is K = 80 (5 / 4 = 1),
        // seed 1 ((5 mod 4) / 2 = 0), Algorithm 2 (5 odd).
        assert_eq!(k.grid.key(5, 0), "80,1,rrt_star");
        // Start-time: case 3 of 3 starts × 2 seeds is 13:00 (3 / 2 = 1), seed 2 (3 mod 2 = 1).
        assert_eq!(st.grid.key(3, 1), "13:00,2,shortened");
        assert_eq!(k.grid.case_name(5), "k=80 seed=1 rrt_star");
        assert_eq!(st.grid.case_name(3), "start=13:00 seed=2");
        for (line, needle) in [
            ("sweep_k.csv", "not a shard"),
            (
                "# solar-uav-shard v1 sweep=sweep_k shard=2/3 cases=13 fingerprint=0123456789abcdef k=40,80,160 seeds=1,2",
                "cases=13",
            ),
            (
                "# solar-uav-shard v1 sweep=sweep_k shard=4/3 cases=12 fingerprint=0123456789abcdef k=40,80,160 seeds=1,2",
                "shard=\"4/3\"",
            ),
            (
                "# solar-uav-shard v1 sweep=sweep_x shard=1/3 cases=12 fingerprint=0123456789abcdef k=40,80,160 seeds=1,2",
                "sweep=\"sweep_x\"",
            ),
            (
                "# solar-uav-shard v1 sweep=sweep_k shard=1/3 cases=12 fingerprint=0123 k=40,80,160 seeds=1,2",
                "fingerprint=\"0123\"",
            ),
            (
                "# solar-uav-shard v1 sweep=sweep_k shard=1/3 cases=12 fingerprint=0123456789abcdef seeds=1,2",
                "no k=",
            ),
        ] {
            let e = ShardMeta::parse(line).unwrap_err();
            assert!(e.contains(needle), "{line}: {e}");
        }
    }
}
