//! One tangent per grouped face corner: the angle-weighted sum over its subgroup.

use glam::{Vec3, Vec4};
use rayon::prelude::*;

use super::faces::Face;
use super::groups::{Groups, NONE};
use super::math::{V3, acos, add, dot, normalized_or_zero, project, sub};

/// What one group leaves to write: (face corner, tangent), in member order.
type Written = Vec<(u32, [f32; 3], bool)>;

/// Reused buffers of one worker.
#[derive(Default)]
struct Scratch {
    projected: Vec<(V3, V3)>,
    subgroup: Vec<u32>,
    /// Distinct subgroups of the current group: (range in `lists`, tangent).
    found: Vec<(usize, usize, V3)>,
    lists: Vec<u32>,
}

/// What every group reads.
pub(super) struct Input<'a> {
    pub faces: &'a [Face],
    pub groups: &'a Groups,
    /// Welded vertex id of every face corner.
    pub corner_ids: &'a [u32],
    pub positions: &'a [Vec3],
    pub normals: &'a [Vec3],
    pub indices: &'a [u32],
}

/// The library's tangent for every corner in a group, `None` for the rest (degenerate faces
/// are filled in afterwards). Groups are independent once formed, so they run in parallel.
pub(super) fn spaces(input: &Input) -> Vec<Option<Vec4>> {
    let count = input.groups.vertex.len();
    let parts: Vec<Written> = (0..count)
        .into_par_iter()
        .with_min_len(2048)
        .fold(
            || (Written::new(), Scratch::default()),
            |(mut out, mut scratch), g| {
                group(g, input, &mut scratch, &mut out);
                (out, scratch)
            },
        )
        .map(|(out, _)| out)
        .collect();
    let mut tangents = vec![None; input.corner_ids.len()];
    for (corner, s, preserving) in parts.into_iter().flatten() {
        let w = if preserving { 1.0 } else { -1.0 };
        tangents[corner as usize] = Some(Vec4::new(s[0], s[1], s[2], w));
    }
    tangents
}

fn group(g: usize, input: &Input, scratch: &mut Scratch, out: &mut Written) {
    let (faces, groups) = (input.faces, input.groups);
    let members = &groups.members[groups.start[g] as usize..groups.start[g + 1] as usize];
    let vertex = groups.vertex[g];
    // Welded corners share the normal's bits, so the welded vertex's own normal is theirs.
    let n = input.normals[vertex as usize].to_array();
    let corner_of = |f: u32| {
        let f = f as usize;
        (0..3)
            .find(|&k| groups.assigned[f * 3 + k] == g as u32)
            .map(|k| f * 3 + k)
            .unwrap_or(NONE as usize)
    };
    scratch.projected.clear();
    scratch.projected.extend(members.iter().map(|&f| {
        (
            project(faces[f as usize].s, n),
            project(faces[f as usize].t, n),
        )
    }));
    scratch.found.clear();
    scratch.lists.clear();
    for (a_at, &a) in members.iter().enumerate() {
        let (s_a, t_a) = scratch.projected[a_at];
        let any_a = faces[a as usize].group_with_any;
        scratch.subgroup.clear();
        scratch.subgroup.extend(
            members
                .iter()
                .zip(&scratch.projected)
                .filter(|&(&b, &(s_b, t_b))| {
                    let meets = dot(s_a, s_b) > -1.0 && dot(t_a, t_b) > -1.0;
                    any_a || faces[b as usize].group_with_any || a == b || meets
                })
                .map(|(&b, _)| b),
        );
        scratch.subgroup.sort_unstable();
        let known = scratch
            .found
            .iter()
            .find(|&&(lo, hi, _)| scratch.lists[lo..hi] == scratch.subgroup[..])
            .map(|k| k.2);
        let s = known.unwrap_or_else(|| {
            let s = evaluate(&scratch.subgroup, input, vertex, n);
            let lo = scratch.lists.len();
            scratch.lists.extend_from_slice(&scratch.subgroup);
            scratch.found.push((lo, scratch.lists.len(), s));
            s
        });
        out.push((corner_of(a) as u32, s, groups.orientation_preserving[g]));
    }
}

/// The sum over a subgroup of each healthy face's tangent projected onto the normal's plane,
/// weighted by the face's angle at the vertex, in face order; normalised.
fn evaluate(subgroup: &[u32], input: &Input, vertex: u32, n: V3) -> V3 {
    let Input {
        faces,
        corner_ids,
        positions,
        indices,
        ..
    } = *input;
    let mut sum = [0.0f32; 3];
    for &f in subgroup {
        let face = &faces[f as usize];
        if face.group_with_any {
            continue;
        }
        let f = f as usize;
        let Some(i) = (0..3).find(|&k| corner_ids[f * 3 + k] == vertex) else {
            continue;
        };
        let p = [1, 0, 2].map(|j| positions[indices[f * 3 + (i + j) % 3] as usize].to_array());
        let v = [sub(p[0], p[1]), sub(p[2], p[1])].map(|v| project(v, n));
        let angle = acos(dot(v[0], v[1]).clamp(-1.0, 1.0));
        let t = project(face.s, n);
        sum = add(sum, [angle * t[0], angle * t[1], angle * t[2]]);
    }
    normalized_or_zero(sum)
}
