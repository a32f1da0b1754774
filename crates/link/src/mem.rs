//! The plant link inside one process, for tests and `hil sim`: a mutex-protected pair of queues
//! with condition variables, so waiting never polls. Same semantics as [`shm`](crate::shm): state
//! samples are read "latest wins", commands one by one in order, with the same queue depths.

use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use crate::error::LinkError;
use crate::shm::{COMMAND_QUEUE_DEPTH, STATE_QUEUE_DEPTH};
use crate::{LinkStats, PayloadLink, PlantEndpoint, StateSample, VelocityCommand, time_left};

/// A connected in-process pair for one UAV.
pub fn pair() -> (MemPayloadLink, MemPlantEndpoint) {
    let chan = Arc::new(Chan::default());
    (
        MemPayloadLink {
            chan: chan.clone(),
            stats: LinkStats::default(),
        },
        MemPlantEndpoint {
            chan,
            stats: LinkStats::default(),
        },
    )
}

/// Payload side of an in-process link.
#[derive(Debug)]
pub struct MemPayloadLink {
    chan: Arc<Chan>,
    stats: LinkStats,
}

/// Plant side of an in-process link.
#[derive(Debug)]
pub struct MemPlantEndpoint {
    chan: Arc<Chan>,
    stats: LinkStats,
}

#[derive(Debug, Default)]
struct Chan {
    queues: Mutex<Queues>,
    state_ready: Condvar,
    cmd_ready: Condvar,
}

#[derive(Debug, Default)]
struct Queues {
    states: VecDeque<StateSample>,
    cmds: VecDeque<VelocityCommand>,
    payload_gone: bool,
    plant_gone: bool,
}

impl Chan {
    fn lock(&self) -> MutexGuard<'_, Queues> {
        // Queues hold plain data, so a panic elsewhere cannot leave them inconsistent.
        self.queues.lock().unwrap_or_else(|p| p.into_inner())
    }
}

fn push_bounded<T>(q: &mut VecDeque<T>, v: T, depth: usize) {
    if q.len() == depth {
        q.pop_front();
    }
    q.push_back(v);
}

impl MemPayloadLink {
    fn take_latest(&mut self, q: &mut Queues) -> Option<StateSample> {
        let n = q.states.len() as u64;
        let latest = q.states.pop_back();
        q.states.clear();
        if latest.is_some() {
            self.stats.received += 1;
            self.stats.superseded += n - 1;
        }
        latest
    }
}

impl PayloadLink for MemPayloadLink {
    fn try_recv_state(&mut self) -> Result<Option<StateSample>, LinkError> {
        let chan = self.chan.clone();
        let mut q = chan.lock();
        match self.take_latest(&mut q) {
            Some(s) => Ok(Some(s)),
            None if q.plant_gone => Err(LinkError::Disconnected),
            None => Ok(None),
        }
    }

    fn wait_state(&mut self, timeout: Duration) -> Result<Option<StateSample>, LinkError> {
        let chan = self.chan.clone();
        let deadline = Instant::now().checked_add(timeout);
        let mut q = chan.lock();
        loop {
            if let Some(s) = self.take_latest(&mut q) {
                return Ok(Some(s));
            }
            if q.plant_gone {
                return Err(LinkError::Disconnected);
            }
            q = match time_left(deadline) {
                None => return Ok(None),
                Some(l) => {
                    chan.state_ready
                        .wait_timeout(q, l)
                        .unwrap_or_else(|p| p.into_inner())
                        .0
                }
            };
        }
    }

    fn send_command(&mut self, cmd: &VelocityCommand) -> Result<(), LinkError> {
        let mut q = self.chan.lock();
        if q.plant_gone {
            return Err(LinkError::Disconnected);
        }
        push_bounded(&mut q.cmds, *cmd, COMMAND_QUEUE_DEPTH);
        drop(q);
        self.chan.cmd_ready.notify_all();
        self.stats.sent += 1;
        Ok(())
    }

    fn stats(&self) -> LinkStats {
        self.stats
    }
}

impl PlantEndpoint for MemPlantEndpoint {
    fn publish_state(&mut self, s: &StateSample) -> Result<(), LinkError> {
        let mut q = self.chan.lock();
        if q.payload_gone {
            return Err(LinkError::Disconnected);
        }
        push_bounded(&mut q.states, *s, STATE_QUEUE_DEPTH);
        drop(q);
        self.chan.state_ready.notify_all();
        self.stats.sent += 1;
        Ok(())
    }

    fn try_recv_command(&mut self) -> Result<Option<VelocityCommand>, LinkError> {
        let mut q = self.chan.lock();
        match q.cmds.pop_front() {
            Some(c) => {
                self.stats.received += 1;
                Ok(Some(c))
            }
            None if q.payload_gone => Err(LinkError::Disconnected),
            None => Ok(None),
        }
    }

    fn wait_command(&mut self, timeout: Duration) -> Result<Option<VelocityCommand>, LinkError> {
        let chan = self.chan.clone();
        let deadline = Instant::now().checked_add(timeout);
        let mut q = chan.lock();
        loop {
            if let Some(c) = q.cmds.pop_front() {
                self.stats.received += 1;
                return Ok(Some(c));
            }
            if q.payload_gone {
                return Err(LinkError::Disconnected);
            }
            q = match time_left(deadline) {
                None => return Ok(None),
                Some(l) => {
                    chan.cmd_ready
                        .wait_timeout(q, l)
                        .unwrap_or_else(|p| p.into_inner())
                        .0
                }
            };
        }
    }

    fn stats(&self) -> LinkStats {
        self.stats
    }
}

impl Drop for MemPayloadLink {
    fn drop(&mut self) {
        self.chan.lock().payload_gone = true;
        self.chan.cmd_ready.notify_all();
    }
}

impl Drop for MemPlantEndpoint {
    fn drop(&mut self) {
        self.chan.lock().plant_gone = true;
        self.chan.state_ready.notify_all();
    }
}
