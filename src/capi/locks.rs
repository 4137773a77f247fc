//! The C layer's locks, and the rule that no user callback runs while one is held: a callback
//! may call kdrt again (even on the same object), and a C++ callback may throw.
//!
//! Every lock of the C layer is taken through [`lock`], [`read`] or [`write`], which count the
//! locks the calling thread holds. The user's callbacks are called through [`user_callback`]
//! (which catches what they throw, see `callback.rs`) or, the error callback alone,
//! [`error_callback`] (which lets it through); both check (in debug builds) that the count is
//! zero. The callbacks kdrt runs from a destructor (the memory monitor told of memory given
//! back, when a buffer or a commit is freed, which may happen while a lock is held: replacing a
//! binding, publishing a commit) go through [`when_unlocked`], which defers them until the
//! thread's last lock is released.

use super::callback::catching;
use crate::Error;
use std::cell::{Cell, RefCell};
use std::ops::{Deref, DerefMut};
use std::sync::{Mutex, MutexGuard, RwLock, RwLockReadGuard, RwLockWriteGuard};

thread_local! {
    /// The locks of the C layer this thread holds.
    static HELD: Cell<u32> = const { Cell::new(0) };
    /// Callbacks deferred until this thread holds no lock.
    static DEFERRED: RefCell<Vec<Box<dyn FnOnce()>>> = const { RefCell::new(Vec::new()) };
}

/// A guard of one of the C layer's locks, counted while it lives.
pub(crate) struct Held<G>(Option<G>);

impl<G> Held<G> {
    fn new(guard: G) -> Held<G> {
        HELD.with(|held| held.set(held.get() + 1));
        Held(Some(guard))
    }
}

impl<G: Deref> Deref for Held<G> {
    type Target = G::Target;

    fn deref(&self) -> &G::Target {
        self.0.as_ref().expect("a guard is held until it drops")
    }
}

impl<G: DerefMut> DerefMut for Held<G> {
    fn deref_mut(&mut self) -> &mut G::Target {
        self.0.as_mut().expect("a guard is held until it drops")
    }
}

impl<G> Drop for Held<G> {
    fn drop(&mut self) {
        // The lock goes first: what the deferred callbacks do may take it again.
        drop(self.0.take());
        let last = HELD.with(|held| {
            held.set(held.get() - 1);
            held.get() == 0
        });
        if last {
            run_deferred();
        }
    }
}

/// Locks `mutex`, recovering the data if a panic poisoned it (the state stays usable).
pub(crate) fn lock<T>(mutex: &Mutex<T>) -> Held<MutexGuard<'_, T>> {
    Held::new(mutex.lock().unwrap_or_else(|poisoned| poisoned.into_inner()))
}

/// Locks `lock` for reading, recovering the data if a panic poisoned it.
pub(crate) fn read<T>(lock: &RwLock<T>) -> Held<RwLockReadGuard<'_, T>> {
    Held::new(lock.read().unwrap_or_else(|poisoned| poisoned.into_inner()))
}

/// Locks `lock` for writing, recovering the data if a panic poisoned it.
pub(crate) fn write<T>(lock: &RwLock<T>) -> Held<RwLockWriteGuard<'_, T>> {
    Held::new(lock.write().unwrap_or_else(|poisoned| poisoned.into_inner()))
}

/// True when this thread holds none of the C layer's locks.
fn unlocked() -> bool {
    HELD.try_with(|held| held.get() == 0).unwrap_or(true)
}

/// Calls the user's `callback` (a call of the host's function and nothing else), never with a
/// lock held (checked in debug builds): its value, or the error to report when it threw.
#[inline]
pub(crate) fn user_callback<R>(callback: impl FnOnce() -> R) -> Result<R, Error> {
    debug_assert!(unlocked(), "a user callback is called with a kdrt lock held");
    catching(callback)
}

/// Calls the user's error callback, never with a lock held (checked in debug builds), and lets
/// what it throws unwind to the caller of the exported function that failed.
pub(crate) fn error_callback(callback: impl FnOnce()) {
    debug_assert!(unlocked(), "the error callback is called with a kdrt lock held");
    callback()
}

/// Calls the user's `callback` now, or, when this thread holds a lock, once it holds none. It
/// tells the host of something done (memory given back) and has no one to fail: what it throws
/// is dropped.
pub(crate) fn when_unlocked(callback: impl FnOnce() + 'static) {
    if unlocked() {
        let _ = user_callback(callback);
        return;
    }
    let deferred = DEFERRED.try_with(|deferred| deferred.borrow_mut().push(Box::new(callback)));
    debug_assert!(deferred.is_ok(), "a thread that holds a lock has its thread-locals");
}

/// Runs the callbacks deferred while this thread held a lock.
fn run_deferred() {
    loop {
        let Ok(Some(callback)) = DEFERRED.try_with(|deferred| deferred.borrow_mut().pop()) else { return };
        let _ = user_callback(callback);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::rc::Rc;

    #[test]
    fn callbacks_wait_for_the_last_lock() {
        let (a, b) = (Mutex::new(()), RwLock::new(()));
        let calls = Rc::new(Cell::new(0));
        let outer = lock(&a);
        {
            let _inner = read(&b);
            let counted = Rc::clone(&calls);
            when_unlocked(move || counted.set(counted.get() + 1));
        }
        assert_eq!(calls.get(), 0, "one lock is still held");
        drop(outer);
        assert_eq!(calls.get(), 1);
        let counted = Rc::clone(&calls);
        when_unlocked(move || counted.set(counted.get() + 1));
        assert_eq!(calls.get(), 2, "with no lock held the callback runs at once");
    }
}
