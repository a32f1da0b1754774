//! Every committed fuzz input (`fuzz/corpus/read/`: the seeds below and what the fuzzer kept)
//! through the reader's properties, on stable, without libFuzzer.
//! `RECORD_WRITE_FUZZ_CORPUS=1 cargo test -p record --test fuzz_corpus` writes the seeds.

// The one `unsafe` here: a counting global allocator for the allocation bound below.
#![allow(unsafe_code)]

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use record::RecorderConfig;

/// The largest single allocation of this test binary, so a reader that reserves gigabytes
/// for a length read from a crafted file is caught even where the kernel would allow it.
struct Largest;

static LARGEST: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Largest {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above, with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Largest = Largest;

/// What a damaged length may make the reader reserve: one record of the largest size it
/// accepts (`record::MAX_RECORD_BYTES`, e.g. a chunk's stated uncompressed size), plus slack.
const BOUND: usize = record::MAX_RECORD_BYTES + (1 << 20);

/// Reads the file at `path` through the reader's properties and checks that no allocation
/// went past [`BOUND`]. One at a time: the allocation counter is global to the binary.
fn read_within_bound(path: &std::path::Path) {
    static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
    let bytes = std::fs::read(path).unwrap();
    LARGEST.store(0, Ordering::Relaxed);
    let result = std::panic::catch_unwind(|| record::fuzzing::check_reader_properties(&bytes));
    assert!(result.is_ok(), "{} breaks a property", path.display());
    let largest = LARGEST.load(Ordering::Relaxed);
    assert!(
        largest <= BOUND,
        "{}: an allocation of {largest} bytes",
        path.display()
    );
}

fn corpus() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/read")
}

/// A small real recording (small chunks, metadata, JSON and raw messages).
fn recording() -> Vec<u8> {
    let dir = std::env::temp_dir().join(format!("record-fuzz-seed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("seed.mcap");
    let config = RecorderConfig {
        chunk_size: 1024,
        ..RecorderConfig::default()
    };
    let mut rec = record::create_file(&path, config).unwrap();
    let build = BTreeMap::from([("version".to_string(), "0.1.0".to_string())]);
    rec.write_metadata("swarm-hil.build", build).unwrap();
    for i in 0..40 {
        common::write_message(&mut rec, i);
    }
    rec.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    bytes
}

fn seeds() -> Vec<(String, Vec<u8>)> {
    let file = recording();
    let mut out = vec![
        ("valid-recording".to_string(), file.clone()),
        (
            "valid-cut-in-half".to_string(),
            file[..file.len() / 2].to_vec(),
        ),
        ("valid-magic-only".to_string(), file[..8].to_vec()),
        (
            "hostile-not-mcap".to_string(),
            b"GET / HTTP/1.1\r\n".to_vec(),
        ),
    ];
    // The first record's length set to 2^64 - 1, and to a length past the end.
    let mut huge = file.clone();
    huge[9..17].copy_from_slice(&u64::MAX.to_le_bytes());
    out.push(("hostile-huge-record-length".into(), huge));
    let mut past = file.clone();
    past[9..17].copy_from_slice(&(file.len() as u64 * 2).to_le_bytes());
    out.push(("hostile-length-past-the-end".into(), past));
    // A byte flipped in the middle (inside a chunk: its CRC fails).
    let mut flipped = file.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0xFF;
    out.push(("hostile-flipped-byte".into(), flipped));
    out
}

#[test]
fn committed_corpus_keeps_the_reader_properties() {
    if std::env::var_os("RECORD_WRITE_FUZZ_CORPUS").is_some() {
        std::fs::create_dir_all(corpus()).unwrap();
        for (name, bytes) in seeds() {
            std::fs::write(corpus().join(name), bytes).unwrap();
        }
    }
    let mut n = 0;
    for entry in std::fs::read_dir(corpus()).expect("the committed corpus") {
        let path = entry.unwrap().path();
        read_within_bound(&path);
        n += 1;
    }
    assert!(n >= seeds().len(), "{n} corpus files");
    for (name, bytes) in seeds() {
        let result = std::panic::catch_unwind(|| record::fuzzing::check_reader_properties(&bytes));
        assert!(result.is_ok(), "seed {name} breaks a property");
    }
    // The seed recording reads back whole, with its metadata.
    let file = recording();
    let read = record::read_all(&file).unwrap();
    assert_eq!((read.messages.len(), read.truncated), (40, false));
    let meta = record::read_metadata(&file);
    assert_eq!(meta.len(), 1);
    assert_eq!(meta[0].0, "swarm-hil.build");
}

/// The inputs with which the fuzzer made mcap 0.26 reserve 2-4 GB for a string length
/// (`fuzz/known-oom/`): read now within the reader's bound (the lengths are checked against
/// their records first, `src/sane.rs`).
#[test]
fn crafted_lengths_allocate_nothing_large() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/known-oom");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("fuzz/known-oom") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        read_within_bound(&path);
        n += 1;
    }
    assert_eq!(n, 6, "the six known inputs");
}
