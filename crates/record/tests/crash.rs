//! A recording cut short by a crash reads back up to its last complete chunk.

mod common;

use std::io::BufWriter;

use common::{SharedBuf, small_config, write_message};
use record::{ReadError, Recorder, RecorderConfig, read_all};

/// Writes `n` messages, flushing a chunk every `every`; returns (bytes on "disk" after each
/// flush, messages written by then) and the finished file.
fn flushed_run(n: u64, every: u64, config: RecorderConfig) -> (Vec<(usize, usize)>, Vec<u8>) {
    let storage = SharedBuf::default();
    // A BufWriter, as create_file uses: what it still buffers is lost in a crash.
    let mut rec = Recorder::new(BufWriter::new(storage.clone()), config).unwrap();
    let mut flushes = Vec::new();
    for i in 0..n {
        write_message(&mut rec, i);
        if (i + 1).is_multiple_of(every) {
            rec.flush_chunk().unwrap();
            flushes.push((storage.bytes().len(), (i + 1) as usize));
        }
    }
    rec.finish().unwrap();
    (flushes, storage.bytes())
}

#[test]
fn killed_after_flush_keeps_everything_before_it() {
    let storage = SharedBuf::default();
    let mut rec = Recorder::new(BufWriter::new(storage.clone()), small_config()).unwrap();
    for i in 0..50 {
        write_message(&mut rec, i);
    }
    rec.flush_chunk().unwrap();
    // Messages after the flush sit in an open chunk (and partly in the BufWriter).
    for i in 50..53 {
        write_message(&mut rec, i);
    }
    let at_kill = storage.bytes();
    // The process dies here: no finish, no drop.
    std::mem::forget(rec);

    let read = read_all(&at_kill).unwrap();
    assert!(read.truncated);
    assert!(read.stop_reason.is_some());
    assert_eq!(read.messages.len(), 50, "{:?}", read.stop_reason);
    for (i, m) in read.messages.iter().enumerate() {
        assert_eq!(m.log_time_ns, i as u64 * 100_000_000);
        if i % 2 == 1 {
            assert_eq!(m.data, common::datagram(i as u64));
        }
    }
}

#[test]
fn every_truncation_point_reads_a_prefix_without_panicking() {
    let (flushes, full) = flushed_run(80, 8, small_config());
    let complete = read_all(&full).unwrap();
    assert!(!complete.truncated, "{:?}", complete.stop_reason);
    assert_eq!(complete.messages.len(), 80);
    for cut in 0..full.len() {
        let read = read_all(&full[..cut]).unwrap_or_else(|e| panic!("cut at {cut}: {e}"));
        assert!(read.truncated, "cut at {cut} not reported as truncated");
        assert_eq!(
            read.messages[..],
            complete.messages[..read.messages.len()],
            "cut at {cut}: not a prefix"
        );
        let flushed_before_cut = flushes
            .iter()
            .filter(|(bytes, _)| *bytes <= cut)
            .map(|(_, n)| *n)
            .max()
            .unwrap_or(0);
        assert!(
            read.messages.len() >= flushed_before_cut,
            "cut at {cut}: {} messages, {flushed_before_cut} were flushed before it",
            read.messages.len()
        );
    }
}

#[test]
fn streaming_writer_survives_truncation_too() {
    let storage = SharedBuf::default();
    let mut rec = Recorder::new_streaming(storage.clone(), small_config()).unwrap();
    let mut flushed = Vec::new();
    for i in 0..60 {
        write_message(&mut rec, i);
        if (i + 1).is_multiple_of(15) {
            rec.flush_chunk().unwrap();
            flushed.push((storage.bytes().len(), (i + 1) as usize));
        }
    }
    let full = rec.finish().unwrap().into_inner().bytes();
    let complete = read_all(&full).unwrap();
    assert!(!complete.truncated);
    assert_eq!(complete.messages.len(), 60);
    for cut in (0..full.len()).step_by(7) {
        let read = read_all(&full[..cut]).unwrap();
        assert!(read.truncated);
        assert_eq!(read.messages[..], complete.messages[..read.messages.len()]);
        let before = flushed
            .iter()
            .filter(|(b, _)| *b <= cut)
            .map(|(_, n)| *n)
            .max();
        assert!(read.messages.len() >= before.unwrap_or(0), "cut at {cut}");
    }
}

#[test]
fn time_based_flush_bounds_the_loss() {
    // 100 ms per message, flush every 1 s of log time: a kill loses at most ~1 s.
    let config = RecorderConfig {
        chunk_size: 1 << 30,
        compression: true,
        flush_every_ms_of_log_time: Some(1000),
    };
    let storage = SharedBuf::default();
    let mut rec = Recorder::new(BufWriter::new(storage.clone()), config).unwrap();
    for i in 0..95 {
        write_message(&mut rec, i);
    }
    let at_kill = storage.bytes();
    std::mem::forget(rec);
    let read = read_all(&at_kill).unwrap();
    assert!(read.truncated);
    // Flushes after the messages at 1.0 s, 2.0 s ... 9.0 s: 91 messages are safe.
    assert_eq!(read.messages.len(), 91);
}

#[test]
fn corrupt_chunk_stops_the_reading_there() {
    let (flushes, mut full) = flushed_run(40, 10, small_config());
    // Flip a byte in the middle of the second chunk's data.
    let target = (flushes[0].0 + flushes[1].0) / 2;
    full[target] ^= 0xFF;
    let read = read_all(&full).unwrap();
    assert!(read.truncated);
    assert_eq!(read.messages.len(), 10, "{:?}", read.stop_reason);
}

#[test]
fn garbage_is_not_mcap() {
    assert!(matches!(
        read_all(b"definitely not an mcap file"),
        Err(ReadError::NotMcap)
    ));
    assert!(matches!(read_all(b"nope"), Err(ReadError::NotMcap)));
    // An empty file (killed before the header) is an empty, truncated recording.
    let empty = read_all(b"").unwrap();
    assert!(empty.truncated && empty.messages.is_empty());
}
