//! A read-only observer of one UAV's shared-memory link, for the recorder.

use std::time::Duration;

use iceoryx2::port::listener::Listener;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::Node;

use crate::error::{LinkError, OpenError};
use crate::shm::{Svc, Sweep, cmd_services, drain, node, port_err, state_services, wait};
use crate::{Namespace, StateSample, VelocityCommand};

/// Sees every state sample and every command of one UAV without taking part: the recorder's
/// view of the link. Unlike [`PayloadLink`](crate::PayloadLink) it hands out each sample, not
/// only the latest, as long as it reads at least every [`STATE_QUEUE_DEPTH`] samples
/// (0.4 s at 10 Hz); older ones are overwritten.
///
/// [`STATE_QUEUE_DEPTH`]: crate::shm::STATE_QUEUE_DEPTH
#[derive(Debug)]
pub struct ShmTap {
    state_sub: Subscriber<Svc, StateSample, ()>,
    cmd_sub: Subscriber<Svc, VelocityCommand, ()>,
    state_listener: Listener<Svc>,
    _node: Node<Svc>,
    _sweep: Sweep,
}

impl ShmTap {
    /// Opens (or creates) UAV `id`'s services in `ns` as an extra subscriber.
    pub fn open(ns: &Namespace, id: u32) -> Result<Self, OpenError> {
        let node = node(ns, &format!("tap-{id}"))?;
        let (state, state_ev) = state_services(&node, ns, id)?;
        let (cmd, _) = cmd_services(&node, ns, id)?;
        Ok(Self {
            state_sub: state
                .subscriber_builder()
                .create()
                .map_err(|e| port_err("subscriber", &ns.state_service(id), e))?,
            cmd_sub: cmd
                .subscriber_builder()
                .create()
                .map_err(|e| port_err("subscriber", &ns.cmd_service(id), e))?,
            state_listener: state_ev
                .listener_builder()
                .create()
                .map_err(|e| port_err("listener", &ns.state_service(id), e))?,
            _node: node,
            _sweep: Sweep(ns.clone()),
        })
    }

    /// Sleeps until the plant publishes a state sample or `timeout` passes. Commands (4 Hz,
    /// 16 buffered) need no wake-up of their own: drain both after every wake.
    pub fn wait(&mut self, timeout: Duration) -> Result<(), LinkError> {
        drain(&self.state_listener)?;
        if self.state_sub.has_samples().unwrap_or(false) {
            return Ok(());
        }
        wait(&self.state_listener, timeout)
    }

    /// The oldest unread state sample.
    pub fn try_recv_state(&mut self) -> Result<Option<StateSample>, LinkError> {
        self.state_sub
            .receive()
            .map(|s| s.map(|s| *s))
            .map_err(|e| LinkError::Receive(format!("{e:?}")))
    }

    /// The oldest unread command.
    pub fn try_recv_command(&mut self) -> Result<Option<VelocityCommand>, LinkError> {
        self.cmd_sub
            .receive()
            .map(|s| s.map(|s| *s))
            .map_err(|e| LinkError::Receive(format!("{e:?}")))
    }
}
