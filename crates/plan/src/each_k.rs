//! Algorithms 1 and 2 for several sample counts K at once, as `sweep k`
//! (Figure 12) runs them: the same results as one run per K, bit for bit,
//! for much less work.
//!
//! A leg's samples come from one stream (its seed and leg index,
//! [`crate::trees::sample_stream`]) and nothing in a tree but the number of
//! its iterations depends on K, so the tree of leg i after K samples is the
//! tree of a larger K after its first K ([`grow_tree_at_each_k`]). The next
//! leg's tree depends on K only through the vertex handed over to it: the K
//! whose legs so far handed over the same vertex (the same bits) share the
//! next tree too, grown once to the largest of them. On the built-in
//! scenario the goal vertices of the first legs are the same for most K, so
//! the trees of a sweep over K grow far fewer samples than the sum of its K.
//!
//! Each K's time is that of the growth its result needed: per leg, the wall
//! time its tree took to reach that K's samples and choose its goal vertex
//! (`docs/PERFORMANCE.md`, "sweep k").

use crate::flight::SunAlongEdges;
use crate::trees::{
    arcs_of_controls, grow_tree_at_each_k, handed_over_root, Algorithm, ChainProblem, ChainedTrees,
    LegProblem, LegResult, Vertex,
};

/// The chained trees of Algorithm 1 or 2 from `initial` for each K of `ks`
/// (ascending, no repeats), each exactly what
/// [`crate::trees::grow_chained_trees`] grows with that K and
/// [`crate::termination::Termination::never`]; with each, the wall time [s]
/// of the growth that K's trees needed (module doc).
pub fn grow_chained_trees_at_each_k(
    p: &ChainProblem,
    initial: Vertex,
    algorithm: Algorithm,
    ks: &[u64],
) -> Vec<(ChainedTrees, f64)> {
    assert!(
        ks.windows(2).all(|w| w[0] < w[1]),
        "sample counts ascending without repeats: {ks:?}"
    );
    let arcs = arcs_of_controls(p.model, p.settings.delta_s);
    let mut legs: Vec<Vec<LegResult>> = ks.iter().map(|_| Vec::new()).collect();
    let mut failed_leg: Vec<Option<usize>> = vec![None; ks.len()];
    let mut seconds = vec![0.0; ks.len()];
    // The K (indices into `ks`, ascending) whose next tree grows from one root.
    let mut branches: Vec<(Vertex, Vec<usize>)> = vec![(initial, (0..ks.len()).collect())];
    for (leg, goal) in p.goals.iter().enumerate() {
        let mut next_branches: Vec<(Vertex, Vec<usize>)> = Vec::new();
        for (root, members) in branches {
            let sun = SunAlongEdges::default();
            let problem = LegProblem {
                model: p.model,
                env: p.env,
                goal: *goal,
                settings: p.settings,
                leg,
                sun: &sun,
                arcs: &arcs,
            };
            let counts: Vec<u64> = members.iter().map(|&m| ks[m]).collect();
            let last_leg = leg + 1 == p.goals.len();
            let results = grow_tree_at_each_k(&problem, root, algorithm, last_leg, &counts);
            for (&m, (result, s)) in members.iter().zip(results) {
                seconds[m] += s;
                match result.goal_vertex {
                    None => failed_leg[m] = Some(leg),
                    Some(g) => {
                        let next = handed_over_root(&result.tree, g);
                        match next_branches
                            .iter_mut()
                            .find(|(r, _)| same_vertex_bits(r, &next))
                        {
                            Some((_, shared)) => shared.push(m),
                            None => next_branches.push((next, vec![m])),
                        }
                    }
                }
                legs[m].push(result);
            }
        }
        for (_, members) in &mut next_branches {
            members.sort_unstable();
        }
        branches = next_branches;
    }
    legs.into_iter()
        .zip(failed_leg)
        .zip(seconds)
        .map(|((legs, failed_leg), s)| (ChainedTrees { legs, failed_leg }, s))
        .collect()
}

/// Whether two vertices are the same to the bit (a tree grown from either
/// is the same tree).
fn same_vertex_bits(a: &Vertex, b: &Vertex) -> bool {
    let bits = |v: &Vertex| {
        [
            v.state.x_m.to_bits(),
            v.state.y_m.to_bits(),
            v.state.z_m.to_bits(),
            v.state.theta_rad.to_bits(),
            v.state.psi_rad.to_bits(),
            v.control.mu_rad_s.to_bits(),
            v.control.phi_rad.to_bits(),
            v.energy_wh.to_bits(),
            v.t_s.to_bits(),
            u64::from(v.parent),
            v.goal_entry_s.map_or(u64::MAX, f64::to_bits),
            u64::from(v.goal_entry_s.is_some()),
            v.goal_entry_energy_wh.to_bits(),
        ]
    };
    bits(a) == bits(b)
}
