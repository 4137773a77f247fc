//! How `kdrt animate` moves its mesh from frame to frame.

use glam::{Quat, Vec3};
use kdrt::rng::SplitMix64;

/// A turn of the rotating mesh per this many frames.
const FRAMES_PER_TURN: f32 = 64.0;
/// How far a perturbed vertex moves at most, as a fraction of the mesh's bounding diagonal.
const PERTURB_RELATIVE: f32 = 2e-3;
/// The seed of frame 0's perturbation (frame `f` uses this plus `f`).
const PERTURB_SEED: u64 = 0x5eed_f4a3;

/// The motions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Motion {
    /// The mesh turns about the vertical axis through its centre, a turn in 64 frames.
    Rotate,
    /// Every vertex moves by a random offset of up to 0.2% of the mesh's diagonal, anew each
    /// frame (the mesh stays where it is, its triangles change shape).
    Perturb,
}

/// A mesh's rest positions and what a motion needs of them.
pub struct Animated {
    rest: Vec<[f32; 3]>,
    centre: Vec3,
    diagonal: f32,
}

impl Animated {
    /// The mesh at rest, `positions` within the box `min`..`max`.
    pub fn new(positions: Vec<[f32; 3]>, (min, max): (Vec3, Vec3)) -> Self {
        Animated { rest: positions, centre: (min + max) / 2.0, diagonal: (max - min).length() }
    }

    /// Writes frame `frame`'s positions of `motion`, three floats a vertex, to the start of
    /// `out` (which holds at least three floats a vertex).
    pub fn write_frame(&self, motion: Motion, frame: usize, out: &mut [f32]) {
        let out = &mut out[..3 * self.rest.len()];
        match motion {
            Motion::Rotate => {
                let angle = std::f32::consts::TAU * frame as f32 / FRAMES_PER_TURN;
                let turn = Quat::from_rotation_y(angle);
                for (p, o) in self.rest.iter().zip(out.chunks_exact_mut(3)) {
                    let moved = self.centre + turn * (Vec3::from(*p) - self.centre);
                    o.copy_from_slice(&moved.to_array());
                }
            }
            Motion::Perturb => {
                let mut rng = SplitMix64::new(PERTURB_SEED + frame as u64);
                let reach = PERTURB_RELATIVE * self.diagonal;
                for (p, o) in self.rest.iter().zip(out.chunks_exact_mut(3)) {
                    for (axis, value) in o.iter_mut().enumerate() {
                        *value = p[axis] + reach * rng.next_signed_f32();
                    }
                }
            }
        }
    }
}
