//! Boundary tracing of an occupancy grid: the closed outlines of the occupied region along
//! cell edges (the exact boundary of the union of occupied cells), one loop per connected
//! boundary component, with collinear vertices removed.
//!
//! Every edge between an occupied cell and an empty one (or the outside) becomes a
//! directed unit edge with the occupied cell on its left; these edges are chained into
//! loops. Where two occupied cells touch only at a corner the walk turns left, so such
//! cells belong to separate loops. Outer boundaries come out counter-clockwise (positive
//! signed area), holes clockwise.

/// One directed edge between grid vertices (i, j) (vertex (i, j) is the corner at
/// x = x0 + i h, y = y0 + j h).
#[derive(Clone, Copy)]
struct Edge {
    from: (usize, usize),
    to: (usize, usize),
}

/// Direction index of a unit step: 0 = +x, 1 = +y, 2 = -x, 3 = -y.
fn dir(e: &Edge) -> usize {
    let (a, b) = (e.from, e.to);
    if b.0 > a.0 {
        0
    } else if b.1 > a.1 {
        1
    } else if b.0 < a.0 {
        2
    } else {
        3
    }
}

/// The boundary loops of `occ` (row-major, `nx` x `ny`, cell (ix, iy) at index iy·nx + ix)
/// in grid-vertex coordinates, with collinear vertices dropped. Each loop is closed (the
/// last vertex connects back to the first) and not repeated.
pub(crate) fn trace(occ: &[bool], nx: usize, ny: usize) -> Vec<Vec<(usize, usize)>> {
    let at = |ix: isize, iy: isize| -> bool {
        ix >= 0 && iy >= 0 && (ix as usize) < nx && (iy as usize) < ny && occ[iy as usize * nx + ix as usize]
    };
    // Outgoing edges per vertex; (nx + 1) x (ny + 1) vertices, at most 2 out-edges each.
    let vw = nx + 1;
    let mut out: Vec<[u32; 2]> = vec![[u32::MAX; 2]; vw * (ny + 1)];
    let mut edges: Vec<Edge> = Vec::new();
    let mut push = |edges: &mut Vec<Edge>, from: (usize, usize), to: (usize, usize)| {
        let id = edges.len() as u32;
        edges.push(Edge { from, to });
        let slot = &mut out[from.1 * vw + from.0];
        if slot[0] == u32::MAX {
            slot[0] = id;
        } else {
            slot[1] = id;
        }
    };
    for iy in 0..ny {
        for ix in 0..nx {
            if !occ[iy * nx + ix] {
                continue;
            }
            let (x, y) = (ix as isize, iy as isize);
            // occupied on the left of each edge: bottom edge goes +x, right +y, top -x, left -y
            if !at(x, y - 1) {
                push(&mut edges, (ix, iy), (ix + 1, iy));
            }
            if !at(x + 1, y) {
                push(&mut edges, (ix + 1, iy), (ix + 1, iy + 1));
            }
            if !at(x, y + 1) {
                push(&mut edges, (ix + 1, iy + 1), (ix, iy + 1));
            }
            if !at(x - 1, y) {
                push(&mut edges, (ix, iy + 1), (ix, iy));
            }
        }
    }
    let mut used = vec![false; edges.len()];
    let mut loops = Vec::new();
    for start in 0..edges.len() {
        if used[start] {
            continue;
        }
        let mut lp: Vec<(usize, usize)> = Vec::new();
        let mut cur = start;
        loop {
            used[cur] = true;
            let e = edges[cur];
            lp.push(e.from);
            let slot = out[e.to.1 * vw + e.to.0];
            let cands: Vec<u32> =
                slot.iter().copied().filter(|&id| id != u32::MAX && !used[id as usize]).collect();
            let next = match cands.len() {
                0 => break,
                1 => cands[0],
                _ => {
                    // saddle vertex: turn left (keeps diagonal cells apart)
                    let left = (dir(&e) + 1) % 4;
                    *cands.iter().find(|&&id| dir(&edges[id as usize]) == left).unwrap_or(&cands[0])
                }
            };
            cur = next as usize;
        }
        loops.push(simplify(lp));
    }
    loops
}

/// Drops vertices where the loop goes straight on.
fn simplify(lp: Vec<(usize, usize)>) -> Vec<(usize, usize)> {
    let n = lp.len();
    if n < 3 {
        return lp;
    }
    (0..n)
        .filter(|&i| {
            let (a, b, c) = (lp[(i + n - 1) % n], lp[i], lp[(i + 1) % n]);
            let d1 = (b.0 as isize - a.0 as isize, b.1 as isize - a.1 as isize);
            let d2 = (c.0 as isize - b.0 as isize, c.1 as isize - b.1 as isize);
            d1.0 * d2.1 - d1.1 * d2.0 != 0
        })
        .map(|i| lp[i])
        .collect()
}

/// Signed area (shoelace) of a closed polyline.
pub(crate) fn signed_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n).map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1]).sum::<f64>() * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_with_a_hole_and_a_diagonal_neighbour() {
        // 4x4 block with the centre 2x2 empty, plus a cell touching a corner diagonally.
        let (nx, ny) = (6, 6);
        let mut occ = vec![false; nx * ny];
        for iy in 0..4 {
            for ix in 0..4 {
                occ[iy * nx + ix] = !((1..3).contains(&ix) && (1..3).contains(&iy));
            }
        }
        occ[4 * nx + 4] = true;
        let loops = trace(&occ, nx, ny);
        assert_eq!(loops.len(), 3, "{loops:?}");
        let mut areas: Vec<f64> = loops
            .iter()
            .map(|l| signed_area(&l.iter().map(|&(i, j)| [i as f64, j as f64]).collect::<Vec<_>>()))
            .collect();
        areas.sort_by(f64::total_cmp);
        assert_eq!(areas, vec![-4.0, 1.0, 16.0]);
        // rectangles simplify to 4 corners
        assert!(loops.iter().all(|l| l.len() == 4));
    }
}
