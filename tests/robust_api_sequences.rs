//! Random C API call sequences (proptest), checked against a model: see `kdrt_support::api_driver`
//! for the calls and the properties. Proves, for each of `CASES` random sequences of up to
//! `api_driver::MAX_CALLS` calls on live handles (devices, scenes, geometries created, retained,
//! released; shared and new buffers with random formats, offsets, strides and counts, huge and
//! overflowing ones included; commits in any order; attach and detach by random IDs; enable,
//! disable, masks; single rays and packets of 4, 8 and 16 with hostile values): no panic escapes,
//! every call sets exactly the documented error code (and no other device or the thread gets
//! one), every hit is a real hit on the reported triangle, no clear hit is missed, packet lanes
//! match single rays, and after releasing everything the thread's error is `NONE`.
//! `cargo fuzz run api_sequences` (fuzz/) drives the same decoder with coverage guidance.

mod common;

use common::api_driver;
use proptest::prelude::*;

const CASES: u32 = 400;

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_call_sequences_keep_every_property(data in proptest::collection::vec(any::<u8>(), 0..4096)) {
        api_driver::run(&data);
    }
}

/// Hits the fixed-seed run must check at least: it checked 257 when ready meshes were first
/// attached to scenes, committed and aimed at (1 before), so a change that makes the driver
/// stop reaching hits fails.
const MIN_HITS: usize = 200;

/// The figures of a fixed-seed run: calls made and hits checked, so a change that makes the
/// driver stop reaching hits shows.
#[test]
fn driver_reaches_hits() {
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let (mut calls, mut hits) = (0, 0);
    for _ in 0..200 {
        let data: Vec<u8> = (0..2048)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                state as u8
            })
            .collect();
        let d = api_driver::run(&data);
        (calls, hits) = (calls + d.calls, hits + d.hits);
    }
    println!("{calls} calls, {hits} hits checked");
    assert!(hits >= MIN_HITS, "the driver checked only {hits} hits in {calls} calls");
}
