//! `evaluate_scaled` must not allocate once its `EvalScratch` exists.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use adapark_core::fuzzy::{
    Defuzzifier, EvalScratch, LinguisticVariable, MamdaniSystem, MembershipFunction, Rule, Term,
};

/// Counts allocations per thread (the test harness allocates on its own threads meanwhile).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn var(name: &str, n: usize) -> LinguisticVariable {
    let step = 1.0 / (n - 1) as f64;
    let terms = (0..n)
        .map(|i| {
            let c = step * i as f64;
            let mf = if i % 2 == 0 {
                MembershipFunction::Triangle {
                    a: c - step,
                    b: c,
                    c: c + step,
                }
            } else {
                MembershipFunction::Trapezoid {
                    a: c - step,
                    b: c - 0.2 * step,
                    c: c + 0.2 * step,
                    d: c + step,
                }
            };
            Term::new(format!("t{i}"), mf)
        })
        .collect();
    LinguisticVariable::new(name, (0.0, 1.0), terms)
}

#[test]
fn evaluate_scaled_does_not_allocate() {
    let mut rules = Vec::new();
    for a in 0..3 {
        for b in 0..5 {
            rules.push(Rule::new(vec![Some(a), Some(b), None], (a + b) % 7));
        }
    }
    rules.push(Rule::new(vec![None, None, Some(1)], 6).with_weight(0.5));
    let mut sys = MamdaniSystem::new(
        vec![var("a", 3), var("b", 5), var("c", 3)],
        var("y", 7),
        rules,
        Defuzzifier::CentroidExact,
        0.5,
    )
    .expect("valid system");
    for defuzzifier in [
        Defuzzifier::CentroidExact,
        Defuzzifier::CentroidDiscrete { resolution: 101 },
        Defuzzifier::Bisector { resolution: 101 },
        Defuzzifier::MeanOfMaximum { resolution: 101 },
    ] {
        sys.defuzzifier = defuzzifier;
        let mut scratch = EvalScratch::new(&sys);
        let scales = [1.0, 1.5, 0.7];
        let before = allocations();
        let mut fired = 0;
        for i in 0..2000 {
            let t = f64::from(i) / 2000.0;
            let x = [t * 1.2 - 0.1, (t * 7.0).fract() * 1.5, (t * 13.0).fract()];
            fired += usize::from(sys.evaluate_scaled(&x, &scales, &mut scratch).fired);
        }
        assert_eq!(allocations(), before, "{defuzzifier:?}");
        assert!(fired > 1000);
    }
}
