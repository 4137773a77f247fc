//! The decoder: the input bytes read as the driver's choices, coordinates and rays.

use kdrt::capi::KDRTRayHit;

/// The input: bytes read front to back, zeros past the end.
pub struct Bytes<'a>(&'a [u8]);

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes(data)
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    pub(super) fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    pub(super) fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub(super) fn pick(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { self.u8() as usize % n }
    }
    /// A coordinate: mostly small, sometimes NaN, infinite, signed zero, tiny or huge.
    pub(super) fn coord(&mut self) -> f32 {
        match self.u8() % 24 {
            0 => f32::NAN,
            1 => f32::INFINITY,
            2 => f32::NEG_INFINITY,
            3 => 0.0,
            4 => -0.0,
            5 => 1e30,
            6 => -1e-30,
            7 => f32::from_bits(self.u32()),
            _ => (self.u8() as f32 - 128.0) / 32.0,
        }
    }
    pub(super) fn ray(&mut self) -> KDRTRayHit {
        let mut rh = KDRTRayHit::default();
        let r = &mut rh.ray;
        (r.org_x, r.org_y, r.org_z) = (self.coord(), self.coord(), self.coord());
        (r.dir_x, r.dir_y, r.dir_z) = (self.coord(), self.coord(), self.coord());
        if self.u8().is_multiple_of(2) {
            // Aimed: from a small origin toward a point of [-1, 1]^3, where ready meshes lie.
            let mut small = || (self.u8() as f32 - 128.0) / 64.0;
            (r.org_x, r.org_y, r.org_z) = (small() * 2.0, small() * 2.0, small() * 2.0);
            (r.dir_x, r.dir_y, r.dir_z) = (small() - r.org_x, small() - r.org_y, small() - r.org_z);
        }
        if self.u8().is_multiple_of(8) {
            (r.dir_x, r.dir_y, r.dir_z) = (0.0, 0.0, 0.0);
        }
        r.tnear = match self.u8() % 8 {
            0 => self.coord(),
            1 => 5.0,
            _ => 0.0,
        };
        r.tfar = match self.u8() % 8 {
            0 => self.coord(),
            1 => 0.5,
            2 => 1e3,
            _ => f32::INFINITY,
        };
        r.mask = [u32::MAX, 0, 1, 2][self.pick(4)];
        r.id = self.u32();
        rh.hit.geomID = 0xDEAD_BEEF;
        rh.hit.primID = 0xDEAD_BEEF;
        rh.hit.u = -7.0;
        rh
    }
}
