//! The plant link over iceoryx2 shared memory, for payloads on the plant's machine.
//!
//! Per UAV there are two publish-subscribe services, `<ns>/uav/<id>/state` (plant → payload) and
//! `<ns>/uav/<id>/cmd` (payload → plant), and an event service of the same name beside each: the
//! sender notifies after every sample, so the receiving side sleeps in an iceoryx2 `Listener`
//! instead of polling. Both sides open-or-create with the same settings, so they may start in
//! any order.

use std::time::{Duration, Instant};

use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::{Publisher, PublisherCreateError};
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::{event, publish_subscribe};

use crate::error::{LinkError, OpenError};
use crate::{
    LinkStats, Namespace, PayloadLink, PlantEndpoint, StateSample, VelocityCommand, time_left,
};

/// The iceoryx2 service flavour: inter-process, with thread-safe ports so that links are `Send`
/// and a driver may move them to another thread (plain `ipc::Service` ports are `!Send`).
pub(crate) type Svc = ipc_threadsafe::Service;

/// Samples a subscriber keeps before the oldest is overwritten. State samples are read as
/// "latest wins", so this only bounds how many are counted as superseded per read.
pub const STATE_QUEUE_DEPTH: usize = 4;
/// Commands the plant side keeps before the oldest is overwritten: 4 s of commands at 4 Hz.
pub const COMMAND_QUEUE_DEPTH: usize = 16;
/// Subscribers per service: the link's own receiver, and spares.
const MAX_SUBSCRIBERS: usize = 4;

/// Payload side of one UAV's link over iceoryx2.
#[derive(Debug)]
pub struct ShmPayloadLink {
    state_sub: Subscriber<Svc, StateSample, ()>,
    state_listener: Listener<Svc>,
    cmd_pub: Publisher<Svc, VelocityCommand, ()>,
    cmd_notifier: Notifier<Svc>,
    stats: LinkStats,
    // Dropped after the ports above (fields drop in order), then the namespace is swept.
    _node: Node<Svc>,
    _sweep: Sweep,
}

/// Plant side of one UAV's link over iceoryx2.
#[derive(Debug)]
pub struct ShmPlantEndpoint {
    state_pub: Publisher<Svc, StateSample, ()>,
    state_notifier: Notifier<Svc>,
    cmd_sub: Subscriber<Svc, VelocityCommand, ()>,
    cmd_listener: Listener<Svc>,
    stats: LinkStats,
    _node: Node<Svc>,
    _sweep: Sweep,
}

impl ShmPayloadLink {
    /// Opens (or creates, if the plant is not up yet) UAV `id`'s link in namespace `ns`.
    /// Fails with [`OpenError::AlreadyTaken`] if another payload already holds this UAV.
    pub fn open(ns: &Namespace, id: u32) -> Result<Self, OpenError> {
        let node = node(ns, &format!("payload-{id}"))?;
        let (state, state_ev) = state_services(&node, ns, id)?;
        let (cmd, cmd_ev) = cmd_services(&node, ns, id)?;
        let cmd_pub = cmd.publisher_builder().create().map_err(|e| match e {
            PublisherCreateError::ExceedsMaxSupportedPublishers => OpenError::AlreadyTaken {
                side: "payload",
                id,
                namespace: ns.to_string(),
            },
            e => port_err("publisher", &ns.cmd_service(id), e),
        })?;
        Ok(Self {
            state_sub: state
                .subscriber_builder()
                .create()
                .map_err(|e| port_err("subscriber", &ns.state_service(id), e))?,
            state_listener: state_ev
                .listener_builder()
                .create()
                .map_err(|e| port_err("listener", &ns.state_service(id), e))?,
            cmd_pub,
            cmd_notifier: cmd_ev
                .notifier_builder()
                .create()
                .map_err(|e| port_err("notifier", &ns.cmd_service(id), e))?,
            stats: LinkStats::default(),
            _node: node,
            _sweep: Sweep(ns.clone()),
        })
    }
}

impl ShmPlantEndpoint {
    /// Creates (or opens, if the payload is up first) UAV `id`'s link in namespace `ns`.
    /// Fails with [`OpenError::AlreadyTaken`] if another plant already serves this UAV.
    pub fn create(ns: &Namespace, id: u32) -> Result<Self, OpenError> {
        let node = node(ns, &format!("plant-{id}"))?;
        let (state, state_ev) = state_services(&node, ns, id)?;
        let (cmd, cmd_ev) = cmd_services(&node, ns, id)?;
        let state_pub = state.publisher_builder().create().map_err(|e| match e {
            PublisherCreateError::ExceedsMaxSupportedPublishers => OpenError::AlreadyTaken {
                side: "plant",
                id,
                namespace: ns.to_string(),
            },
            e => port_err("publisher", &ns.state_service(id), e),
        })?;
        Ok(Self {
            state_pub,
            state_notifier: state_ev
                .notifier_builder()
                .create()
                .map_err(|e| port_err("notifier", &ns.state_service(id), e))?,
            cmd_sub: cmd
                .subscriber_builder()
                .create()
                .map_err(|e| port_err("subscriber", &ns.cmd_service(id), e))?,
            cmd_listener: cmd_ev
                .listener_builder()
                .create()
                .map_err(|e| port_err("listener", &ns.cmd_service(id), e))?,
            stats: LinkStats::default(),
            _node: node,
            _sweep: Sweep(ns.clone()),
        })
    }
}

impl PayloadLink for ShmPayloadLink {
    fn try_recv_state(&mut self) -> Result<Option<StateSample>, LinkError> {
        let mut latest = None;
        while let Some(sample) = self
            .state_sub
            .receive()
            .map_err(|e| LinkError::Receive(format!("{e:?}")))?
        {
            if latest.is_some() {
                self.stats.superseded += 1;
            }
            latest = Some(*sample);
        }
        if latest.is_some() {
            self.stats.received += 1;
        }
        Ok(latest)
    }

    fn wait_state(&mut self, timeout: Duration) -> Result<Option<StateSample>, LinkError> {
        let deadline = Instant::now().checked_add(timeout);
        loop {
            // Drain wake-ups first: one left over from a sample already read must not end
            // this wait early; one that arrives after the drain is for a sample we will see.
            drain(&self.state_listener)?;
            if let Some(s) = self.try_recv_state()? {
                return Ok(Some(s));
            }
            let Some(left) = time_left(deadline) else {
                return Ok(None);
            };
            wait(&self.state_listener, left)?;
        }
    }

    fn send_command(&mut self, cmd: &VelocityCommand) -> Result<(), LinkError> {
        self.cmd_pub
            .send_copy(*cmd)
            .map_err(|e| LinkError::Send(format!("{e:?}")))?;
        self.cmd_notifier
            .notify()
            .map_err(|e| LinkError::Send(format!("{e:?}")))?;
        self.stats.sent += 1;
        Ok(())
    }

    fn stats(&self) -> LinkStats {
        self.stats
    }
}

impl PlantEndpoint for ShmPlantEndpoint {
    fn publish_state(&mut self, s: &StateSample) -> Result<(), LinkError> {
        self.state_pub
            .send_copy(*s)
            .map_err(|e| LinkError::Send(format!("{e:?}")))?;
        self.state_notifier
            .notify()
            .map_err(|e| LinkError::Send(format!("{e:?}")))?;
        self.stats.sent += 1;
        Ok(())
    }

    fn try_recv_command(&mut self) -> Result<Option<VelocityCommand>, LinkError> {
        let cmd = self
            .cmd_sub
            .receive()
            .map_err(|e| LinkError::Receive(format!("{e:?}")))?
            .map(|s| *s);
        if cmd.is_some() {
            self.stats.received += 1;
        }
        Ok(cmd)
    }

    fn wait_command(&mut self, timeout: Duration) -> Result<Option<VelocityCommand>, LinkError> {
        let deadline = Instant::now().checked_add(timeout);
        loop {
            if let Some(c) = self.try_recv_command()? {
                return Ok(Some(c));
            }
            // Commands are read one at a time, so a wake-up may stand for several: only drain
            // once the queue is empty, then re-check before sleeping.
            drain(&self.cmd_listener)?;
            if let Some(c) = self.try_recv_command()? {
                return Ok(Some(c));
            }
            let Some(left) = time_left(deadline) else {
                return Ok(None);
            };
            wait(&self.cmd_listener, left)?;
        }
    }

    fn stats(&self) -> LinkStats {
        self.stats
    }
}

/// Sweeps the namespace when an endpoint is dropped: the last endpoint of a run removes the
/// files iceoryx2 leaves behind even after a clean shutdown.
#[derive(Debug)]
struct Sweep(Namespace);

impl Drop for Sweep {
    fn drop(&mut self) {
        self.0.collect_garbage();
    }
}

fn node(ns: &Namespace, role: &str) -> Result<Node<Svc>, OpenError> {
    let name = NodeName::new(&format!("{ns}/{role}")).map_err(|e| OpenError::Iceoryx {
        what: "node name",
        service: String::new(),
        reason: format!("{e:?}"),
    })?;
    NodeBuilder::new()
        .name(&name)
        .config(&ns.iceoryx2_config())
        // Signals belong to the driver (Ctrl-C, `hil run` stopping a child), not to the link.
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<Svc>()
        .map_err(|e| OpenError::Iceoryx {
            what: "node",
            service: String::new(),
            reason: format!("{e:?}"),
        })
        .inspect(|_| ns.make_private())
}

type Services<T> = (
    publish_subscribe::PortFactory<Svc, T, ()>,
    event::PortFactory<Svc>,
);

fn state_services(
    node: &Node<Svc>,
    ns: &Namespace,
    id: u32,
) -> Result<Services<StateSample>, OpenError> {
    services(node, &ns.state_service(id), STATE_QUEUE_DEPTH, 0)
}

fn cmd_services(
    node: &Node<Svc>,
    ns: &Namespace,
    id: u32,
) -> Result<Services<VelocityCommand>, OpenError> {
    // A history of one: a payload's first command, sent while its publisher's connection to
    // the plant's subscriber is still being set up, was lost in about one run of two; the
    // history hands it over when the connection is made.
    services(node, &ns.cmd_service(id), COMMAND_QUEUE_DEPTH, 1)
}

/// The publish-subscribe service and its event service. Both sides ask for the same settings,
/// since iceoryx2 refuses to open a service with settings it cannot honour.
fn services<T: std::fmt::Debug + ZeroCopySend + 'static>(
    node: &Node<Svc>,
    name: &str,
    depth: usize,
    history: usize,
) -> Result<Services<T>, OpenError> {
    let sname = ServiceName::new(name).map_err(|e| port_err("service name", name, e))?;
    let pubsub = node
        .service_builder(&sname)
        .publish_subscribe::<T>()
        .max_publishers(1)
        .max_subscribers(MAX_SUBSCRIBERS)
        .subscriber_max_buffer_size(depth)
        .history_size(history)
        .enable_safe_overflow(true)
        .open_or_create()
        .map_err(|e| port_err("publish-subscribe service", name, e))?;
    let ev = node
        .service_builder(&sname)
        .event()
        .open_or_create()
        .map_err(|e| port_err("event service", name, e))?;
    Ok((pubsub, ev))
}

fn port_err(what: &'static str, service: &str, e: impl std::fmt::Debug) -> OpenError {
    OpenError::Iceoryx {
        what,
        service: service.to_owned(),
        reason: format!("{e:?}"),
    }
}

fn drain(listener: &Listener<Svc>) -> Result<(), LinkError> {
    listener
        .try_wait(|_| {})
        .map(|_| ())
        .map_err(|e| LinkError::Receive(format!("{e:?}")))
}

fn wait(listener: &Listener<Svc>, timeout: Duration) -> Result<(), LinkError> {
    use iceoryx2::port::listener::ListenerWaitError;
    match listener.timed_wait(|_| {}, timeout) {
        Ok(_) => Ok(()),
        Err(ListenerWaitError::InterruptSignal) => Err(LinkError::Interrupted),
        Err(e) => Err(LinkError::Receive(format!("{e:?}"))),
    }
}
