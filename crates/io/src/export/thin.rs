//! Waypoint thinning: the fewest-ish points of a sampled path such that every
//! sample lies within a tolerance of the polyline through them (Douglas–
//! Peucker in 3-D, iterative), with points that must be kept (site visits)
//! splitting the path first so they are never dropped.

/// Indices of the samples of `path` [m] to keep: the first, the last, every
/// index of `keep`, and enough others that every sample lies within
/// `tolerance_m` of the segment between the kept samples around it
/// (Euclidean, 3-D). Sorted, without repeats.
pub fn thin_path(path: &[[f64; 3]], keep: &[usize], tolerance_m: f64) -> Vec<usize> {
    if path.len() <= 2 {
        return (0..path.len()).collect();
    }
    let last = path.len() - 1;
    let mut anchors: Vec<usize> = keep.iter().copied().filter(|&i| i <= last).collect();
    anchors.push(0);
    anchors.push(last);
    anchors.sort_unstable();
    anchors.dedup();
    let mut kept = vec![false; path.len()];
    for &a in &anchors {
        kept[a] = true;
    }
    let mut stack: Vec<(usize, usize)> = anchors.windows(2).map(|w| (w[0], w[1])).collect();
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (mut worst, mut worst_d) = (a, -1.0);
        for (i, p) in path.iter().enumerate().take(b).skip(a + 1) {
            let d = distance_to_segment(*p, path[a], path[b]);
            if d > worst_d {
                worst_d = d;
                worst = i;
            }
        }
        if worst_d > tolerance_m {
            kept[worst] = true;
            stack.push((a, worst));
            stack.push((worst, b));
        }
    }
    (0..path.len()).filter(|&i| kept[i]).collect()
}

/// Euclidean distance [m] from `p` to the segment `a`–`b`.
pub fn distance_to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    let t = if len2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let d = [ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// Largest distance [m] from any sample of `path` to the polyline through
/// the kept indices (each sample measured against the segment between the
/// kept samples around it).
pub fn max_deviation_m(path: &[[f64; 3]], kept: &[usize]) -> f64 {
    let mut worst: f64 = 0.0;
    for w in kept.windows(2) {
        for p in &path[w[0]..=w[1]] {
            worst = worst.max(distance_to_segment(*p, path[w[0]], path[w[1]]));
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_line_keeps_its_ends_and_the_forced_points() {
        let path: Vec<[f64; 3]> = (0..100).map(|i| [i as f64 * 15.0, 0.0, 1000.0]).collect();
        assert_eq!(thin_path(&path, &[], 50.0), vec![0, 99]);
        assert_eq!(thin_path(&path, &[40, 40, 7], 50.0), vec![0, 7, 40, 99]);
    }

    #[test]
    fn a_circle_is_within_the_tolerance_and_not_over_kept() {
        // 262 m turning circle at 15 m/s, 1 s samples (a 5° bank turn of the built-in).
        let r = 262.0;
        let path: Vec<[f64; 3]> = (0..400)
            .map(|i| {
                let a = i as f64 * 15.0 / r;
                [r * a.cos(), r * a.sin(), 1000.0 + 0.1 * i as f64]
            })
            .collect();
        let kept = thin_path(&path, &[123], 50.0);
        assert!(kept.contains(&123));
        assert!(max_deviation_m(&path, &kept) <= 50.0);
        // A chord of sagitta 50 m on r = 262 m spans 2·acos(1 − 50/262) = 72° of arc,
        // 330 m or 22 samples: 400 samples need at least 400/22 ≈ 18 segments, and
        // Douglas–Peucker keeps at most about twice that.
        assert!(kept.len() >= 18 && kept.len() <= 45, "{}", kept.len());
        // Tighter tolerance, more points.
        assert!(thin_path(&path, &[], 5.0).len() > kept.len());
    }

    #[test]
    fn segment_distance_golden() {
        let (a, b) = ([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]);
        assert_eq!(distance_to_segment([5.0, 3.0, 4.0], a, b), 5.0);
        assert_eq!(distance_to_segment([13.0, 4.0, 0.0], a, b), 5.0);
        assert_eq!(distance_to_segment([1.0, 1.0, 1.0], a, a), 3f64.sqrt());
    }
}
