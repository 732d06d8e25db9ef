//! Neighbours across shared edges and the library's groups: faces around a welded vertex,
//! joined through edges through it, of one orientation.

use rayon::prelude::*;

use super::faces::Face;

/// No neighbour, or no group.
pub(super) const NONE: u32 = u32::MAX;

/// For every face and edge `e` (corners `e`, `e + 1`) the face across it, or [`NONE`]; paired as
/// the library pairs them: the edges with the same two welded vertices taken in face order, each
/// still unpaired one with the first later unpaired one that runs the other way.
pub(super) fn neighbours(faces: &[Face], corner_ids: &[u32]) -> Vec<[u32; 3]> {
    // (undirected key, face · 4 + edge, whether the edge runs from the lower id to the higher).
    let mut edges: Vec<(u64, u32)> = corner_ids
        .par_chunks_exact(3)
        .enumerate()
        .filter(|(f, _)| !faces[*f].degenerate)
        .flat_map_iter(|(f, w)| {
            (0..3).map(move |e| {
                let (a, b) = (w[e], w[(e + 1) % 3]);
                let key = (u64::from(a.min(b)) << 32) | u64::from(a.max(b));
                (key, ((f as u32) << 2) | e as u32)
            })
        })
        .collect();
    edges.par_sort_unstable();
    let forward = |slot: u32| {
        let (f, e) = ((slot >> 2) as usize, (slot & 3) as usize);
        corner_ids[f * 3 + e] < corner_ids[f * 3 + (e + 1) % 3]
    };
    // Every face edge is in exactly one run of equal keys, so the runs pair independently:
    // in parallel, each in face order as the library pairs them.
    let starts: Vec<usize> = (0..edges.len())
        .into_par_iter()
        .with_min_len(16384)
        .filter(|&i| i == 0 || edges[i].0 != edges[i - 1].0)
        .collect();
    let pairs: Vec<(u32, u32)> = starts
        .par_iter()
        .enumerate()
        .with_min_len(4096)
        .fold(Vec::new, |mut out, (k, &start)| {
            let end = starts.get(k + 1).copied().unwrap_or(edges.len());
            pair_run(&edges[start..end], forward, &mut out);
            out
        })
        .flatten_iter()
        .collect();
    let mut across = vec![[NONE; 3]; faces.len()];
    for (a, b) in pairs {
        across[(a >> 2) as usize][(a & 3) as usize] = b >> 2;
        across[(b >> 2) as usize][(b & 3) as usize] = a >> 2;
    }
    across
}

/// The pairs (face · 4 + edge, both ways) of one run of edges between the same two welded
/// vertices, in face order: each still unpaired edge with the first later unpaired one that
/// runs the other way, pushed onto `out`.
fn pair_run(run: &[(u64, u32)], forward: impl Fn(u32) -> bool, out: &mut Vec<(u32, u32)>) {
    match run {
        [] | [_] => {}
        // The manifold case, nearly every run.
        [(_, a), (_, b)] => {
            if forward(*a) != forward(*b) {
                out.push((*a, *b));
            }
        }
        _ => {
            let mut paired = vec![false; run.len()];
            for i in 0..run.len() {
                if paired[i] {
                    continue;
                }
                let a = run[i].1;
                let partner =
                    (i + 1..run.len()).find(|&j| !paired[j] && forward(run[j].1) != forward(a));
                if let Some(j) = partner {
                    paired[i] = true;
                    paired[j] = true;
                    out.push((a, run[j].1));
                }
            }
        }
    }
}

/// The groups, in the library's order, with their member faces in the order it adds them.
pub(super) struct Groups {
    /// Welded vertex id of each group.
    pub vertex: Vec<u32>,
    pub orientation_preserving: Vec<bool>,
    /// Members of group `g`: `members[start[g]..start[g + 1]]`.
    pub start: Vec<u32>,
    pub members: Vec<u32>,
    /// For every face corner its group, or [`NONE`].
    pub assigned: Vec<u32>,
}

/// The library's depth-first grouping, step for step: it is order dependent (a face without a
/// UV mapping takes the orientation of the first group to reach it), so it runs in one pass.
pub(super) fn groups(faces: &mut [Face], corner_ids: &[u32], across: &[[u32; 3]]) -> Groups {
    let mut groups = Groups {
        vertex: Vec::new(),
        orientation_preserving: Vec::new(),
        start: vec![0],
        members: Vec::with_capacity(corner_ids.len()),
        assigned: vec![NONE; corner_ids.len()],
    };
    let mut stack: Vec<u32> = Vec::new();
    for f in 0..faces.len() {
        if faces[f].degenerate || faces[f].group_with_any {
            continue;
        }
        for i in 0..3 {
            if groups.assigned[f * 3 + i] != NONE {
                continue;
            }
            let g = groups.vertex.len() as u32;
            let vertex = corner_ids[f * 3 + i];
            let orientation = faces[f].orientation_preserving;
            groups.vertex.push(vertex);
            groups.orientation_preserving.push(orientation);
            groups.members.push(f as u32);
            groups.assigned[f * 3 + i] = g;
            // The library recurses into the edge before the corner, then the one after it;
            // a stack taken last-in first-out visits them in that order.
            stack.extend([across[f][i], across[f][(i + 2) % 3]]);
            while let Some(t) = stack.pop() {
                if t == NONE {
                    continue;
                }
                let t = t as usize;
                let Some(i) = (0..3).find(|&k| corner_ids[t * 3 + k] == vertex) else {
                    continue;
                };
                if groups.assigned[t * 3 + i] != NONE {
                    continue;
                }
                let face = &mut faces[t];
                if face.group_with_any && (0..3).all(|k| groups.assigned[t * 3 + k] == NONE) {
                    face.orientation_preserving = orientation;
                }
                if face.orientation_preserving != orientation {
                    continue;
                }
                groups.members.push(t as u32);
                groups.assigned[t * 3 + i] = g;
                stack.extend([across[t][i], across[t][(i + 2) % 3]]);
            }
            groups.start.push(groups.members.len() as u32);
        }
    }
    groups
}
