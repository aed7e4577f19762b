//! Oversized and adversarial descriptions are refused quickly and with bounded memory: 10 000
//! links (TOML and URDF), deeply nested TOML arrays and XML elements. A peak-tracking global
//! allocator measures the memory each parse needs beyond its source text.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

struct Peak;

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
/// The measurements share the global counters: one at a time.
static SERIAL: Mutex<()> = Mutex::new(());

fn grew(n: usize) {
    let now = CURRENT.fetch_add(n, Ordering::Relaxed) + n;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

// SAFETY: every call is forwarded unchanged to `System`; the counters are atomics.
unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grew(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size >= layout.size() {
            grew(new_size - layout.size());
        } else {
            CURRENT.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Peak = Peak;

/// Runs `f`, returning its result, its wall time and the peak heap growth during it.
fn measure<T>(f: impl FnOnce() -> T) -> (T, Duration, usize) {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let base = CURRENT.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let started = Instant::now();
    let out = f();
    let took = started.elapsed();
    (out, took, PEAK.load(Ordering::Relaxed).saturating_sub(base))
}

const LINKS: usize = 10_000;

fn toml_links(n: usize) -> String {
    let mut s = String::from("name = \"huge\"\ngravity = [0.0, 0.0, -9.81]\nkinematics = \"dh\"\n");
    for i in 0..n {
        s.push_str(&format!(
            "\n[[link]]\nname = \"l{i}\"\njoint = \"j{i}\"\ntype = \"revolute\"\n\
             dh = {{ a = 0.1, alpha = 0.0, d = 0.0, theta = 0.0 }}\nmass = 1.0\n\
             com = [0.0, 0.0, 0.0]\ninertia = \"point\"\nlimits = {{ lower = -1.0, upper = 1.0 }}\n"
        ));
    }
    s
}

fn urdf_links(n: usize) -> String {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"huge\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        s.push_str(&format!(
            "<link name=\"l{i}\"><inertial><mass value=\"1\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>\
             </inertial></link>\n<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/>\
             <child link=\"l{i}\"/><origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        ));
    }
    s.push_str("</robot>\n");
    s
}

/// The parse is refused in under a second, needing less than `factor` × the source size (plus
/// 8 MiB) of heap.
fn assert_refused_quickly(what: &str, src: &str, urdf: bool, factor: usize) {
    let (result, took, peak) = measure(|| {
        if urdf {
            armgen_gen::describe::parse_urdf("huge.urdf", src, &Default::default())
        } else {
            armgen_gen::describe::parse_toml("huge.toml", src)
        }
    });
    let diag = match result {
        Ok(arm) => panic!("{what}: accepted ({} DOF)", arm.dof()),
        Err(d) => d,
    };
    eprintln!(
        "{what}: {} bytes refused in {:.3} s, peak heap +{:.1} MiB: {}",
        src.len(),
        took.as_secs_f64(),
        peak as f64 / (1 << 20) as f64,
        diag.message
    );
    assert!(took < Duration::from_secs(1), "{what}: took {took:?}");
    let limit = factor * src.len() + (8 << 20);
    assert!(peak < limit, "{what}: peak heap {peak} bytes > {limit}");
}

#[test]
fn ten_thousand_toml_links_are_refused_quickly() {
    let src = toml_links(LINKS);
    // 2 MB is over `MAX_TOML_BYTES`: refused before parsing, with no heap beyond the slack
    // (parsing it would need about 60 bytes of heap per source byte, 115 MiB).
    assert!(src.len() > armgen_gen::describe::MAX_TOML_BYTES);
    assert_refused_quickly("TOML, 10 000 links", &src, false, 0);
    let d = armgen_gen::describe::parse_toml("huge.toml", &src).unwrap_err();
    assert!(d.message.contains("the description is too long"), "{d:?}");
    assert!(d.location.is_some(), "{d:?}");
}

/// The worst case under the size limit: 1 MiB of links (refused for their count, after the whole
/// parse), padded with comments, needs at most 80 × its size of heap (measured: about 40).
#[test]
fn toml_at_the_size_limit_needs_bounded_heap() {
    let max = armgen_gen::describe::MAX_TOML_BYTES;
    // Links until the file is close to the limit (refused at link 257, after the whole parse).
    let mut n = 1;
    while toml_links(n * 2).len() < max {
        n *= 2;
    }
    let mut src = toml_links(n);
    while src.len() + 100 < max {
        src.push_str("# padding padding padding padding padding padding padding padding padding\n");
    }
    assert!(src.len() <= max);
    let (result, took, peak) =
        measure(|| armgen_gen::describe::parse_toml("limit.toml", &src).map(|_| ()));
    eprintln!(
        "TOML at the limit ({n} links): {} bytes in {:.3} s, peak heap +{:.1} MiB ({:.0} B/byte): {:?}",
        src.len(),
        took.as_secs_f64(),
        peak as f64 / (1 << 20) as f64,
        peak as f64 / src.len() as f64,
        result.as_ref().map_err(|d| &d.message)
    );
    assert!(peak < 80 * src.len(), "peak heap {peak} bytes");
    assert!(took < Duration::from_secs(2), "took {took:?}");
}

#[test]
fn ten_thousand_urdf_links_are_refused_quickly() {
    let src = urdf_links(LINKS);
    assert_refused_quickly("URDF, 10 000 links", &src, true, 40);
}

#[test]
fn the_limit_names_the_maximum() {
    let src = toml_links(armgen_gen::describe::MAX_DOF + 1);
    let d = armgen_gen::describe::parse_toml("big.toml", &src).expect_err("too many joints");
    assert!(d.location.is_some(), "{d:?}");
    assert!(d.message.contains("too many moving joints"), "{d:?}");
    let ok = toml_links(armgen_gen::describe::MAX_DOF);
    assert!(armgen_gen::describe::parse_toml("ok.toml", &ok).is_ok());
}

/// Deep nesting must not overflow the stack (which would abort the whole process).
#[test]
fn deeply_nested_toml_is_refused() {
    let depth = 100_000;
    let src = format!(
        "name = \"deep\"\ngravity = {}{}\n",
        "[".repeat(depth),
        "]".repeat(depth)
    );
    let handle = std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || assert_refused_quickly("TOML, 100 000 nested arrays", &src, false, 200))
        .unwrap();
    handle.join().unwrap();
}

#[test]
fn deeply_nested_xml_is_refused() {
    let depth = 100_000;
    let src = format!(
        "<robot name=\"deep\">{}{}</robot>",
        "<link name=\"x\">".repeat(depth),
        "</link>".repeat(depth)
    );
    let handle = std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || assert_refused_quickly("URDF, 100 000 nested elements", &src, true, 200))
        .unwrap();
    handle.join().unwrap();
}
