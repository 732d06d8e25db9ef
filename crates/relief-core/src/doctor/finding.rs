//! What the doctor reports: one [`Finding`] per verdict, each one line of text.

use std::fmt;

use crate::material::NormalConvention;

/// One verdict about a map; [`fmt::Display`] renders it as one line.
#[derive(Debug, Clone, PartialEq)]
pub enum Finding {
    /// The green convention the map's slopes agree with.
    Convention {
        /// The convention whose reading leaves less curl.
        convention: NormalConvention,
        /// How clearly it wins, 0 to 1.
        confidence: f32,
        /// Mean absolute curl of the slopes read as OpenGL (green up).
        curl_gl: f32,
        /// Mean absolute curl of the slopes read as DirectX (green down).
        curl_dx: f32,
    },
    /// Neither reading is more consistent (flat map, or relief along the axes only).
    ConventionUnclear {
        /// Mean absolute curl of the slopes read as OpenGL (green up).
        curl_gl: f32,
        /// Mean absolute curl of the slopes read as DirectX (green down).
        curl_dx: f32,
    },
    /// Lengths of the decoded vectors: `within` is the fraction within 5% of unit length.
    /// Compression spreads lengths without shifting their mean, so the mean decides.
    Normalisation {
        /// Mean length of the decoded vectors.
        mean_length: f32,
        /// Fraction of texels within 5% of unit length.
        within: f32,
    },
    /// Whether the stored values look like linear data or like an sRGB encoding of it.
    Encoding {
        /// Whether the sRGB reading is the better one.
        srgb: bool,
        /// The stored colour of the flattest texels; (128, 128, 255) for linear data.
        flat_rgb: [u8; 3],
        /// Mean deviation from unit length of the vectors read as linear data.
        error_linear: f32,
        /// Mean deviation from unit length of the vectors read after an sRGB decode.
        error_srgb: f32,
    },
    /// Blue is (almost) empty: a two-channel map whose z must be reconstructed.
    TwoChannel,
    /// The texture is tagged sRGB: a sampler would decode it and bend every normal.
    TaggedSrgb,
    /// Red, green and blue are equal: a height map (or other grey data), not a normal map.
    Grey,
    /// The height values used.
    HeightRange {
        /// The lowest height, 0 to 1.
        min: f32,
        /// The highest height, 0 to 1.
        max: f32,
        /// Distinct values among the texels, a measure of quantisation.
        levels: u32,
    },
    /// Colour channels differ in a height map: only red is read.
    ColourHeight,
    /// A height map whose texels look like a tangent-space normal map.
    LooksLikeNormalMap,
    /// How steep the relief is: mean and 95th percentile of the angle from flat.
    Tilt(crate::bake::TiltStats),
    /// The texels look like a colour photo (albedo), not data.
    ColourPhoto,
    /// A floating-point map holds NaN or infinite values (`count` of them), read as 0.
    NonFinite {
        /// Texels holding NaN or an infinity.
        count: usize,
    },
}

impl Finding {
    /// Whether the finding asks for action.
    pub fn is_problem(&self) -> bool {
        match self {
            Self::Convention { .. } | Self::TwoChannel | Self::Tilt(_) => false,
            Self::ConventionUnclear { .. } => false,
            Self::Normalisation {
                mean_length,
                within,
            } => (mean_length - 1.0).abs() > 0.03 || *within < 0.5,
            Self::Encoding { srgb, .. } => *srgb,
            Self::TaggedSrgb
            | Self::Grey
            | Self::ColourHeight
            | Self::LooksLikeNormalMap
            | Self::ColourPhoto
            | Self::NonFinite { .. } => true,
            Self::HeightRange { min, max, .. } => max - min < 0.5,
        }
    }
}

fn convention_name(c: NormalConvention) -> &'static str {
    match c {
        NormalConvention::OpenGl => "OpenGL (green up)",
        NormalConvention::DirectX => "DirectX (green down)",
    }
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.is_problem() {
            "warning: "
        } else {
            "ok: "
        })?;
        match *self {
            Self::Convention { convention, confidence, curl_gl, curl_dx } => write!(
                f,
                "convention {}, confidence {:.0}% (mean |curl| {curl_gl:.4} read as OpenGL, {curl_dx:.4} as DirectX)",
                convention_name(convention),
                confidence * 100.0
            ),
            Self::ConventionUnclear { curl_gl, curl_dx } => write!(
                f,
                "convention unclear: the relief gives no evidence (mean |curl| {curl_gl:.4} read as OpenGL, {curl_dx:.4} as DirectX)"
            ),
            Self::Normalisation { mean_length, within } if self.is_problem() => write!(
                f,
                "not normalised: mean |n| {mean_length:.3}, {:.1}% of texels within 5% of unit length (renormalise before saving)",
                within * 100.0
            ),
            Self::Normalisation { mean_length, within } => write!(
                f,
                "normalised: mean |n| {mean_length:.3}, {:.1}% of texels within 5% of unit length",
                within * 100.0
            ),
            Self::Encoding { srgb: true, flat_rgb: [r, g, b], error_linear, error_srgb } => write!(
                f,
                "stored sRGB-encoded: flat texels read ({r}, {g}, {b}) instead of (128, 128, 255); vectors are unit only after an sRGB decode (mean length error {error_srgb:.3} vs {error_linear:.3}): re-save as linear data"
            ),
            Self::Encoding { srgb: false, flat_rgb: [r, g, b], error_linear, .. } => write!(
                f,
                "stored as linear data: flat texels read ({r}, {g}, {b}), mean length error {error_linear:.3}"
            ),
            Self::TwoChannel => f.write_str(
                "two-channel map (blue empty): read it with z reconstructed from x and y (NormalEncoding::Xy)",
            ),
            Self::TaggedSrgb => f.write_str(
                "texture is tagged sRGB: sampling would decode it and bend the normals; load it as linear data",
            ),
            Self::Grey => f.write_str("red, green and blue are equal: this is grey data (a height map?), not a normal map"),
            Self::HeightRange { min, max, levels } if self.is_problem() => write!(
                f,
                "heights span only {min:.3}–{max:.3} ({:.0}% of the range, {levels} distinct levels): stretch to [0, 1] and lower the height scale to match",
                (max - min) * 100.0
            ),
            Self::HeightRange { min, max, levels } => write!(
                f,
                "heights span {min:.3}–{max:.3} ({:.0}% of the range, {levels} distinct levels)",
                (max - min) * 100.0
            ),
            Self::ColourHeight => f.write_str("colour image used as a height map: only its red channel is read"),
            Self::LooksLikeNormalMap => f.write_str(
                "texels look like a tangent-space normal map (blue high, red and green around half), not heights",
            ),
            Self::Tilt(t) => write!(f, "{t}"),
            Self::ColourPhoto => f.write_str(
                "looks like a colour photo (albedo), not a normal or height map: a bake would read its red channel as heights",
            ),
            Self::NonFinite { count } => write!(
                f,
                "{count} values are NaN or infinite (read as 0): the file was written from a broken computation"
            ),
        }
    }
}
