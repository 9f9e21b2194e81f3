//! The stepping loop does not allocate: the master's heap allocations during a run do not
//! grow with the number of communication steps (Real and Integer exchange and recording).
//! Counted with a global allocator wrapper, which sees the master's allocations only (each
//! FMU's shared object has its own).

#[path = "integration/common/mod.rs"]
mod common;

use common::*;
use master::{Plan, RunOptions, System};
use std::alloc::{GlobalAlloc, Layout, System as Heap};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every method forwards to the system allocator with the caller's arguments
// unchanged, so `Counting` keeps all of its guarantees; counting is an atomic add.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller upholds `GlobalAlloc::alloc`'s contract (non-zero size).
        unsafe { Heap.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from this allocator, hence from `Heap`, with this `layout`.
        unsafe { Heap.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: `ptr` came from `Heap` with `layout`, and the caller upholds `realloc`'s
        // contract for `new_size`.
        unsafe { Heap.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_of_a_run(plan: &Plan<'_>) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let (t, _) = plan.run_with(&[], &mut |_, _| {}).unwrap();
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(t.time.len(), plan.times.len());
    after - before
}

#[test]
fn allocations_do_not_grow_with_the_number_of_steps() {
    let (_dir, ssd) = system_dir("chain.ssd", &["source", "gain", "sink"]);
    let system = System::load(&ssd).unwrap();
    let short = Plan::new(
        &system,
        &RunOptions {
            stop: Some(2.0),
            step: Some(0.25),
            ..Default::default()
        },
    )
    .unwrap();
    let long = Plan::new(
        &system,
        &RunOptions {
            stop: Some(2000.0),
            step: Some(0.25),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!((short.times.len(), long.times.len()), (9, 8001));
    let _ = allocations_of_a_run(&short); // first use of each code path
    let a = allocations_of_a_run(&short);
    let b = allocations_of_a_run(&long);
    assert_eq!(a, b, "8 steps: {a} allocations, 8000 steps: {b}");
}
