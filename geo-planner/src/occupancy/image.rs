//! Occupancy images: PGM (P2 text and P5 binary, 8 or 16 bits) parsed here, since the
//! format is a short header and the samples; PNG through the `png` crate (image-rs's
//! decoder, without the rest of `image`).

use super::OccupancyError;
use std::path::Path;

/// A decoded image: one 8-bit shade per pixel (colour channels averaged, as map_server
/// does), row 0 at the top, and alpha when the file has it.
#[derive(Debug, Clone, PartialEq)]
pub struct Shades {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `width * height` shades, row-major from the top row.
    pub shade: Vec<u8>,
    /// Alpha per pixel (255 = opaque) if the image has an alpha channel.
    pub alpha: Option<Vec<u8>>,
}

/// Decodes a PGM or PNG file (told apart by its magic bytes).
pub fn decode(file: &Path, bytes: &[u8]) -> Result<Shades, OccupancyError> {
    let bad = |m: String| OccupancyError::Image { file: file.to_path_buf(), message: m };
    if bytes.starts_with(b"\x89PNG") {
        decode_png(bytes).map_err(bad)
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        decode_pgm(bytes).map_err(bad)
    } else {
        Err(bad("neither a PGM (P2/P5) nor a PNG file (unknown magic bytes)".into()))
    }
}

/// Largest image accepted, so that a corrupt header cannot ask for terabytes.
const MAX_PIXELS: usize = 1 << 28;

fn decode_pgm(bytes: &[u8]) -> Result<Shades, String> {
    let binary = bytes[1] == b'5';
    let mut pos = 2;
    let mut header = [0usize; 3];
    for (k, slot) in header.iter_mut().enumerate() {
        // Whitespace and `#` comments separate the header numbers.
        loop {
            match bytes.get(pos) {
                Some(b'#') => {
                    while bytes.get(pos).is_some_and(|&c| c != b'\n') {
                        pos += 1;
                    }
                }
                Some(c) if c.is_ascii_whitespace() => pos += 1,
                _ => break,
            }
        }
        let start = pos;
        while bytes.get(pos).is_some_and(u8::is_ascii_digit) {
            pos += 1;
        }
        let name = ["width", "height", "maxval"][k];
        *slot = std::str::from_utf8(&bytes[start..pos])
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| format!("PGM header: {name} missing or not a number at byte {start}"))?;
    }
    let [width, height, maxval] = header;
    if width == 0 || height == 0 || width.saturating_mul(height) > MAX_PIXELS {
        return Err(format!("PGM size {width} x {height} is empty or too large"));
    }
    if maxval == 0 || maxval > 65535 {
        return Err(format!("PGM maxval {maxval} outside 1..=65535"));
    }
    let n = width * height;
    let scale = |v: usize| ((v.min(maxval) * 255 + maxval / 2) / maxval) as u8;
    let shade: Vec<u8> = if binary {
        // Exactly one whitespace byte ends the header of a binary PGM.
        pos += 1;
        let wide = maxval > 255;
        let need = if wide { 2 * n } else { n };
        let data = bytes.get(pos..pos + need).ok_or_else(|| {
            format!(
                "PGM data: {} bytes, {need} needed for {width} x {height}",
                bytes.len().saturating_sub(pos)
            )
        })?;
        if wide {
            data.chunks_exact(2).map(|c| scale(u16::from_be_bytes([c[0], c[1]]) as usize)).collect()
        } else {
            data.iter().map(|&v| scale(v as usize)).collect()
        }
    } else {
        let text = std::str::from_utf8(&bytes[pos..]).map_err(|_| "P2 data is not text".to_string())?;
        let vals: Result<Vec<u8>, String> = text
            .split_ascii_whitespace()
            .take(n)
            .enumerate()
            .map(|(i, t)| {
                t.parse::<usize>().map(scale).map_err(|_| format!("P2 sample {i} {t:?} is not a number"))
            })
            .collect();
        let vals = vals?;
        if vals.len() < n {
            return Err(format!("P2 data: {} samples, {n} needed for {width} x {height}", vals.len()));
        }
        vals
    };
    Ok(Shades { width, height, shade, alpha: None })
}

fn decode_png(bytes: &[u8]) -> Result<Shades, String> {
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes));
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().map_err(|e| format!("PNG: {e}"))?;
    let (w, h) = {
        let info = reader.info();
        (info.width as usize, info.height as usize)
    };
    if w == 0 || h == 0 || w.saturating_mul(h) > MAX_PIXELS {
        return Err(format!("PNG size {w} x {h} is empty or too large"));
    }
    let size = reader.output_buffer_size().ok_or("PNG: image too large")?;
    let mut buf = vec![0; size];
    let frame = reader.next_frame(&mut buf).map_err(|e| format!("PNG: {e}"))?;
    let (colour, alpha) = match frame.color_type {
        png::ColorType::Grayscale => (1, false),
        png::ColorType::GrayscaleAlpha => (1, true),
        png::ColorType::Rgb => (3, false),
        png::ColorType::Rgba => (3, true),
        png::ColorType::Indexed => return Err("PNG: palette not expanded".into()),
    };
    let step = colour + usize::from(alpha);
    let data = &buf[..frame.buffer_size()];
    let mut shade = Vec::with_capacity(w * h);
    let mut alphas = Vec::with_capacity(if alpha { w * h } else { 0 });
    for row in data.chunks_exact(frame.line_size).take(h) {
        for px in row.chunks_exact(step).take(w) {
            let sum: usize = px[..colour].iter().map(|&v| v as usize).sum();
            shade.push((sum / colour) as u8);
            if alpha {
                alphas.push(px[colour]);
            }
        }
    }
    if shade.len() != w * h {
        return Err("PNG: truncated pixel data".into());
    }
    Ok(Shades { width: w, height: h, shade, alpha: alpha.then_some(alphas) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pgm_p2_and_p5_agree() {
        let p2 = b"P2\n# a comment\n3 2\n255\n0 128 255\n255 0 10\n";
        let mut p5 = b"P5 3 2 255\n".to_vec();
        p5.extend([0, 128, 255, 255, 0, 10]);
        let a = decode(Path::new("a.pgm"), p2).unwrap();
        let b = decode(Path::new("b.pgm"), &p5).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.shade, vec![0, 128, 255, 255, 0, 10]);
    }

    #[test]
    fn pgm_16_bit_is_scaled() {
        let mut p5 = b"P5 2 1 65535\n".to_vec();
        p5.extend([0xff, 0xff, 0, 0]);
        assert_eq!(decode(Path::new("w.pgm"), &p5).unwrap().shade, vec![255, 0]);
    }

    #[test]
    fn truncated_pgm_is_an_error() {
        let e = decode(Path::new("t.pgm"), b"P5 4 4 255\n\0\0").unwrap_err();
        assert!(e.to_string().contains("t.pgm") && e.to_string().contains("16 needed"), "{e}");
    }
}
