//! The broad phase: a uniform grid of cubic cells. Each vehicle goes in
//! the cell of its centre; the pairs that may touch (or feel each other)
//! are those in the same or neighbouring cells, so the work grows with the
//! neighbours each vehicle has, not with N². Built again each tick from
//! the positions (a sort, O(N log N)); deterministic: the pairs come in
//! the order of their indices.

use nalgebra::Vector3;

/// The vehicles by cell.
#[derive(Debug, Clone, Default)]
pub struct Grid {
    cell: f64,
    /// `(cell key, vehicle)`, sorted.
    entries: Vec<([i64; 3], usize)>,
}

fn key(p: &Vector3<f64>, cell: f64) -> [i64; 3] {
    // Positions are bounded (the divergence check, finite states), so the
    // cast saturates at worst.
    #[allow(clippy::cast_possible_truncation)]
    let k = |x: f64| (x / cell).floor() as i64;
    [k(p.x), k(p.y), k(p.z)]
}

impl Grid {
    /// The points `positions` in cells of side `cell` (m, > 0).
    #[must_use]
    pub fn new(positions: &[Vector3<f64>], cell: f64) -> Self {
        let mut entries: Vec<([i64; 3], usize)> = positions
            .iter()
            .enumerate()
            .map(|(i, p)| (key(p, cell), i))
            .collect();
        entries.sort_unstable();
        Self { cell, entries }
    }

    /// The vehicles in the cells within `reach` (m) of `p`: every vehicle
    /// closer than `reach` is among them (and others a little farther).
    pub fn near(&self, p: &Vector3<f64>, reach: f64) -> impl Iterator<Item = usize> + '_ {
        let lo = key(&(p - Vector3::repeat(reach)), self.cell);
        let hi = key(&(p + Vector3::repeat(reach)), self.cell);
        (lo[0]..=hi[0]).flat_map(move |x| {
            (lo[1]..=hi[1]).flat_map(move |y| {
                (lo[2]..=hi[2]).flat_map(move |z| {
                    let k = [x, y, z];
                    let start = self.entries.partition_point(|e| e.0 < k);
                    self.entries[start..]
                        .iter()
                        .take_while(move |e| e.0 == k)
                        .map(|e| e.1)
                })
            })
        })
    }

    /// Every pair `(i, j)`, `i < j`, closer than `reach` (m): each once,
    /// sorted.
    #[must_use]
    pub fn pairs(&self, positions: &[Vector3<f64>], reach: f64) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for (i, p) in positions.iter().enumerate() {
            for j in self.near(p, reach) {
                if j > i && (positions[j] - p).norm() < reach {
                    out.push((i, j));
                }
            }
        }
        out.sort_unstable();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_finds_exactly_the_pairs_a_full_search_finds() {
        // A deterministic scatter of 400 points in a 20 m cube.
        let mut x = 0.123_456_789_f64;
        let mut next = || {
            x = (x * 9301.0 + 0.49297).fract();
            x * 20.0 - 10.0
        };
        let points: Vec<Vector3<f64>> = (0..400)
            .map(|_| Vector3::new(next(), next(), next()))
            .collect();
        for reach in [0.5, 1.3, 4.0] {
            let grid = Grid::new(&points, reach);
            let mut all = Vec::new();
            for i in 0..points.len() {
                for j in i + 1..points.len() {
                    if (points[j] - points[i]).norm() < reach {
                        all.push((i, j));
                    }
                }
            }
            assert!(!all.is_empty());
            assert_eq!(grid.pairs(&points, reach), all, "reach {reach}");
        }
    }
}
