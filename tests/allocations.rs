//! Heap allocations per mission step after start-up (docs/performance.md#allocations): a
//! counting global allocator around the system one, and the built-in scenario stepped with
//! [`MissionRun`] (evaluate then advance, no log).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use cfsr::mission::{Mission, MissionRun, Scenario};

/// The system allocator, counting every allocation and reallocation.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards every call unchanged to `System`, which upholds the `GlobalAlloc` contract.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's `layout` is passed through as received.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout` (through this allocator).
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: `ptr` and `layout` come from this allocator, as `System.realloc` requires.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by each mission step after the first `warm_up`, to the end of the run.
fn allocations_per_step(run: &mut MissionRun, warm_up: usize) -> Vec<usize> {
    for _ in 0..warm_up {
        run.evaluate(None).unwrap();
        run.advance(None).unwrap();
    }
    let mut counts = Vec::with_capacity(run.steps());
    loop {
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        run.evaluate(None).unwrap();
        if run.is_finished() {
            break;
        }
        run.advance(None).unwrap();
        counts.push(ALLOCATIONS.load(Ordering::Relaxed) - before);
    }
    counts
}

#[test]
fn a_mission_step_allocates_nothing_after_start_up() {
    let mission = Mission::new(&Scenario::default()).unwrap();
    let mut run = MissionRun::new(mission, None).unwrap();
    // Every step of the built-in scenario after the first ten: approach, reach and capture.
    let counts = allocations_per_step(&mut run, 10);
    assert_eq!(counts.len(), run.steps() - 10);
    let allocating: Vec<(usize, usize)> = counts.iter().copied().enumerate().filter(|&(_, n)| n > 0).collect();
    let total: usize = counts.iter().sum();
    assert!(
        total == 0,
        "{total} allocations in {} steps; first (step, count): {:?}",
        allocating.len(),
        &allocating[..allocating.len().min(8)]
    );
}
