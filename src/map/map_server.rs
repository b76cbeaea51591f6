//! ROS map_server maps: a YAML file naming a PGM (P5 or P2, 8 or 16 bit) or PNG image.
//!
//! Semantics follow map_server (ROS 1 and Nav2): a pixel's shade `s` in [0, 1] is its grey
//! value (the mean of the colour channels) divided by the image's maximum; the occupancy is
//! `p = 1 - s` (`p = s` when `negate` is set). Modes:
//! - `trinary` (default): occupied if `p > occupied_thresh`, free if `p < free_thresh`, else
//!   unknown. In an image with an alpha channel the opacity is averaged into the shade as a
//!   fourth channel, `s = (r + g + b + alpha) / 4` (a grey image counts as three equal
//!   channels), as Nav2's `map_io` does: a transparent white pixel is unknown.
//! - `scale`: as trinary, except that a pixel that is not fully opaque is unknown. map_server
//!   would give an intermediate cost to values between the thresholds; this crate has no
//!   costs and keeps them [`Cell::Unknown`] (an obstacle unless unknown space is allowed).
//! - `raw`: the pixel value `v` (0..255) is the occupancy in percent: `v > 100` is unknown,
//!   otherwise `p = v / 100` is compared with the thresholds as above (`negate` is ignored).
//!
//! Image row 0 is the top of the map: it becomes grid row `height - 1`. `origin` is the pose
//! of the lower-left pixel's corner; a non-zero yaw is not supported and is rejected.

use std::io::Cursor;
use std::path::Path;

use serde_yaml_ng::Value;

use super::{Cell, MapError, MapLimits, OccupancyGrid};

/// The `mode` of a ROS map YAML.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RosMapMode {
    /// Free / occupied / unknown by thresholds (the default).
    Trinary,
    /// Thresholds, and transparent pixels unknown.
    Scale,
    /// Pixel values are occupancy percentages; above 100 is unknown.
    Raw,
}

/// The parsed fields of a ROS map YAML file.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapMeta {
    /// The image file, as written in the YAML (relative to the YAML's directory).
    pub image: String,
    /// Metres per cell.
    pub resolution_m: f64,
    /// `[x_m, y_m, yaw_rad]` of the lower-left corner.
    pub origin: [f64; 3],
    /// Whether black means free.
    pub negate: bool,
    /// Occupancy above which a cell is occupied, in [0, 1].
    pub occupied_thresh: f64,
    /// Occupancy below which a cell is free, in [0, 1].
    pub free_thresh: f64,
    /// The interpretation mode.
    pub mode: RosMapMode,
}

const KEYS: [&str; 7] = [
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
];

fn number(file: &str, field: &str, v: &Value) -> Result<f64, MapError> {
    match v {
        Value::Number(n) => n
            .as_f64()
            .ok_or_else(|| MapError::invalid(file, field, format!("{n:?}"), "not a number")),
        other => Err(MapError::invalid(
            file,
            field,
            yaml_text(other),
            "expected a number",
        )),
    }
}

/// A YAML value as one line of text (flow style, as JSON) for error messages.
fn yaml_text(v: &Value) -> String {
    if let Value::String(s) = v {
        return s.clone();
    }
    // Flow (JSON) style keeps block values on one line.
    serde_json::to_string(v)
        .or_else(|_| serde_yaml_ng::to_string(v).map(|s| s.trim().to_string()))
        .unwrap_or_else(|_| format!("{v:?}"))
}

impl RosMapMeta {
    /// Parses and validates the YAML text; `file` names it in errors. Unknown keys are errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, MapError> {
        // A UTF-8 byte order mark (editors on Windows write one) is not part of the YAML.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let doc: Value = serde_yaml_ng::from_str(text)
            .map_err(|e| MapError::invalid(file, "yaml", e.to_string(), "not valid YAML"))?;
        let Value::Mapping(map) = doc else {
            return Err(MapError::invalid(
                file,
                "yaml",
                yaml_text(&doc),
                "expected a mapping of map_server keys",
            ));
        };
        for (k, _) in &map {
            let key = k.as_str().unwrap_or("");
            if !KEYS.contains(&key) {
                return Err(MapError::invalid(
                    file,
                    &yaml_text(k),
                    "(unknown key)",
                    &format!("unknown key; expected one of {}", KEYS.join(", ")),
                ));
            }
        }
        let get = |key: &str| -> Result<&Value, MapError> {
            map.get(key)
                .ok_or_else(|| MapError::invalid(file, key, "(missing)", "required field"))
        };
        let image = match get("image")? {
            Value::String(s) if !s.trim().is_empty() => s.trim().to_string(),
            other => {
                return Err(MapError::invalid(
                    file,
                    "image",
                    yaml_text(other),
                    "expected the image file name",
                ));
            }
        };
        let resolution_m = number(file, "resolution", get("resolution")?)?;
        OccupancyGrid::check_resolution(file, "resolution", resolution_m)?;
        let origin = match get("origin")? {
            Value::Sequence(s) if s.len() == 3 => {
                let mut o = [0.0; 3];
                for (i, v) in s.iter().enumerate() {
                    o[i] = number(file, &format!("origin[{i}]"), v)?;
                    if !o[i].is_finite() {
                        return Err(MapError::invalid(
                            file,
                            &format!("origin[{i}]"),
                            o[i],
                            "must be finite",
                        ));
                    }
                }
                o
            }
            other => {
                return Err(MapError::invalid(
                    file,
                    "origin",
                    yaml_text(other),
                    "expected [x, y, yaw]",
                ));
            }
        };
        if origin[2] != 0.0 {
            return Err(MapError::invalid(
                file,
                "origin[2]",
                origin[2],
                "a rotated map (non-zero origin yaw) is not supported",
            ));
        }
        let negate = match get("negate")? {
            Value::Bool(b) => *b,
            Value::Number(n) if n.as_i64() == Some(0) => false,
            Value::Number(n) if n.as_i64() == Some(1) => true,
            other => {
                return Err(MapError::invalid(
                    file,
                    "negate",
                    yaml_text(other),
                    "expected 0, 1, true or false",
                ));
            }
        };
        let occupied_thresh = number(file, "occupied_thresh", get("occupied_thresh")?)?;
        let free_thresh = number(file, "free_thresh", get("free_thresh")?)?;
        for (k, v) in [
            ("occupied_thresh", occupied_thresh),
            ("free_thresh", free_thresh),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(MapError::invalid(file, k, v, "must lie in [0, 1]"));
            }
        }
        if free_thresh >= occupied_thresh {
            return Err(MapError::invalid(
                file,
                "free_thresh",
                free_thresh,
                &format!("must be below occupied_thresh = {occupied_thresh}"),
            ));
        }
        let mode = match map.get("mode") {
            None => RosMapMode::Trinary,
            Some(Value::String(s)) => match s.as_str() {
                "trinary" => RosMapMode::Trinary,
                "scale" => RosMapMode::Scale,
                "raw" => RosMapMode::Raw,
                other => {
                    return Err(MapError::invalid(
                        file,
                        "mode",
                        other,
                        "unsupported mode; expected trinary, scale or raw",
                    ));
                }
            },
            Some(other) => {
                return Err(MapError::invalid(
                    file,
                    "mode",
                    yaml_text(other),
                    "expected trinary, scale or raw",
                ));
            }
        };
        Ok(RosMapMeta {
            image,
            resolution_m,
            origin,
            negate,
            occupied_thresh,
            free_thresh,
            mode,
        })
    }

    fn classify(&self, gray: f64, max: f64, opaque: bool) -> Cell {
        let p = match self.mode {
            RosMapMode::Raw => {
                let v = (gray * 255.0 / max).round();
                if v > 100.0 {
                    return Cell::Unknown;
                }
                v / 100.0
            }
            RosMapMode::Trinary | RosMapMode::Scale => {
                if self.mode == RosMapMode::Scale && !opaque {
                    return Cell::Unknown;
                }
                let s = gray / max;
                if self.negate { s } else { 1.0 - s }
            }
        };
        if p > self.occupied_thresh {
            Cell::Occupied
        } else if p < self.free_thresh {
            Cell::Free
        } else {
            Cell::Unknown
        }
    }
}

/// A decoded grey image: row 0 at the top, values in `0..=max`, optional opacity.
struct GrayImage {
    width: usize,
    height: usize,
    max: f64,
    gray: Vec<f32>,
    opaque: Option<Vec<bool>>,
}

/// Loads a ROS map_server map: the YAML at `yaml_path` and the image it names (relative to
/// the YAML's directory). Returns the grid and the parsed YAML fields.
///
/// Errors: unreadable files, invalid fields (see [`RosMapMeta::parse`]), an unsupported,
/// truncated or malformed image, a map beyond the size limit.
pub fn load_ros_map(yaml_path: &Path) -> Result<(OccupancyGrid, RosMapMeta), MapError> {
    load_ros_map_with(yaml_path, &MapLimits::default())
}

/// [`load_ros_map`] with other size limits: an image whose header gives more cells than
/// `limits` allow is refused before its pixels are decoded.
pub fn load_ros_map_with(
    yaml_path: &Path,
    limits: &MapLimits,
) -> Result<(OccupancyGrid, RosMapMeta), MapError> {
    let file = yaml_path.display().to_string();
    let text = super::read_map_text(yaml_path, 1 << 20)?;
    let meta = RosMapMeta::parse(&text, &file)?;
    let image_path = yaml_path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(&meta.image);
    // 8 bytes per cell covers every supported encoding (16-bit RGBA PNG, ASCII PGM samples);
    // the slack covers headers, comments and compression overhead.
    let max_bytes = (limits.max_cells as u64)
        .saturating_mul(8)
        .saturating_add(1 << 20);
    let bytes = super::read_map_bytes(&image_path, max_bytes)?;
    let grid = grid_from_image_bytes(&bytes, &image_path.display().to_string(), &meta, limits)?;
    Ok((grid, meta))
}

/// Builds a grid from the bytes of a PGM or PNG image (detected by its signature) and the
/// YAML fields. `file` names the image in errors.
pub(crate) fn grid_from_image_bytes(
    bytes: &[u8],
    file: &str,
    meta: &RosMapMeta,
    limits: &MapLimits,
) -> Result<OccupancyGrid, MapError> {
    let img = if bytes.starts_with(b"\x89PNG") {
        decode_png(bytes, file, limits, meta.mode == RosMapMode::Trinary)?
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        decode_pgm(bytes, file, limits)?
    } else {
        return Err(MapError::image(
            file,
            "unsupported image format (expected a binary or ASCII PGM, P5/P2, or a PNG)",
        ));
    };
    let mut cells = vec![Cell::Unknown; img.width * img.height];
    for img_row in 0..img.height {
        let grid_row = img.height - 1 - img_row;
        for col in 0..img.width {
            let i = img_row * img.width + col;
            let opaque = img.opaque.as_ref().is_none_or(|o| o[i]);
            cells[grid_row * img.width + col] = meta.classify(img.gray[i] as f64, img.max, opaque);
        }
    }
    OccupancyGrid::from_checked_cells(
        img.width,
        img.height,
        meta.resolution_m,
        [meta.origin[0], meta.origin[1]],
        cells,
    )
}

/// Parses a PGM image (P5 binary or P2 ASCII; maxval up to 65535) into its width, height,
/// maxval and samples (row 0 at the top). `file` names it in errors.
pub fn parse_pgm(bytes: &[u8], file: &str) -> Result<(usize, usize, u16, Vec<u16>), MapError> {
    parse_pgm_limited(bytes, file, &MapLimits::default())
}

type PgmSamples = (usize, usize, u16, Vec<u16>);

fn parse_pgm_limited(bytes: &[u8], file: &str, limits: &MapLimits) -> Result<PgmSamples, MapError> {
    let binary = match bytes.get(0..2) {
        Some(b"P5") => true,
        Some(b"P2") => false,
        _ => return Err(MapError::image(file, "not a PGM (magic number P5 or P2)")),
    };
    let mut pos = 2;
    let mut header = [0usize; 3];
    for (k, slot) in header.iter_mut().enumerate() {
        let name = ["width", "height", "maxval"][k];
        // Skip whitespace and comments.
        loop {
            match bytes.get(pos) {
                Some(b) if b.is_ascii_whitespace() => pos += 1,
                Some(b'#') => {
                    while let Some(&b) = bytes.get(pos) {
                        pos += 1;
                        if b == b'\n' || b == b'\r' {
                            break;
                        }
                    }
                }
                _ => break,
            }
        }
        let start = pos;
        while bytes.get(pos).is_some_and(|b| b.is_ascii_digit()) {
            pos += 1;
        }
        if start == pos {
            return Err(MapError::image(
                file,
                format!("PGM header: missing or malformed {name}"),
            ));
        }
        let text = std::str::from_utf8(&bytes[start..pos]).unwrap_or("");
        *slot = text
            .parse()
            .map_err(|_| MapError::image(file, format!("PGM header: {name} {text} too large")))?;
    }
    let [width, height, maxval] = header;
    if !(1..=65535).contains(&maxval) {
        return Err(MapError::image(
            file,
            format!("PGM maxval {maxval} outside 1..=65535"),
        ));
    }
    limits.check(file, width, height)?;
    if !bytes.get(pos).is_some_and(|b| b.is_ascii_whitespace()) {
        return Err(MapError::image(
            file,
            "PGM header: maxval not followed by whitespace",
        ));
    }
    pos += 1;
    let n = width * height;
    // At most one sample per byte of the file, whatever the header claims.
    let mut samples = Vec::with_capacity(n.min(bytes.len()));
    if binary {
        let bps = if maxval < 256 { 1 } else { 2 };
        let data = &bytes[pos..];
        if data.len() < n * bps {
            return Err(MapError::image(
                file,
                format!(
                    "truncated PGM: header says {width} x {height} x {bps} bytes = {}, file has {}",
                    n * bps,
                    data.len()
                ),
            ));
        }
        if data.len() > n * bps {
            return Err(MapError::image(
                file,
                format!(
                    "PGM data is longer than its header's {width} x {height} x {bps} bytes: {} extra bytes",
                    data.len() - n * bps
                ),
            ));
        }
        for i in 0..n {
            let v = if bps == 1 {
                data[i] as u16
            } else {
                u16::from_be_bytes([data[2 * i], data[2 * i + 1]])
            };
            samples.push(v);
        }
    } else {
        let text = std::str::from_utf8(&bytes[pos..])
            .map_err(|_| MapError::image(file, "ASCII PGM (P2) data is not text"))?;
        for tok in text.split_ascii_whitespace() {
            if samples.len() == n {
                return Err(MapError::image(
                    file,
                    format!("P2 PGM has more samples than its header's {width} x {height}"),
                ));
            }
            let v: u16 = tok.parse().map_err(|_| {
                MapError::image(file, format!("P2 PGM sample {tok:?} is not a number"))
            })?;
            samples.push(v);
        }
        if samples.len() < n {
            return Err(MapError::image(
                file,
                format!(
                    "truncated P2 PGM: header says {width} x {height} = {n} samples, file has {}",
                    samples.len()
                ),
            ));
        }
    }
    if let Some(v) = samples.iter().find(|&&v| v as usize > maxval) {
        return Err(MapError::image(
            file,
            format!("PGM sample {v} exceeds the header's maxval {maxval}"),
        ));
    }
    Ok((width, height, maxval as u16, samples))
}

fn decode_pgm(bytes: &[u8], file: &str, limits: &MapLimits) -> Result<GrayImage, MapError> {
    let (width, height, maxval, samples) = parse_pgm_limited(bytes, file, limits)?;
    Ok(GrayImage {
        width,
        height,
        max: maxval as f64,
        gray: samples.into_iter().map(|v| v as f32).collect(),
        opaque: None,
    })
}

/// Decodes a PNG into grey values. With `average_alpha` (trinary mode) an image with an alpha
/// channel has its opacity averaged into the grey value as a fourth channel, as Nav2's
/// `map_io` does (a grey image counts as three equal colour channels there): a transparent
/// white pixel is `(3 * 255 + 0) / 4`, unknown at the default thresholds.
fn decode_png(
    bytes: &[u8],
    file: &str,
    limits: &MapLimits,
    average_alpha: bool,
) -> Result<GrayImage, MapError> {
    let err = |e: png::DecodingError| MapError::image(file, format!("PNG: {e}"));
    let mut decoder = png::Decoder::new(Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(err)?;
    {
        let info = reader.info();
        limits.check(file, info.width as usize, info.height as usize)?;
    }
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| MapError::image(file, "PNG too large to decode"))?;
    let mut buf = vec![0u8; size];
    let out = reader.next_frame(&mut buf).map_err(err)?;
    let (width, height) = (out.width as usize, out.height as usize);
    let channels = out.color_type.samples();
    let two = out.bit_depth == png::BitDepth::Sixteen;
    let bps = if two { 2 } else { 1 };
    let max = if two { 65535.0 } else { 255.0 };
    let (color_channels, has_alpha) = match out.color_type {
        png::ColorType::Grayscale => (1, false),
        png::ColorType::GrayscaleAlpha => (1, true),
        png::ColorType::Rgb => (3, false),
        png::ColorType::Rgba => (3, true),
        png::ColorType::Indexed => {
            return Err(MapError::image(file, "PNG palette was not expanded"));
        }
    };
    if out.line_size < width * channels * bps {
        return Err(MapError::image(
            file,
            "PNG line size disagrees with its width",
        ));
    }
    let mut gray = Vec::with_capacity(width * height);
    let mut opaque = has_alpha.then(|| Vec::with_capacity(width * height));
    for row in 0..height {
        let line = &buf[row * out.line_size..row * out.line_size + width * channels * bps];
        for col in 0..width {
            let px = &line[col * channels * bps..(col + 1) * channels * bps];
            let sample = |k: usize| -> f64 {
                if two {
                    u16::from_be_bytes([px[2 * k], px[2 * k + 1]]) as f64
                } else {
                    px[k] as f64
                }
            };
            let mut g = (0..color_channels).map(sample).sum::<f64>() / color_channels as f64;
            if has_alpha && average_alpha {
                g = (3.0 * g + sample(channels - 1)) / 4.0;
            }
            gray.push(g as f32);
            if let Some(o) = opaque.as_mut() {
                o.push(sample(channels - 1) >= max);
            }
        }
    }
    Ok(GrayImage {
        width,
        height,
        max,
        gray,
        opaque,
    })
}

/// Writes `grid` as a ROS map: `yaml_path` and, next to it, the binary PGM `image_name`
/// (free 254, occupied 0, unknown 205; trinary, thresholds 0.65 / 0.25, origin yaw 0).
pub fn write_ros_map(
    grid: &OccupancyGrid,
    yaml_path: &Path,
    image_name: &str,
) -> Result<(), MapError> {
    let mut pgm = format!("P5\n{} {}\n255\n", grid.width(), grid.height()).into_bytes();
    for img_row in 0..grid.height() {
        let row = grid.height() - 1 - img_row;
        for col in 0..grid.width() {
            pgm.push(match grid.cells()[row * grid.width() + col] {
                Cell::Free => 254,
                Cell::Occupied => 0,
                Cell::Unknown => 205,
            });
        }
    }
    let dir = yaml_path.parent().unwrap_or_else(|| Path::new("."));
    let image_path = dir.join(image_name);
    std::fs::write(&image_path, pgm).map_err(|e| MapError::io(&image_path, &e))?;
    let o = grid.origin_m();
    let yaml = format!(
        "image: {image_name}\nmode: trinary\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.25\n",
        grid.resolution_m(),
        o[0],
        o[1]
    );
    std::fs::write(yaml_path, yaml).map_err(|e| MapError::io(yaml_path, &e))
}
