//! Decoding files into [`Texture`]s, with limits so a hostile or broken file is an error
//! rather than an out-of-memory abort.

use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageFormat, ImageReader, Limits};

use super::{ColorSpace, ImageFault, Texels, Texture, TextureError, TextureRole};

/// The largest width or height relief decodes (the common GPU limit).
pub const MAX_DIMENSION: u32 = 16384;
/// The most memory one decode may take: a 16384² RGBA8 image is exactly 1 GiB, so this admits
/// any 8-bit image within [`MAX_DIMENSION`] and refuses a 16-bit or float one of that size.
pub const MAX_DECODED_BYTES: u64 = 1 << 30;

impl Texture {
    /// Decodes an image file (PNG, JPEG, TGA, HDR, EXR; 8- or 16-bit; grey, grey+alpha, RGB or
    /// RGBA) keeping its precision. Grey is widened to `(l, l, l, a)`.
    pub fn load(path: &Path, color_space: ColorSpace) -> Result<Self, TextureError> {
        let (img, shown) = decode_file(path)?;
        Self::from_image(img, shown, color_space)
    }

    /// Wraps a decoded image, widening it to RGBA at its own precision.
    pub fn from_image(
        img: DynamicImage,
        name: impl Into<String>,
        color_space: ColorSpace,
    ) -> Result<Self, TextureError> {
        let (w, h) = (img.width(), img.height());
        let texels = match img {
            DynamicImage::ImageLuma8(_)
            | DynamicImage::ImageLumaA8(_)
            | DynamicImage::ImageRgb8(_)
            | DynamicImage::ImageRgba8(_) => Texels::Rgba8(img.into_rgba8().into_raw()),
            DynamicImage::ImageLuma16(_)
            | DynamicImage::ImageLumaA16(_)
            | DynamicImage::ImageRgb16(_)
            | DynamicImage::ImageRgba16(_) => Texels::Rgba16(img.into_rgba16().into_raw()),
            DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => {
                Texels::RgbaF32(img.into_rgba32f().into_raw())
            }
            other => Texels::RgbaF32(other.into_rgba32f().into_raw()),
        };
        Self::from_texels(name, w, h, texels, color_space)
    }

    /// Loads a file in the colour space its role demands: albedo as sRGB, everything else
    /// linear. Floating-point files hold linear values whatever their role.
    pub fn load_for(path: &Path, role: TextureRole) -> Result<Self, TextureError> {
        let mut t = Self::load(path, role.color_space())?;
        if matches!(t.texels, Texels::RgbaF32(_)) {
            t.color_space = ColorSpace::Linear;
        }
        Ok(t)
    }
}

/// Reads and decodes `path` under the size limits; returns the image and the path as shown in
/// messages.
pub fn decode_file(path: &Path) -> Result<(DynamicImage, String), TextureError> {
    let (img, shown, ()) = decode_file_admitted(path, |header| {
        let bytes = header.file_bytes + header.decoded_bytes() + header.rgba_bytes();
        crate::budget::run()
            .check(bytes, || format!("decoding {}", header.describe()))
            .map_err(TextureError::from)
    })?;
    Ok((img, shown))
}

/// What an image file's header says, before anything is decoded.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageHeader {
    /// The path as shown in messages.
    pub shown: String,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The file's channels and precision.
    pub color: image::ColorType,
    /// The encoded file's size, held while it is decoded.
    pub file_bytes: u64,
}

impl ImageHeader {
    /// The number of pixels: width × height.
    pub fn texels(&self) -> u64 {
        self.width as u64 * self.height as u64
    }

    /// Bytes of the decoded image at the file's own channels and precision.
    pub fn decoded_bytes(&self) -> u64 {
        self.texels() * self.color.bytes_per_pixel() as u64
    }

    /// Bytes of the same image widened to RGBA at its precision, as a [`Texture`] holds it.
    pub fn rgba_bytes(&self) -> u64 {
        let per_channel = self.color.bytes_per_pixel() as u64 / self.color.channel_count() as u64;
        self.texels() * 4 * per_channel
    }

    /// `"NAME" (W×H, COLOUR)` for messages.
    pub fn describe(&self) -> String {
        format!(
            "{:?} ({}×{}, {:?})",
            self.shown, self.width, self.height, self.color
        )
    }
}

/// [`decode_file`] that asks `admit` first, with the header alone read: the place to charge
/// the budget for what the caller will hold, or refuse. `admit`'s value is handed back.
pub fn decode_file_admitted<T>(
    path: &Path,
    admit: impl FnOnce(&ImageHeader) -> Result<T, TextureError>,
) -> Result<(DynamicImage, String, T), TextureError> {
    let shown = path.display().to_string();
    let bytes = crate::files::read_input(path).map_err(|source| TextureError::Io {
        path: shown.clone(),
        source,
    })?;
    let (img, admitted) = decode_limited(&bytes, path, &shown, admit)?;
    Ok((img, shown, admitted))
}

/// Width and height from the file's header alone, without decoding it.
pub fn dimensions(path: &Path) -> Result<(u32, u32), TextureError> {
    let shown = path.display().to_string();
    let io = |source| TextureError::Io {
        path: shown.clone(),
        source,
    };
    let file = crate::files::InputFile::open(path).map_err(io)?.into_file();
    let mut r = ImageReader::new(std::io::BufReader::new(file));
    if let Ok(format) = ImageFormat::from_path(path) {
        r.set_format(format);
    }
    let mut r = r.with_guessed_format().map_err(io)?;
    r.no_limits();
    r.into_dimensions().map_err(|source| TextureError::Decode {
        path: shown,
        source: source.into(),
    })
}

/// Why an image's header alone rules it out.
#[derive(Debug)]
pub(crate) enum HeaderFault {
    Image(image::ImageError),
    Empty { width: u32, height: u32 },
    TooLarge { width: u32, height: u32 },
    TooManyBytes { width: u32, height: u32, bytes: u64 },
    Incomplete(&'static str),
}

/// Checks what can be known before decoding: the size in pixels and the bytes the decode
/// would take (from the header; decoding allocates nothing yet), and, for formats whose
/// decoders pad missing data silently (JPEG), that the stream is complete. `max_dim` and
/// `max_bytes` are the limits; returns the header's width and height, the bytes needed and the
/// colour type.
pub(crate) fn check_header(
    reader: ImageReader<Cursor<&[u8]>>,
    bytes: &[u8],
    max_dim: u32,
    max_bytes: u64,
) -> Result<(u32, u32, u64, image::ColorType), HeaderFault> {
    let format = reader.format();
    let decoder = reader.into_decoder().map_err(HeaderFault::Image)?;
    let (width, height) = image::ImageDecoder::dimensions(&decoder);
    let color = image::ImageDecoder::color_type(&decoder);
    if width == 0 || height == 0 {
        return Err(HeaderFault::Empty { width, height });
    }
    if width > max_dim || height > max_dim {
        return Err(HeaderFault::TooLarge { width, height });
    }
    // What the decoder would allocate, and at least what relief's RGBA copy of it takes.
    let total = image::ImageDecoder::total_bytes(&decoder).max(width as u64 * height as u64 * 4);
    if total > max_bytes {
        return Err(HeaderFault::TooManyBytes {
            width,
            height,
            bytes: total,
        });
    }
    if format == Some(ImageFormat::Jpeg) {
        super::jpeg::check_complete(bytes).map_err(HeaderFault::Incomplete)?;
    }
    Ok((width, height, total, color))
}

fn decode_limited<T>(
    bytes: &[u8],
    path: &Path,
    shown: &str,
    admit: impl FnOnce(&ImageHeader) -> Result<T, TextureError>,
) -> Result<(DynamicImage, T), TextureError> {
    let reader = |limited: bool| -> Result<ImageReader<Cursor<&[u8]>>, TextureError> {
        let mut r = ImageReader::new(Cursor::new(bytes));
        // TGA has no magic number: the extension is its only name; content wins for the rest.
        if let Ok(format) = ImageFormat::from_path(path) {
            r.set_format(format);
        }
        let mut r = r.with_guessed_format().map_err(|source| TextureError::Io {
            path: shown.to_owned(),
            source,
        })?;
        if r.format().is_none() {
            return Err(TextureError::UnknownFormat {
                path: shown.to_owned(),
            });
        }
        if limited {
            r.limits(limits());
        } else {
            r.no_limits();
        }
        Ok(r)
    };
    let decode_err = |source| TextureError::Decode {
        path: shown.to_owned(),
        source: ImageFault(source),
    };
    let (width, height, needed, color) =
        check_header(reader(false)?, bytes, MAX_DIMENSION, MAX_DECODED_BYTES).map_err(|fault| {
            match fault {
                HeaderFault::Image(e) => decode_err(e),
                HeaderFault::Empty { width, height } => TextureError::Empty {
                    name: shown.to_owned(),
                    width,
                    height,
                },
                HeaderFault::TooLarge { width, height } => too_large(shown, width, height),
                HeaderFault::TooManyBytes {
                    width,
                    height,
                    bytes,
                } => TextureError::TooManyBytes {
                    path: shown.to_owned(),
                    width,
                    height,
                    bytes,
                    max_bytes: MAX_DECODED_BYTES,
                },
                HeaderFault::Incomplete(fault) => TextureError::Incomplete {
                    path: shown.to_owned(),
                    fault,
                },
            }
        })?;
    let admitted = admit(&ImageHeader {
        shown: shown.to_owned(),
        width,
        height,
        color,
        file_bytes: bytes.len() as u64,
    })?;
    let img = reader(true)?.decode().map_err(|e| match e {
        image::ImageError::Limits(_) => TextureError::TooManyBytes {
            path: shown.to_owned(),
            width,
            height,
            bytes: needed,
            max_bytes: MAX_DECODED_BYTES,
        },
        other => decode_err(other),
    })?;
    Ok((img, admitted))
}

fn limits() -> Limits {
    let mut l = Limits::default();
    l.max_image_width = Some(MAX_DIMENSION);
    l.max_image_height = Some(MAX_DIMENSION);
    l.max_alloc = Some(MAX_DECODED_BYTES);
    l
}

fn too_large(path: &str, width: u32, height: u32) -> TextureError {
    TextureError::TooLarge {
        path: path.to_owned(),
        width,
        height,
        max: MAX_DIMENSION,
    }
}
