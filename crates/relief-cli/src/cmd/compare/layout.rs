//! Figures: panels in rows and columns, each under a label fitted to its width and, where it
//! shows false colours, over a legend (a colour bar and what its ends mean).
//!
//! Text is the 8×8 bitmap font at one whole scale for the whole figure: the largest at which
//! every label fits its panel in at most two lines, word-wrapped; where even scale 1 does not,
//! words are broken. Every piece of text has a rectangle inside its own panel's column
//! ([`Layout`]), and drawing clips to it, so no label can cross into a neighbour.

use image::{Rgba, RgbaImage};

pub const BACKGROUND: Rgba<u8> = Rgba([24, 24, 28, 255]);
pub const INK: Rgba<u8> = Rgba([235, 235, 235, 255]);
/// Between panels, horizontally and vertically.
pub const GAP: u32 = 4;
/// Around text, inside its panel's column.
const PAD: u32 = 4;
const LINE_GAP: u32 = 2;
const MAX_SCALE: u32 = 2;
const MAX_LINES: usize = 2;
const BAR_HEIGHT: u32 = 10;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x: u32,
    pub y: u32,
    pub w: u32,
    pub h: u32,
}

impl Rect {
    #[cfg(test)]
    pub fn contains(&self, o: &Rect) -> bool {
        o.x >= self.x
            && o.y >= self.y
            && o.x + o.w <= self.x + self.w
            && o.y + o.h <= self.y + self.h
    }

    #[cfg(test)]
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }

    pub fn has(&self, x: u32, y: u32) -> bool {
        x >= self.x && y >= self.y && x < self.x + self.w && y < self.y + self.h
    }
}

/// A colour bar: `ramp(t)` for t from 0 (left) to 1 (right), `low` and `high` saying what
/// its ends mean.
#[derive(Debug, Clone)]
pub struct Legend {
    pub ramp: fn(f32) -> [u8; 3],
    pub low: String,
    pub high: String,
}

#[derive(Debug, Clone)]
pub struct Panel {
    pub label: String,
    pub image: RgbaImage,
    pub legend: Option<Legend>,
}

impl Panel {
    pub fn new(label: impl Into<String>, image: RgbaImage) -> Self {
        Self {
            label: label.into(),
            image,
            legend: None,
        }
    }
}

/// One line of text and where it is drawn.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Text {
    pub rect: Rect,
    pub text: String,
    pub scale: u32,
}

/// Where a panel's parts are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cell {
    /// The panel's whole column: label, image and legend; no two cells overlap.
    pub rect: Rect,
    pub image: Rect,
    pub bar: Option<Rect>,
    /// The label's lines and the legend's words.
    pub texts: Vec<Text>,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    pub width: u32,
    pub height: u32,
    pub cells: Vec<Cell>,
}

/// `text` in lines of at most `max` characters, split at spaces; `None` where a word is
/// longer than a line unless `break_words`, which cuts it.
fn wrap(text: &str, max: usize, break_words: bool) -> Option<Vec<String>> {
    if max == 0 {
        return None;
    }
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let mut word: Vec<char> = word.chars().collect();
        while word.len() > max {
            if !break_words {
                return None;
            }
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            lines.push(word.drain(..max).collect());
        }
        let word: String = word.into_iter().collect();
        let len = line.chars().count();
        if len > 0 && len + 1 + word.chars().count() > max {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(&word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    Some(lines)
}

/// Characters per line in a column `width` pixels wide at `scale`.
fn chars_per_line(width: u32, scale: u32) -> usize {
    (width.saturating_sub(2 * PAD) / (8 * scale)) as usize
}

/// The figure's text scale and every label's lines at it.
fn fit_labels(panels: &[Panel]) -> (u32, Vec<Vec<String>>) {
    for scale in (1..=MAX_SCALE).rev() {
        let fitted: Option<Vec<Vec<String>>> = panels
            .iter()
            .map(|p| {
                wrap(&p.label, chars_per_line(p.image.width(), scale), false)
                    .filter(|l| l.len() <= MAX_LINES)
            })
            .collect();
        if let Some(lines) = fitted {
            return (scale, lines);
        }
    }
    let lines = panels
        .iter()
        .map(|p| wrap(&p.label, chars_per_line(p.image.width(), 1), true).unwrap_or_default())
        .collect();
    (1, lines)
}

/// A legend's words at scale 1: both ends on one line where they fit, else one under the
/// other; (text, right-aligned, line) each.
fn legend_lines(legend: &Legend, width: u32) -> Vec<(String, bool, u32)> {
    let max = chars_per_line(width, 1);
    let (lo, hi) = (legend.low.chars().count(), legend.high.chars().count());
    if lo + hi + 2 <= max {
        return vec![
            (legend.low.clone(), false, 0),
            (legend.high.clone(), true, 0),
        ];
    }
    let mut out = Vec::new();
    for (text, right) in [(&legend.low, false), (&legend.high, true)] {
        for l in wrap(text, max, true).unwrap_or_default() {
            let line = out.len() as u32;
            out.push((l, right, line));
        }
    }
    out
}

fn line_height(scale: u32) -> u32 {
    8 * scale + LINE_GAP
}

/// Where everything goes, `columns` panels to a row.
pub fn layout(panels: &[Panel], columns: usize) -> Layout {
    let columns = columns.max(1);
    let (scale, labels) = fit_labels(panels);
    let label_lines = labels.iter().map(Vec::len).max().unwrap_or(0).max(1) as u32;
    let header = 2 * PAD + label_lines * line_height(scale) - LINE_GAP;
    let legends: Vec<Vec<(String, bool, u32)>> = panels
        .iter()
        .map(|p| {
            p.legend
                .as_ref()
                .map_or_else(Vec::new, |l| legend_lines(l, p.image.width()))
        })
        .collect();
    let has_legend = panels.iter().any(|p| p.legend.is_some());
    let footer_lines = legends
        .iter()
        .flat_map(|l| l.iter().map(|(_, _, line)| line + 1))
        .max()
        .unwrap_or(0);
    let footer = if has_legend {
        PAD + BAR_HEIGHT + PAD + footer_lines * line_height(1) + PAD
    } else {
        0
    };
    let col_width: Vec<u32> = (0..columns)
        .map(|c| {
            panels
                .iter()
                .skip(c)
                .step_by(columns)
                .map(|p| p.image.width())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let rows = panels.len().div_ceil(columns);
    let row_height: Vec<u32> = (0..rows)
        .map(|r| {
            let images = panels.iter().skip(r * columns).take(columns);
            header + images.map(|p| p.image.height()).max().unwrap_or(0) + footer
        })
        .collect();
    let used_columns = columns.min(panels.len());
    let width =
        col_width[..used_columns].iter().sum::<u32>() + GAP * used_columns.saturating_sub(1) as u32;
    let height = row_height.iter().sum::<u32>() + GAP * rows.saturating_sub(1) as u32;
    let mut cells = Vec::new();
    for (i, p) in panels.iter().enumerate() {
        let (r, c) = (i / columns, i % columns);
        let x = col_width[..c].iter().sum::<u32>() + GAP * c as u32;
        let y = row_height[..r].iter().sum::<u32>() + GAP * r as u32;
        let rect = Rect {
            x,
            y,
            w: col_width[c],
            h: row_height[r],
        };
        let (w, h) = p.image.dimensions();
        let image = Rect {
            x,
            y: y + header,
            w,
            h,
        };
        let mut texts = Vec::new();
        for (n, line) in labels[i].iter().enumerate() {
            let tw = line.chars().count() as u32 * 8 * scale;
            texts.push(Text {
                rect: Rect {
                    x: x + w.saturating_sub(tw) / 2,
                    y: y + PAD + n as u32 * line_height(scale),
                    w: tw,
                    h: 8 * scale,
                },
                text: line.clone(),
                scale,
            });
        }
        let bar = p.legend.as_ref().map(|_| Rect {
            x: x + PAD,
            y: image.y + h + PAD,
            w: w.saturating_sub(2 * PAD),
            h: BAR_HEIGHT,
        });
        if let Some(bar) = bar {
            for (text, right, line) in &legends[i] {
                let tw = text.chars().count() as u32 * 8;
                let tx = if *right {
                    x + w.saturating_sub(PAD + tw)
                } else {
                    x + PAD
                };
                let ty = bar.y + BAR_HEIGHT + PAD + line * line_height(1);
                texts.push(Text {
                    rect: Rect {
                        x: tx,
                        y: ty,
                        w: tw,
                        h: 8,
                    },
                    text: text.clone(),
                    scale: 1,
                });
            }
        }
        cells.push(Cell {
            rect,
            image,
            bar,
            texts,
        });
    }
    Layout {
        width: width.max(1),
        height: height.max(1),
        cells,
    }
}

/// Draws `text` with the 8×8 public-domain bitmap font into `rect`, clipped to it.
fn draw_text(img: &mut RgbaImage, t: &Text, color: Rgba<u8>) {
    use font8x8::UnicodeFonts;
    let s = t.scale;
    for (i, ch) in t.text.chars().enumerate() {
        let glyph = font8x8::BASIC_FONTS
            .get(ch)
            .or_else(|| font8x8::LATIN_FONTS.get(ch))
            .unwrap_or([0; 8]);
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8u32 {
                if bits & (1 << col) == 0 {
                    continue;
                }
                for dy in 0..s {
                    for dx in 0..s {
                        let px = t.rect.x + (i as u32 * 8 + col) * s + dx;
                        let py = t.rect.y + row as u32 * s + dy;
                        if t.rect.has(px, py) && px < img.width() && py < img.height() {
                            img.put_pixel(px, py, color);
                        }
                    }
                }
            }
        }
    }
}

/// The figure and where its parts went.
pub fn compose(panels: &[Panel], columns: usize) -> (RgbaImage, Layout) {
    let layout = layout(panels, columns);
    let mut out = RgbaImage::from_pixel(layout.width, layout.height, BACKGROUND);
    for (p, cell) in panels.iter().zip(&layout.cells) {
        image::imageops::replace(&mut out, &p.image, cell.image.x as i64, cell.image.y as i64);
        if let (Some(bar), Some(legend)) = (cell.bar, &p.legend) {
            for dx in 0..bar.w {
                let t = dx as f32 / (bar.w.max(2) - 1) as f32;
                let [r, g, b] = (legend.ramp)(t);
                for dy in 0..bar.h {
                    out.put_pixel(bar.x + dx, bar.y + dy, Rgba([r, g, b, 255]));
                }
            }
        }
        for t in &cell.texts {
            draw_text(&mut out, t, INK);
        }
    }
    (out, layout)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panels(labels: &[&str], w: u32, h: u32) -> Vec<Panel> {
        labels
            .iter()
            .map(|l| Panel::new(*l, RgbaImage::from_pixel(w, h, Rgba([0, 0, 255, 255]))))
            .collect()
    }

    /// Every text inside its cell, above or below the image, clear of other texts, and every
    /// lit header pixel inside some text's rectangle.
    fn check(panels: &[Panel], columns: usize) {
        let (img, l) = compose(panels, columns);
        for (i, a) in l.cells.iter().enumerate() {
            for b in &l.cells[i + 1..] {
                assert!(!a.rect.overlaps(&b.rect), "{a:?} {b:?}");
            }
            for t in &a.texts {
                assert!(a.rect.contains(&t.rect), "{t:?} outside {:?}", a.rect);
                assert!(!t.rect.overlaps(&a.image), "{t:?} over the image");
                assert!(a.bar.is_none_or(|b| !t.rect.overlaps(&b)));
            }
            for (j, t) in a.texts.iter().enumerate() {
                for u in &a.texts[j + 1..] {
                    assert!(!t.rect.overlaps(&u.rect), "{t:?} {u:?}");
                }
            }
        }
        for (x, y, p) in img.enumerate_pixels() {
            if *p == INK {
                let inside = l
                    .cells
                    .iter()
                    .flat_map(|c| &c.texts)
                    .any(|t| t.rect.has(x, y));
                assert!(inside, "ink at {x},{y} outside every label");
            }
        }
    }

    #[test]
    fn long_labels_shrink_or_wrap_within_their_panels_at_any_width() {
        let labels = [
            "normal map",
            "offset",
            "offset-limited",
            "steep",
            "occlusion",
            "relief",
        ];
        for w in [40, 64, 120, 160, 240, 480] {
            let p = panels(&labels, w, w * 3 / 4);
            check(&p, labels.len());
            let l = layout(&p, labels.len());
            let scale = l.cells[2].texts[0].scale;
            assert_eq!(scale, if w >= 240 { 2 } else { 1 }, "width {w}");
        }
    }

    #[test]
    fn words_wrap_before_they_are_broken() {
        assert_eq!(wrap("a bb ccc", 4, false).unwrap(), ["a bb", "ccc"]);
        assert_eq!(wrap("abcdefg", 3, false), None);
        assert_eq!(wrap("abcdefg h", 3, true).unwrap(), ["abc", "def", "g h"]);
    }

    #[test]
    fn grids_with_legends_keep_every_part_in_its_cell() {
        let mut p = panels(
            &["normals", "a much longer label than fits", "uv", "tbn"],
            96,
            72,
        );
        p[3].legend = Some(Legend {
            ramp: |t| [(t * 255.0) as u8, 0, 0],
            low: "black: clean".into(),
            high: "bright: not orthonormal".into(),
        });
        check(&p, 2);
        let (img, l) = compose(&p, 2);
        let bar = l.cells[3].bar.unwrap();
        assert_eq!(img.get_pixel(bar.x, bar.y + 1)[0], 0);
        assert_eq!(img.get_pixel(bar.x + bar.w - 1, bar.y + 1)[0], 255);
        assert_eq!((img.width(), l.cells.len()), (96 * 2 + GAP, 4));
    }
}
