//! The hot loop allocates nothing per node (issue 5, ARCHITECTURE.md): a
//! counting allocator shows that simulating a route three times as long
//! makes exactly as many heap allocations, for every powertrain, with and
//! without the per-node trace (reserved up front) and with charge balancing.
//! Its own test binary, so no other test's allocations are counted.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use ecoroute::io::route_csv;
use ecoroute::sim::{simulate, SimOptions};
use ecoroute::{presets, Vehicle};

struct Counting;

// Per thread: the test harness's own threads allocate at times of their own.
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn allocations_do_not_grow_with_the_number_of_nodes() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/routes/cycles/udds.csv")).unwrap();
    let short = route_csv::parse("udds.csv", &text).unwrap();
    let long = short.repeat(3).unwrap();
    assert!(long.nodes.len() > 2 * short.nodes.len());
    for id in ["camaro-bev", "camaro-conv", "camaro-phev"] {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap();
        for (record_trace, charge_balance) in [(false, false), (true, false), (false, true), (true, true)] {
            // A full battery, so the longer drive does not empty it (a warning).
            let soc = (id != "camaro-conv").then_some(100.0);
            let opts = SimOptions { soc_initial_pct: soc, charge_balance, record_trace };
            let (mut w_short, mut w_long) = (0, 0);
            let n_short = allocations(|| w_short = simulate(&v, &short, &opts).unwrap().warnings.len());
            let n_long = allocations(|| w_long = simulate(&v, &long, &opts).unwrap().warnings.len());
            assert!(n_short > 0, "the counter sees this thread's allocations");
            assert_eq!((w_short, w_long), (0, 0), "{id}: warnings allocate (once per kind), so these routes must have none");
            assert_eq!(n_long, n_short, "{id}, trace {record_trace}, balance {charge_balance}: {n_short} allocations for {} nodes, {n_long} for {}", short.nodes.len(), long.nodes.len());
        }
    }
}
