//! Textures with mip-maps: a pyramid of box-filtered levels, each half the size of the one
//! below, sampled bilinearly within a level and linearly between the two levels whose texel
//! size brackets the pixel's footprint (trilinear filtering), so a texture seen from far or at
//! a grazing angle averages the texels a pixel covers instead of picking one of them.

use super::image::srgb_to_linear;
use glam::{Vec2, Vec3};
use std::path::Path;

/// How textures are sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filtering {
    /// Bilinear on the full-size level whatever the footprint: aliases where a pixel covers
    /// many texels.
    Bilinear,
    /// Trilinear over the mip-map levels, by the pixel's footprint.
    Trilinear,
}

/// One level of the pyramid.
#[derive(Clone, Debug)]
struct Level {
    width: usize,
    height: usize,
    texels: Vec<Vec3>,
}

impl Level {
    /// The texel at `(x, y)`, wrapping around (textures repeat).
    fn texel(&self, x: i64, y: i64) -> Vec3 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.rem_euclid(self.height as i64) as usize;
        self.texels[y * self.width + x]
    }

    /// Bilinear interpolation at `uv` (`v` up from the bottom row, as OBJ's texture coordinates).
    fn bilinear(&self, uv: Vec2) -> Vec3 {
        let x = uv.x * self.width as f32 - 0.5;
        let y = (1.0 - uv.y) * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.texel(x0, y0).lerp(self.texel(x0 + 1, y0), fx);
        let bottom = self.texel(x0, y0 + 1).lerp(self.texel(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }

    /// The level above: half the size (at least 1), each texel the mean of the 2 x 2 (at an
    /// odd edge, fewer) below it.
    fn halved(&self) -> Level {
        let (width, height) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut texels = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                let (xs, ys) = (2 * x..(2 * x + 2).min(self.width), 2 * y..(2 * y + 2).min(self.height));
                let mut sum = Vec3::ZERO;
                let mut n = 0.0;
                for yy in ys {
                    for xx in xs.clone() {
                        sum += self.texels[yy * self.width + xx];
                        n += 1.0;
                    }
                }
                texels.push(sum / n);
            }
        }
        Level { width, height, texels }
    }
}

/// A texture and its mip-map pyramid, in linear RGB.
#[derive(Clone, Debug)]
pub struct Texture {
    /// Level 0 is the full size; the last is 1 x 1.
    levels: Vec<Level>,
}

impl Texture {
    /// A texture of `width x height` linear texels, row after row from the top; `None` when the
    /// sizes do not match the texels.
    pub fn from_linear(width: usize, height: usize, texels: Vec<Vec3>) -> Option<Self> {
        if width == 0 || height == 0 || texels.len() != width * height {
            return None;
        }
        let mut levels = vec![Level { width, height, texels }];
        while let Some(top) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = top.halved();
            levels.push(next);
        }
        Some(Texture { levels })
    }

    /// Loads an image file (PNG or JPEG) whose values are sRGB-encoded.
    pub fn load(path: &Path) -> Result<Self, String> {
        let picture = image::open(path).map_err(|e| format!("{}: {e}", path.display()))?.to_rgb8();
        let (width, height) = (picture.width() as usize, picture.height() as usize);
        let linear = |c: u8| srgb_to_linear(f32::from(c) / 255.0);
        let texels = picture.pixels().map(|p| Vec3::new(linear(p[0]), linear(p[1]), linear(p[2]))).collect();
        Texture::from_linear(width, height, texels).ok_or_else(|| format!("{}: an empty image", path.display()))
    }

    /// Texels across and down the full-size level.
    pub fn size(&self) -> (usize, usize) {
        (self.levels[0].width, self.levels[0].height)
    }

    /// Levels in the pyramid.
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// The texture's value at `uv` for a pixel whose footprint spans `footprint` texels of the
    /// full-size level.
    pub fn sample(&self, uv: Vec2, footprint: f32, filtering: Filtering) -> Vec3 {
        // A footprint of one texel or less (or NaN) needs no coarser level.
        if filtering == Filtering::Bilinear || footprint.is_nan() || footprint <= 1.0 {
            return self.levels[0].bilinear(uv);
        }
        let top = (self.levels.len() - 1) as f32;
        let lod = footprint.log2().min(top);
        let below = lod.floor();
        let (lower, upper) = (below as usize, (below as usize + 1).min(self.levels.len() - 1));
        self.levels[lower].bilinear(uv).lerp(self.levels[upper].bilinear(uv), lod - below)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker(size: usize) -> Texture {
        let texels =
            (0..size * size).map(|i| if (i % size + i / size).is_multiple_of(2) { Vec3::ONE } else { Vec3::ZERO });
        Texture::from_linear(size, size, texels.collect()).unwrap()
    }

    #[test]
    fn the_pyramid_halves_down_to_one_texel_holding_the_mean() {
        let texture = checker(8);
        assert_eq!(texture.level_count(), 4);
        let top = &texture.levels[3];
        assert_eq!((top.width, top.height), (1, 1));
        assert!((top.texels[0] - Vec3::splat(0.5)).abs().max_element() < 1e-6);
    }

    #[test]
    fn a_wide_footprint_averages_and_a_narrow_one_does_not() {
        let texture = checker(64);
        // The centre of the top-left texel (white); `v` counts from the bottom.
        let uv = Vec2::new(0.5 / 64.0, 1.0 - 0.5 / 64.0);
        assert_eq!(texture.sample(uv, 0.5, Filtering::Trilinear), Vec3::ONE);
        let far = texture.sample(uv, 64.0, Filtering::Trilinear);
        assert!((far - Vec3::splat(0.5)).abs().max_element() < 1e-6, "{far}");
        assert_eq!(texture.sample(uv, 64.0, Filtering::Bilinear), Vec3::ONE);
    }

    #[test]
    fn mismatched_sizes_are_refused() {
        assert!(Texture::from_linear(2, 2, vec![Vec3::ZERO; 3]).is_none());
        assert!(Texture::from_linear(0, 0, Vec::new()).is_none());
    }
}
