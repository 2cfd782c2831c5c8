//! A polyline cut to a value range: the parts within it and where it leaves it.

/// Where a line leaves the value range: its time and whether through the top.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exit {
    pub t: f64,
    pub above: bool,
}

/// The parts of a polyline within `lo..=hi`, cut where it crosses either end (the crossing
/// interpolated), and where it leaves the range. A non-finite value breaks the line.
pub fn clip_polyline(points: &[(f64, f64)], lo: f64, hi: f64) -> (Vec<Vec<(f64, f64)>>, Vec<Exit>) {
    let inside = |v: f64| (lo..=hi).contains(&v);
    let cross = |a: (f64, f64), b: (f64, f64), level: f64| {
        let f = (level - a.1) / (b.1 - a.1);
        (a.0 + f * (b.0 - a.0), level)
    };
    let mut parts: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut exits = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for &p in points {
        if !p.1.is_finite() {
            parts.extend((!current.is_empty()).then(|| std::mem::take(&mut current)));
            prev = None;
            continue;
        }
        match prev {
            None if inside(p.1) => current.push(p),
            None => {}
            Some(a) => match (inside(a.1), inside(p.1)) {
                (true, true) => current.push(p),
                (true, false) => {
                    let above = p.1 > hi;
                    let c = cross(a, p, if above { hi } else { lo });
                    current.push(c);
                    parts.push(std::mem::take(&mut current));
                    exits.push(Exit { t: c.0, above });
                }
                (false, true) => {
                    current.push(cross(a, p, if a.1 > hi { hi } else { lo }));
                    current.push(p);
                }
                (false, false) if (a.1 > hi) != (p.1 > hi) => {
                    // Through the whole range in one step.
                    let (enter, leave) = if a.1 > hi { (hi, lo) } else { (lo, hi) };
                    let (c0, c1) = (cross(a, p, enter), cross(a, p, leave));
                    parts.push(vec![c0, c1]);
                    exits.push(Exit {
                        t: c1.0,
                        above: p.1 > hi,
                    });
                }
                (false, false) => {}
            },
        }
        prev = Some(p);
    }
    parts.extend((!current.is_empty()).then_some(current));
    (parts, exits)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_cut_where_it_leaves_the_range_not_flattened_along_its_edge() {
        let (parts, exits) = clip_polyline(&[(0.0, 0.0), (1.0, 2.0), (2.0, 0.0)], -1.0, 1.0);
        assert_eq!(
            parts,
            vec![vec![(0.0, 0.0), (0.5, 1.0)], vec![(1.5, 1.0), (2.0, 0.0)]]
        );
        assert_eq!(
            exits,
            vec![Exit {
                t: 0.5,
                above: true
            }]
        );
        // Through the whole range in one step, and a NaN breaking the line.
        let (parts, exits) = clip_polyline(
            &[(0.0, 3.0), (1.0, -3.0), (2.0, f64::NAN), (3.0, 0.0)],
            -1.0,
            1.0,
        );
        assert_eq!(parts.len(), 2, "{parts:?}");
        assert_eq!(parts[0], vec![(1.0 / 3.0, 1.0), (2.0 / 3.0, -1.0)]);
        assert_eq!(
            exits,
            vec![Exit {
                t: 2.0 / 3.0,
                above: false
            }]
        );
    }
}
