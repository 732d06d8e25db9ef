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
    let mut across = vec![[NONE; 3]; faces.len()];
    let forward = |slot: u32| {
        let (f, e) = ((slot >> 2) as usize, (slot & 3) as usize);
        corner_ids[f * 3 + e] < corner_ids[f * 3 + (e + 1) % 3]
    };
    let mut start = 0;
    while start < edges.len() {
        let key = edges[start].0;
        let end = start + edges[start..].partition_point(|e| e.0 == key);
        let run = &edges[start..end];
        for (i, &(_, a)) in run.iter().enumerate() {
            let (fa, ea) = ((a >> 2) as usize, (a & 3) as usize);
            if across[fa][ea] != NONE {
                continue;
            }
            let partner = run[i + 1..].iter().map(|e| e.1).find(|&b| {
                forward(b) != forward(a) && across[(b >> 2) as usize][(b & 3) as usize] == NONE
            });
            if let Some(b) = partner {
                let (fb, eb) = ((b >> 2) as usize, (b & 3) as usize);
                across[fa][ea] = fb as u32;
                across[fb][eb] = fa as u32;
            }
        }
        start = end;
    }
    across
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
