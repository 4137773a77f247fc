//! A scene's committed state as the queries see it, found without a lock or a reference count
//! on the query path.
//!
//! A ray query through the C API is short (tens to hundreds of nanoseconds), and taking and
//! dropping a read lock is two atomic read-modify-writes, a large part of what the C layer adds
//! to a query (`docs/performance.md`, "Where a ray's time goes"). So every commit gets a number
//! no other commit in the process gets, and each thread keeps the committed state it used last
//! with its number. A query loads the scene's current number (a plain load on x86) and, when
//! its thread's copy has that number, uses the copy; only the first query of a thread after a
//! commit takes the lock and clones the `Arc`.
//!
//! A query racing a commit sees either the old or the new state, both complete. The cost is
//! memory: a thread keeps the last state it queried alive until it queries another commit,
//! calls [`forget_on_this_thread`] (releasing the scene does so on the releasing thread) or
//! exits.

use super::filter::SceneCommit;
use super::locks::{read, write};
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, RwLock};

/// The number of the next commit, process-wide; 0 means "nothing committed".
static NEXT_NUMBER: AtomicU64 = AtomicU64::new(1);

/// A commit and its number.
type Numbered = (u64, Arc<SceneCommit>);

thread_local! {
    /// The committed state this thread queried last.
    static LAST_QUERIED: RefCell<Option<Numbered>> = const { RefCell::new(None) };
}

/// The committed state of one scene.
#[derive(Default)]
pub(crate) struct Published {
    current: RwLock<Option<Numbered>>,
    /// The number of `current`, or 0 when nothing is committed.
    number: AtomicU64,
}

impl Published {
    /// Makes `scene` the state later queries see.
    pub(crate) fn publish(&self, scene: SceneCommit) {
        let number = NEXT_NUMBER.fetch_add(1, Ordering::Relaxed);
        let mut current = write(&self.current);
        *current = Some((number, Arc::new(scene)));
        self.number.store(number, Ordering::Release);
    }

    /// The current state (taking the lock: not for the query path), `None` when nothing was
    /// committed.
    pub(crate) fn current(&self) -> Option<Arc<SceneCommit>> {
        let current = read(&self.current);
        current.as_ref().map(|(_, scene)| Arc::clone(scene))
    }

    /// Runs `body` on the current state; `None` when nothing was committed.
    #[inline]
    pub(crate) fn with<T>(&self, body: impl FnOnce(&SceneCommit) -> T) -> Option<T> {
        let number = self.number.load(Ordering::Acquire);
        if number == 0 {
            return None;
        }
        // The fast path: this thread's copy is the current state. `body` runs with the copy
        // borrowed shared, so a nested query on this thread still works (it takes the slow
        // path's lock when it cannot update the copy).
        let mut body = Some(body);
        let fast = LAST_QUERIED.try_with(|last| match last.try_borrow() {
            Ok(copy) => match copy.as_ref() {
                Some((n, scene)) if *n == number => body.take().map(|b| b(scene)),
                _ => None,
            },
            Err(_) => None,
        });
        if let Ok(Some(value)) = fast {
            return Some(value);
        }
        let body = body.take()?;
        let (number, scene) = read(&self.current).clone()?;
        // Dropping the previous copy may free a whole tree: it happens here, off the fast path,
        // once the copy is no longer borrowed (freeing a commit tells the memory monitor).
        let previous = LAST_QUERIED.try_with(|last| match last.try_borrow_mut() {
            Ok(mut copy) => copy.replace((number, Arc::clone(&scene))),
            Err(_) => None,
        });
        drop(previous);
        Some(body(&scene))
    }
}

/// Drops this thread's copy of a committed state, so a released scene's memory goes at once
/// when this thread held the last reference to it.
pub(crate) fn forget_on_this_thread() {
    // Taken out first: freeing a commit tells the memory monitor, which may query.
    let copy = LAST_QUERIED.try_with(|last| last.try_borrow_mut().ok().and_then(|mut copy| copy.take()));
    drop(copy);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn queries_see_the_latest_commit_and_nothing_before_the_first() {
        let published = Published::default();
        assert!(published.with(|_| ()).is_none());
        published.publish(SceneCommit::default());
        let first = published.with(|s| s as *const SceneCommit).unwrap();
        assert_eq!(published.with(|s| s as *const SceneCommit), Some(first), "the copy is reused");
        published.publish(SceneCommit::default());
        let second = published.with(|s| s as *const SceneCommit).unwrap();
        assert_ne!(first, second, "a new commit is seen at once");
        forget_on_this_thread();
        assert_eq!(published.with(|s| s as *const SceneCommit), Some(second));
    }

    #[test]
    fn nested_queries_on_one_thread_work() {
        let (outer, inner) = (Published::default(), Published::default());
        outer.publish(SceneCommit::default());
        inner.publish(SceneCommit::default());
        assert_eq!(outer.with(|_| inner.with(|_| 7)), Some(Some(7)));
    }

    #[test]
    fn other_threads_see_commits() {
        let published = Arc::new(Published::default());
        published.publish(SceneCommit::default());
        let worker = Arc::clone(&published);
        let seen = std::thread::spawn(move || worker.with(|_| true)).join().unwrap();
        assert_eq!(seen, Some(true));
    }
}
