//! The four patterns, each a pure function of a point on the unit square, the seed and the
//! parameters. Lengths are in uv units; salts keep each random layer independent. A pattern's
//! noise layers are hashed once when it is made ([`Pattern::new`]), not at every texel.

use glam::{Vec2, Vec3};

use super::ProceduralKind;
use super::Sample;
use super::noise::{Fbm, Lattice, VoronoiSites, hash2};
use super::params::PatternParams;
use crate::shading::srgb_to_linear;

/// An sRGB colour as a designer picks it, to linear.
fn srgb(r: u8, g: u8, b: u8) -> Vec3 {
    Vec3::new(
        srgb_to_linear(r as f32 / 255.0),
        srgb_to_linear(g as f32 / 255.0),
        srgb_to_linear(b as f32 / 255.0),
    )
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Signed distance from `p` to a rectangle of half-extent `half` centred at the origin with
/// corners rounded by `radius`: negative inside.
fn rounded_box(p: Vec2, half: Vec2, radius: f32) -> f32 {
    let q = p.abs() - half + radius;
    q.max(Vec2::ZERO).length() + q.x.max(q.y).min(0.0) - radius
}

/// A quarter-circle profile: 0 at the edge, 1 once `inside` reaches `width`.
fn rounded_edge(inside: f32, width: f32) -> f32 {
    let t = (inside / width).clamp(0.0, 1.0);
    (1.0 - (1.0 - t) * (1.0 - t)).sqrt()
}

fn pick(palette: &[Vec3], r: f32) -> Vec3 {
    palette[((r * palette.len() as f32) as usize).min(palette.len() - 1)]
}

/// One pattern, with its noise layers.
pub(super) enum Pattern {
    Bricks(Bricks),
    Tiles(Tiles),
    Cobblestones(Cobblestones),
    Rivets(Rivets),
}

impl Pattern {
    pub(super) fn new(kind: ProceduralKind, seed: u64, params: PatternParams) -> Self {
        match kind {
            ProceduralKind::Bricks => Self::Bricks(Bricks {
                seed,
                k: params,
                wobble: Fbm::new(16, 3, seed, 20),
                grain: Fbm::new(24, 5, seed, 30),
                fine: Lattice::new((160, 160), seed, 40),
                chip: Fbm::new(32, 3, seed, 50),
                soot: Fbm::new(8, 4, seed, 60),
            }),
            ProceduralKind::Tiles => Self::Tiles(Tiles {
                seed,
                k: params,
                mottle: Fbm::new(12, 4, seed, 70),
                grout: Lattice::new((200, 200), seed, 71),
            }),
            ProceduralKind::Cobblestones => Self::Cobblestones(Cobblestones {
                seed,
                k: params,
                warp: [Fbm::new(6, 3, seed, 80), Fbm::new(6, 3, seed, 81)],
                sites: VoronoiSites::new(params.count, 0.85, seed),
                grain: Fbm::new(20, 5, seed, 82),
                veins: Fbm::new(40, 3, seed, 83),
            }),
            ProceduralKind::Rivets => Self::Rivets(Rivets {
                seed,
                k: params,
                brush: [
                    Lattice::new((4, 700), seed, 90),
                    Lattice::new((12, 300), seed, 91),
                ],
            }),
        }
    }

    pub(super) fn sample(&self, p: Vec2) -> Sample {
        match self {
            Self::Bricks(b) => b.sample(p),
            Self::Tiles(t) => t.sample(p),
            Self::Cobblestones(c) => c.sample(p),
            Self::Rivets(r) => r.sample(p),
        }
    }
}

pub(super) struct Bricks {
    seed: u64,
    k: PatternParams,
    wobble: Fbm,
    grain: Fbm,
    fine: Lattice,
    chip: Fbm,
    soot: Fbm,
}

impl Bricks {
    fn sample(&self, p: Vec2) -> Sample {
        let (seed, k) = (self.seed, &self.k);
        let rows = k.count as i64;
        let cols = k.per_row as i64;
        let mortar = k.joint;
        let rough = k.roughness;
        let row = ((p.y * rows as f32).floor() as i64).rem_euclid(rows);
        // Running bond: odd rows shift by half a brick, every row by a little more at random.
        let shift = if row % 2 == 1 { 0.5 } else { 0.0 } + (hash2(row, 0, seed, 1) - 0.5) * 0.12;
        let bu = p.x * cols as f32 + shift;
        let col = (bu.floor() as i64).rem_euclid(cols);
        let local = Vec2::new(
            (bu - bu.floor() - 0.5) / cols as f32,
            (p.y * rows as f32 - (p.y * rows as f32).floor() - 0.5) / rows as f32,
        );
        let half = Vec2::new(0.5 / cols as f32, 0.5 / rows as f32) - mortar;
        // Edges wobble a little, so no brick is a perfect box.
        let wobble = (self.wobble.at(p) - 0.5) * (0.006 * rough);
        let inside = -rounded_box(local, half, 0.004) + wobble;
        let id = (col, row);
        let rnd = |salt| hash2(id.0, id.1, seed, salt);
        let grain = self.grain.at(p);
        let fine = self.fine.at(p);

        let mortar_h = 0.06 + (0.10 * rough) * grain;
        let mortar_c = srgb(152, 146, 134) * (0.8 + 0.35 * fine);
        if inside <= 0.0 {
            return Sample {
                height: mortar_h,
                albedo: mortar_c,
            };
        }
        // Chips: where noise runs low near an edge the brick is broken away.
        let chip = smoothstep(0.25, 0.4, self.chip.at(p) + inside * 18.0);
        let profile = rounded_edge(inside, k.bevel) * chip;
        let tilt = (rnd(2) - 0.5) * 0.06 * (local.x * cols as f32 * 2.0);
        let surface = 0.78
            + (0.10 * rough) * (grain - 0.5)
            + (0.04 * rough) * (fine - 0.5)
            + 0.08 * (rnd(3) - 0.5)
            + tilt;
        let height = mortar_h + (surface - mortar_h) * profile;

        let palette = [
            srgb(150, 62, 42),
            srgb(168, 78, 52),
            srgb(128, 52, 38),
            srgb(176, 96, 66),
            srgb(112, 48, 36),
        ];
        let base = pick(&palette, rnd(4)) * (0.85 + 0.3 * rnd(5));
        let soot = 1.0 - 0.35 * smoothstep(0.55, 0.8, self.soot.at(p)) * rnd(6);
        let speckle = if fine > 0.82 { 0.7 } else { 1.0 };
        let brick_c = base * soot * speckle * (0.85 + 0.3 * grain);
        // Broken and bevelled texels show the mortar-side colour and a little occlusion.
        let albedo = mortar_c.lerp(brick_c, smoothstep(0.0, 0.6, profile)) * (0.8 + 0.2 * profile);
        Sample { height, albedo }
    }
}

pub(super) struct Tiles {
    seed: u64,
    k: PatternParams,
    mottle: Fbm,
    grout: Lattice,
}

impl Tiles {
    fn sample(&self, p: Vec2) -> Sample {
        let (seed, k) = (self.seed, &self.k);
        let n = k.count as i64;
        let grout = k.joint;
        let rough = k.roughness;
        let g = p * n as f32;
        let id = (
            (g.x.floor() as i64).rem_euclid(n),
            (g.y.floor() as i64).rem_euclid(n),
        );
        let local = (g - g.floor() - 0.5) / n as f32;
        let half = Vec2::splat(0.5 / n as f32 - grout);
        let inside = -rounded_box(local, half, 0.006);
        let rnd = |salt| hash2(id.0, id.1, seed, salt);
        let mottle = self.mottle.at(p);
        let grout_c = srgb(120, 118, 112) * (0.85 + 0.3 * self.grout.at(p));
        let grout_h = 0.1 + (0.05 * rough) * mottle;
        if inside <= 0.0 {
            return Sample {
                height: grout_h,
                albedo: grout_c,
            };
        }
        let profile = rounded_edge(inside, k.bevel);
        // Tiles sit slightly unevenly in their bed: a tiny random slope per tile.
        let lean = Vec2::new(rnd(2) - 0.5, rnd(3) - 0.5) * 0.25;
        let top = 0.9 + lean.dot(local * n as f32) * 0.2 + (0.015 * rough) * (mottle - 0.5);
        let palette = [
            srgb(222, 216, 200),
            srgb(206, 212, 214),
            srgb(230, 224, 212),
            srgb(64, 96, 122),
        ];
        // Mostly pale tiles, one in eight the dark accent.
        let colour = if rnd(4) < 0.125 {
            palette[3]
        } else {
            pick(&palette[..3], rnd(5))
        };
        let albedo = colour * (0.94 + 0.12 * mottle) * (0.85 + 0.15 * profile);
        Sample {
            height: grout_h + (top - grout_h) * profile,
            albedo: grout_c.lerp(albedo, profile.sqrt()),
        }
    }
}

pub(super) struct Cobblestones {
    seed: u64,
    k: PatternParams,
    warp: [Fbm; 2],
    sites: VoronoiSites,
    grain: Fbm,
    veins: Fbm,
}

impl Cobblestones {
    fn sample(&self, p: Vec2) -> Sample {
        let (seed, k) = (self.seed, &self.k);
        let cells = k.count;
        let gap = k.joint;
        let rough = k.roughness;
        let warp = Vec2::new(self.warp[0].at(p), self.warp[1].at(p)) - 0.5;
        let hit = self.sites.at(p + warp * (0.02 * rough));
        let rnd = |salt| hash2(hit.cell.0, hit.cell.1, seed, salt);
        let grain = self.grain.at(p);
        let dirt_h = 0.05 + (0.12 * rough) * grain;
        let dirt_c = srgb(92, 78, 62) * (0.7 + 0.5 * grain);
        let inside = hit.border - gap - 0.004 * (rnd(2) - 0.5);
        if inside <= 0.0 {
            return Sample {
                height: dirt_h,
                albedo: dirt_c,
            };
        }
        // Worn cobbles are pillow-shaped: a rounded rim, and a paraboloid over the site distance
        // (smooth inside the cell, unlike the border distance, whose ridges would show as creases).
        let cell = 1.0 / cells as f32;
        let rim = rounded_edge(inside, 0.18 * cell);
        let crown = 1.0 - (hit.f1 / (0.75 * cell)).powi(2).min(1.0);
        let top = 0.62 + 0.25 * crown + 0.16 * (rnd(3) - 0.5) + (0.08 * rough) * (grain - 0.5);
        let dome = rim;
        let height = dirt_h + (top - dirt_h) * dome;
        let palette = [
            srgb(128, 124, 118),
            srgb(146, 136, 120),
            srgb(104, 102, 100),
            srgb(156, 146, 128),
            srgb(120, 110, 98),
        ];
        let base = pick(&palette, rnd(4)) * (0.85 + 0.3 * rnd(5));
        let veins = 0.85 + 0.3 * self.veins.at(p * 1.0);
        let albedo = dirt_c.lerp(base * veins, smoothstep(0.0, 0.35, dome)) * (0.75 + 0.25 * dome);
        Sample { height, albedo }
    }
}

pub(super) struct Rivets {
    seed: u64,
    k: PatternParams,
    brush: [Lattice; 2],
}

impl Rivets {
    fn sample(&self, p: Vec2) -> Sample {
        let (seed, k) = (self.seed, &self.k);
        let panels = k.count as i64;
        let seam = k.joint;
        // Rivets shrink with their panels (the defaults are for two panels a side).
        let scale = 2.0 / panels as f32;
        let radius = 0.011 * scale;
        let inset = 0.022 * scale;
        let per_side = k.rivets as i64;
        let g = p * panels as f32;
        let id = (
            (g.x.floor() as i64).rem_euclid(panels),
            (g.y.floor() as i64).rem_euclid(panels),
        );
        let local = (g - g.floor()) / panels as f32; // [0, 1/panels)² within the panel
        let panel = 1.0 / panels as f32;
        let rnd = |salt| hash2(id.0, id.1, seed, salt);

        // Brushed steel: streaks along u, fine across v, with a per-panel brushing direction.
        let along_v = rnd(2) < 0.5;
        let bp = if along_v { Vec2::new(p.y, p.x) } else { p };
        let brush = 0.6 * self.brush[0].at(bp) + 0.4 * self.brush[1].at(bp);
        let plate_h = 0.3 + (0.012 * k.roughness) * (brush - 0.5);
        let tint = 0.92 + 0.12 * rnd(3);
        let steel = srgb(150, 154, 158) * tint * (0.88 + 0.24 * brush);

        // Seams between panels: a narrow groove with rounded shoulders.
        let edge = local
            .x
            .min(panel - local.x)
            .min(local.y.min(panel - local.y));
        let groove = rounded_edge(edge - seam, 0.004);
        let mut height = 0.05 + (plate_h - 0.05) * groove;
        let mut albedo = steel * (0.45 + 0.55 * groove);

        // Rivets in a ring along the panel border, `per_side` per side.
        let spacing = (panel - 2.0 * inset) / per_side as f32;
        let mut nearest = f32::INFINITY;
        for side in 0..4 {
            for i in 0..per_side {
                let t = inset + i as f32 * spacing;
                let c = match side {
                    0 => Vec2::new(t, inset),
                    1 => Vec2::new(panel - inset, t),
                    2 => Vec2::new(panel - t, panel - inset),
                    _ => Vec2::new(inset, panel - t),
                };
                nearest = nearest.min((local - c).length());
            }
        }
        if nearest < radius * 1.5 {
            // A shallow dished ring around each head, then the dome.
            let ring = smoothstep(radius * 1.5, radius, nearest);
            height -= 0.03 * ring;
            albedo *= 1.0 - 0.25 * ring;
        }
        if nearest < radius {
            let d = nearest / radius;
            let dome = (1.0 - d * d).max(0.0).sqrt();
            height = height.max(plate_h - 0.03 + 0.55 * dome);
            albedo = srgb(136, 138, 140) * tint * (0.8 + 0.25 * dome);
        }
        Sample { height, albedo }
    }
}
