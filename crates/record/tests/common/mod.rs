//! Shared fixtures of the integration tests.
#![allow(dead_code)]

use std::cell::RefCell;
use std::io::{self, Cursor, Seek, SeekFrom, Write};
use std::rc::Rc;

use record::{JsonSchema, Recorder, RecorderConfig, topics};
use serde::{Deserialize, Serialize};

/// A writer whose bytes stay visible after it is moved into a recorder: what the OS holds
/// at any moment, i.e. what survives a SIGKILL.
#[derive(Clone, Default)]
pub struct SharedBuf(pub Rc<RefCell<Cursor<Vec<u8>>>>);

impl SharedBuf {
    pub fn bytes(&self) -> Vec<u8> {
        self.0.borrow().get_ref().clone()
    }
}

impl Write for SharedBuf {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0.borrow_mut().write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl Seek for SharedBuf {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.0.borrow_mut().seek(pos)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub id: u32,
    pub position: [f64; 3],
    pub velocity: [f64; 3],
}

pub const STATE_SCHEMA: JsonSchema = JsonSchema::from_static(
    r#"{"type":"object","properties":{"id":{"type":"integer"},"position":{"type":"array"},"velocity":{"type":"array"}},"required":["id","position","velocity"]}"#,
);

pub fn state(i: u64) -> State {
    let f = i as f64;
    State {
        id: 100 + (i % 8) as u32,
        position: [f * 0.5, -f * 0.25, 60.0],
        velocity: [1.0, (f * 0.1).sin(), 0.0],
    }
}

/// Raw bytes that differ per message, so a wrong message is noticed.
pub fn datagram(i: u64) -> Vec<u8> {
    (0..40 + (i % 60) as usize)
        .map(|k| (i as usize * 31 + k * 7) as u8)
        .collect()
}

/// Writes message `i`: even ones JSON state, odd ones raw, at 100 ms steps.
pub fn write_message<W: Write + Seek>(rec: &mut Recorder<W>, i: u64) {
    let t = i * 100_000_000;
    if i.is_multiple_of(2) {
        let topic = topics::plant_state(100 + (i % 3) as u32);
        rec.write_json(&topic, "swarm.PlantState", &STATE_SCHEMA, t, &state(i))
            .unwrap();
    } else {
        rec.write_raw(topics::NET_RAW, t, &datagram(i)).unwrap();
    }
}

/// Small chunks so a test sees many; no time-based flushes unless the test asks.
pub fn small_config() -> RecorderConfig {
    RecorderConfig {
        chunk_size: 4 * 1024,
        compression: true,
        flush_every_ms_of_log_time: None,
    }
}
