//! The model: what the driver believes each device, scene and geometry it holds a reference to
//! is, against which every call's effect is checked.

use kdrt::capi::{KDRTDevice, KDRTGeometry, KDRTScene};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

pub(super) type Mesh = Rc<(Vec<[f32; 3]>, Vec<[u32; 3]>)>;

/// What a buffer slot holds: the items as raw words, and the memory a shared one points to.
pub(super) struct Bound {
    pub(super) items: Vec<[u32; 3]>,
    pub(super) _memory: Option<Vec<u32>>,
}

pub(super) struct Geom {
    pub(super) handle: KDRTGeometry,
    pub(super) device: KDRTDevice,
    pub(super) refs: u32,
    pub(super) bound: [Option<Bound>; 2],
    pub(super) committed: Option<Mesh>,
    pub(super) mask: u32,
    pub(super) enabled: bool,
}

pub(super) struct SceneModel {
    pub(super) handle: KDRTScene,
    pub(super) device: KDRTDevice,
    pub(super) refs: u32,
    pub(super) slots: BTreeMap<u32, Rc<RefCell<Geom>>>,
    /// At the last commit: geomID -> (mesh, mask) of each enabled, committed geometry.
    pub(super) committed: Option<BTreeMap<u32, (Mesh, u32)>>,
}

pub(super) struct Dev {
    pub(super) handle: KDRTDevice,
    pub(super) refs: u32,
}

/// The objects the driver holds references to, and the calls made so far.
#[derive(Default)]
pub struct Driver {
    pub(super) devices: Vec<Dev>,
    pub(super) scenes: Vec<SceneModel>,
    pub(super) geoms: Vec<Rc<RefCell<Geom>>>,
    pub(super) trace: String,
    /// Figures: calls made, hits checked.
    pub calls: usize,
    pub hits: usize,
}
