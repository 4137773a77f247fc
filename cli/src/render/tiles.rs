//! The picture split into tiles traced on a pool of threads, with a progress bar on renders
//! that take more than a second.

use super::SEEN_MASK;
use super::image::Image;
use super::integrator::{Footprint, Integrator, RayCounts};
use crate::workload::{Pinhole, SplitMix64};
use glam::{Vec2, Vec3};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use kdrt::Ray;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Pixels on a side of a tile.
const TILE: u32 = 16;
/// Renders shorter than this show no progress bar.
const QUIET_FOR: Duration = Duration::from_secs(1);
/// The seed of every pixel's random numbers, mixed with its index.
const PIXEL_SEED: u64 = 0x6b64_7274_7069_7865;
/// The reference paper's five samples: the centre and four points around it.
const FIVE_SAMPLES: [[f32; 2]; 5] = [[0.5, 0.5], [0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]];
/// Steps of the 2-D golden-ratio sequence (Roberts' R2), for other sample counts.
const R2_STEP: [f32; 2] = [0.754_877_7, 0.569_840_3];

/// The picture, the rays traced for it and the time the threads spent tracing.
pub struct Traced {
    pub image: Image,
    pub counts: RayCounts,
    /// The sum over tiles of the time each took on its thread.
    pub busy: Duration,
}

/// The sub-pixel position of sample `i` of `n` for a pixel whose random numbers are `rng`'s.
fn sample_position(i: u32, n: u32, rng: &mut SplitMix64) -> Vec2 {
    match n {
        1 => Vec2::splat(0.5),
        5 => Vec2::from(FIVE_SAMPLES[i as usize]),
        _ => {
            // The sequence shifted by one random offset a pixel (Cranley-Patterson rotation).
            let shift = Vec2::new(rng.next_f32(), rng.next_f32());
            (shift + Vec2::from(R2_STEP) * i as f32).fract()
        }
    }
}

/// Traces every pixel of `integrator`'s picture on the threads of `pool`.
pub fn trace(integrator: &Integrator<'_>, pool: &rayon::ThreadPool) -> Result<Traced, String> {
    let settings = integrator.settings;
    let view = &integrator.scene.view;
    let camera = Pinhole::new(view);
    let spread = 2.0 * (view.fov_y_degrees.to_radians() * 0.5).tan() / view.height as f32;
    let tiles: Vec<(u32, u32)> = (0..view.height.div_ceil(TILE))
        .flat_map(|ty| (0..view.width.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE)))
        .collect();
    let bar = ProgressBar::with_draw_target(Some(tiles.len() as u64), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {percent}% of the tiles, {eta} to go").map_err(|e| e.to_string())?,
    );
    let (start, shown) = (Instant::now(), AtomicBool::new(false));
    let tile = |&(x0, y0): &(u32, u32)| {
        let began = Instant::now();
        let (x1, y1) = ((x0 + TILE).min(view.width), (y0 + TILE).min(view.height));
        let mut counts = RayCounts::default();
        let mut pixels = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
        for y in y0..y1 {
            for x in x0..x1 {
                let mut rng = SplitMix64::new(PIXEL_SEED ^ u64::from(y * view.width + x));
                let mut sum = Vec3::ZERO;
                for i in 0..settings.samples_per_pixel {
                    let at = sample_position(i, settings.samples_per_pixel, &mut rng);
                    let ray = Ray { mask: SEEN_MASK, ..camera.ray(x as f32 + at.x, y as f32 + at.y) };
                    counts.primary += 1;
                    sum += integrator.radiance(
                        (&ray, None),
                        Footprint { width: 0.0, spread },
                        (0, false),
                        &mut rng,
                        &mut counts,
                    );
                }
                pixels.push(sum / settings.samples_per_pixel as f32);
            }
        }
        if settings.progress && start.elapsed() > QUIET_FOR && !shown.swap(true, Ordering::Relaxed) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.inc(1);
        ((x0, y0, x1), pixels, counts, began.elapsed())
    };
    let done: Vec<_> = pool.install(|| tiles.par_iter().map(tile).collect());
    bar.finish_and_clear();
    let mut traced =
        Traced { image: Image::new(view.width, view.height), counts: RayCounts::default(), busy: Duration::ZERO };
    for ((x0, y0, x1), pixels, counts, busy) in done {
        let across = (x1 - x0) as usize;
        for (row, line) in pixels.chunks(across).enumerate() {
            let start = (y0 as usize + row) * view.width as usize + x0 as usize;
            traced.image.pixels[start..start + across].copy_from_slice(line);
        }
        traced.counts.add(&counts);
        traced.busy += busy;
    }
    Ok(traced)
}
