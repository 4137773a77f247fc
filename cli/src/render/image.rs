//! The renderer's pictures: linear RGB, written as 8-bit sRGB PNG or as linear Radiance HDR.

use glam::Vec3;
use std::path::Path;

/// A picture in linear RGB, row after row from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Pixels across.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width * height` linear RGB values.
    pub pixels: Vec<Vec3>,
}

/// The sRGB encoding of a linear value in `[0, 1]` (IEC 61966-2-1).
pub fn linear_to_srgb(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }
}

/// The linear value of an sRGB-encoded one in `[0, 1]`.
pub fn srgb_to_linear(x: f32) -> f32 {
    if x <= 0.040_45 { x / 12.92 } else { ((x + 0.055) / 1.055).powf(2.4) }
}

impl Image {
    /// A black picture.
    pub fn new(width: u32, height: u32) -> Self {
        Image { width, height, pixels: vec![Vec3::ZERO; width as usize * height as usize] }
    }

    /// The pixel at column `x`, row `y`.
    pub fn at(&self, x: u32, y: u32) -> Vec3 {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Three sRGB bytes a pixel, values above 1 clipped.
    pub fn srgb8(&self) -> Vec<u8> {
        let byte = |v: f32| (linear_to_srgb(v) * 255.0).round() as u8;
        self.pixels.iter().flat_map(|p| [byte(p.x), byte(p.y), byte(p.z)]).collect()
    }

    /// Writes the picture as an 8-bit sRGB PNG.
    pub fn write_png(&self, path: &Path) -> Result<(), String> {
        let fail = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
        let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
        let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header().map_err(|e| fail(&e))?;
        writer.write_image_data(&self.srgb8()).map_err(|e| fail(&e))
    }

    /// Writes the linear values unclipped as a Radiance HDR (`.hdr`) file.
    pub fn write_hdr(&self, path: &Path) -> Result<(), String> {
        let fail = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
        let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
        let pixels: Vec<image::Rgb<f32>> = self.pixels.iter().map(|p| image::Rgb(p.to_array())).collect();
        image::codecs::hdr::HdrEncoder::new(std::io::BufWriter::new(file))
            .encode(&pixels, self.width as usize, self.height as usize)
            .map_err(|e| fail(&e))
    }

    /// Reads an 8-bit PNG written by [`Image::write_png`] (or any RGB or RGBA PNG) back as
    /// linear RGB.
    pub fn read_png(path: &Path) -> Result<Self, String> {
        let picture = image::open(path).map_err(|e| format!("{}: {e}", path.display()))?.to_rgb8();
        let (width, height) = picture.dimensions();
        let linear = |c: u8| srgb_to_linear(f32::from(c) / 255.0);
        let pixels = picture.pixels().map(|p| Vec3::new(linear(p[0]), linear(p[1]), linear(p[2]))).collect();
        Ok(Image { width, height, pixels })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_every_byte() {
        for byte in 0..=255u8 {
            let linear = srgb_to_linear(f32::from(byte) / 255.0);
            assert_eq!((linear_to_srgb(linear) * 255.0).round() as u8, byte);
        }
    }
}
