//! Errors, one enum per kind of operation.

use std::path::PathBuf;

/// Why a [`Namespace`](crate::Namespace) name was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NamespaceError {
    /// The name is empty or longer than [`Namespace::MAX_LEN`](crate::Namespace::MAX_LEN)
    /// characters (longer names would overflow the 108-byte Unix socket paths iceoryx2 uses).
    #[error("namespace must be 1 to {max} characters long, got {len}")]
    Length {
        /// Length of the refused name.
        len: usize,
        /// The maximum length.
        max: usize,
    },
    /// The name holds a character other than ASCII letters, digits and `-`, or starts with `-`.
    #[error(
        "namespace {0:?} may only hold ASCII letters, digits and '-' and must start with a letter or digit"
    )]
    Characters(String),
}

/// Why an endpoint of the link could not be opened, created or bound.
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    /// The iceoryx2 node, service or port could not be created; the text is iceoryx2's reason.
    #[error("iceoryx2 {what} for {service:?}: {reason}")]
    Iceoryx {
        /// What was being made (node, service, publisher, ...).
        what: &'static str,
        /// The service name involved (empty for a node).
        service: String,
        /// iceoryx2's error, formatted.
        reason: String,
    },
    /// Another process (or another endpoint in this one) already holds this side of this UAV's
    /// link: two plants, or two payloads with the same id, in one namespace.
    #[error("the {side} side of UAV {id}'s link in namespace {namespace} is already taken")]
    AlreadyTaken {
        /// `"plant"` or `"payload"`.
        side: &'static str,
        /// The UAV id.
        id: u32,
        /// The namespace.
        namespace: String,
    },
    /// A UDP socket could not be created, bound or connected.
    #[error("UDP socket {addr}: {source}")]
    Socket {
        /// The address involved.
        addr: String,
        /// The OS error.
        source: std::io::Error,
    },
}

/// Why a send, receive or wait on an open link failed.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// iceoryx2 refused to send a sample or a notification; the text is iceoryx2's reason.
    #[error("iceoryx2 send failed: {0}")]
    Send(String),
    /// iceoryx2 failed to receive a sample or to wait for a notification.
    #[error("iceoryx2 receive failed: {0}")]
    Receive(String),
    /// A signal interrupted a blocking wait; the caller decides whether to wait again or stop.
    #[error("wait interrupted by a signal")]
    Interrupted,
    /// The other end of an in-process link was dropped: nothing will ever arrive.
    #[error("the other end of the in-process link is gone")]
    Disconnected,
    /// A message could not be put on the wire (proto refuses non-finite numbers, which the
    /// receiver would refuse too).
    #[error("cannot encode for the wire: {0}")]
    Encode(String),
    /// A UDP send or receive failed at the OS level.
    #[error("UDP: {0}")]
    Io(#[from] std::io::Error),
}

/// Why stale iceoryx2 resources could not be listed or removed.
#[derive(Debug, thiserror::Error)]
pub enum CleanupError {
    /// iceoryx2 could not list the nodes of a namespace.
    #[error("listing iceoryx2 nodes of namespace {namespace}: {reason}")]
    List {
        /// The namespace.
        namespace: String,
        /// iceoryx2's error, formatted.
        reason: String,
    },
    /// A leftover file could not be read or removed.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
}
