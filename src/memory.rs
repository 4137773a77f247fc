//! Large buffers asked to live on transparent huge pages.
//!
//! A commit writes its big arrays once (the gathered triangles, the builder's reference
//! stack, the nodes, the packed groups), and on 4 KiB pages each first touch of a page is a
//! fault: about 42,000 of them (~2.4 us each on a VM, a quarter of the time) in a LOW commit
//! of the dragon. Traversal then reads nodes and groups at random, and a large scene's working
//! set exceeds what the TLB covers with 4 KiB pages. Linux backs a range advised with
//! `MADV_HUGEPAGE` with 2 MiB pages where it can (when transparent huge pages are set to
//! `madvise` or `always`), as Embree advises its own allocations. The advice changes no
//! contents, so it is only a hint: where it is refused or the OS has no such thing, the
//! buffers are ordinary ones.

/// Buffers smaller than this are left alone: a huge page covers an aligned 2 MiB, and a buffer
/// needs twice that to be sure of holding one whole.
pub const HUGE_PAGE_MIN_BYTES: usize = 4 << 20;

/// An empty `Vec` with room for `capacity` elements, advised for huge pages when it is large.
pub fn vec_with_capacity<T>(capacity: usize) -> Vec<T> {
    let mut v = Vec::new();
    reserve(&mut v, capacity);
    v
}

/// [`Vec::reserve`] (room for `additional` more elements, growing by doubling), advising the
/// buffer for huge pages when it moved and is large. Call it before pushing, so the new pages
/// are first touched after the advice.
#[inline(always)]
pub fn reserve<T>(v: &mut Vec<T>, additional: usize) {
    if v.capacity() - v.len() < additional {
        grow(v, additional);
    }
}

#[inline(never)]
fn grow<T>(v: &mut Vec<T>, additional: usize) {
    v.reserve(additional);
    let bytes = v.capacity() * std::mem::size_of::<T>();
    if bytes >= HUGE_PAGE_MIN_BYTES {
        advise_huge_pages(v.as_ptr().cast(), bytes);
    }
}

/// Advises the pages holding `bytes` bytes from `start`, an allocation of this process.
#[cfg(target_os = "linux")]
fn advise_huge_pages(start: *const u8, bytes: usize) {
    // SAFETY: sysconf only reads a configuration value.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    let Ok(page) = usize::try_from(page) else { return };
    if !page.is_power_of_two() {
        return;
    }
    // Rounded out to whole pages: the first and last pages hold bytes of the allocation, so the
    // whole range is mapped memory of this process (for an allocation with a mapping of its own
    // it is that whole mapping, which is then not split).
    let lo = start as usize & !(page - 1);
    let hi = (start as usize + bytes).next_multiple_of(page);
    // SAFETY: [lo, hi) is mapped memory of this process (see above), and MADV_HUGEPAGE only
    // changes how the kernel backs it, never its contents or its mapping; a refusal (no
    // transparent huge pages, memory not anonymous) is a plain error return, ignored since
    // the advice is a hint.
    unsafe {
        libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE);
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge_pages(_start: *const u8, _bytes: usize) {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reserves_room_and_keeps_contents() {
        let mut v: Vec<u64> = vec_with_capacity(3);
        assert!(v.capacity() >= 3 && v.is_empty());
        v.extend([1, 2, 3]);
        let large = HUGE_PAGE_MIN_BYTES / std::mem::size_of::<u64>() + 1;
        reserve(&mut v, large);
        assert!(v.capacity() >= large + 3);
        assert_eq!(v, [1, 2, 3]);
        v.resize(large + 3, 7);
        assert_eq!((v[2], v[large + 2]), (3, 7));
    }
}
