//! The steps on devices: create, retain, release.

use super::*;

impl Driver {
    pub(super) fn new_device(&mut self, b: &mut Bytes) {
        let config = ["", "threads=2", "threads=x", "isa=scalar", "isa=portable", "isa=bogus", "verbose=1,x=y"];
        let text = config[b.pick(config.len())];
        let null = b.u8().is_multiple_of(4);
        self.log(format!("kdrtNewDevice({})", if null { "NULL".into() } else { format!("{text:?}") }));
        let c = CString::new(text).unwrap();
        // SAFETY: NULL or a NUL-terminated string.
        let handle = unsafe { kdrtNewDevice(if null { std::ptr::null() } else { c.as_ptr() }) };
        let bad = !null && (text == "threads=x" || text == "isa=bogus");
        if handle.is_null() != bad {
            self.fail("kdrtNewDevice returned NULL exactly when the configuration is bad");
        }
        self.expect(std::ptr::null_mut(), if bad { &[INVALID_ARGUMENT] } else { &[NONE] });
        if !handle.is_null() {
            self.devices.push(Dev { handle, refs: 1 });
        }
    }

    pub(super) fn retain_release_device(&mut self, b: &mut Bytes) {
        let retain = b.u8().is_multiple_of(3);
        let i = self.pick_device(b);
        let h = i.map_or(std::ptr::null_mut(), |i| self.devices[i].handle);
        self.log(format!("kdrt{}Device(dev{})", if retain { "Retain" } else { "Release" }, i.map_or(-1, |i| i as i64)));
        // SAFETY: NULL or a held device; a release gives up one held reference.
        unsafe { if retain { kdrtRetainDevice(h) } else { kdrtReleaseDevice(h) } }
        if let Some(i) = i {
            if retain {
                self.devices[i].refs += 1;
            } else {
                self.devices[i].refs -= 1;
                if self.devices[i].refs == 0 {
                    self.devices.swap_remove(i);
                }
            }
        }
        self.expect(std::ptr::null_mut(), &[NONE]);
    }
}
