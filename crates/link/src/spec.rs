//! Choosing a payload's transport from the command line: `shm:<namespace>` or
//! `udp:<plant bridge address>`.

use std::fmt;
use std::net::{SocketAddr, ToSocketAddrs};
use std::str::FromStr;

use crate::error::OpenError;
use crate::shm::ShmPayloadLink;
use crate::udp::UdpPayloadLink;
use crate::{Namespace, NamespaceError, PayloadLink};

/// Where a payload finds its plant, as given on the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LinkSpec {
    /// `shm:<namespace>`: iceoryx2 on this machine, in the run's namespace.
    Shm(Namespace),
    /// `udp:<host>:<port>`: the plant's UDP bridge, for a remote board.
    Udp(SocketAddr),
}

/// Why a link spec could not be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SpecError {
    /// Neither `shm:` nor `udp:` in front.
    #[error("link {0:?} must be shm:<namespace> or udp:<host>:<port>")]
    Scheme(String),
    /// The namespace after `shm:` is not valid.
    #[error("link {spec:?}: {source}")]
    Namespace {
        /// The whole spec.
        spec: String,
        /// Why the namespace was refused.
        source: NamespaceError,
    },
    /// The address after `udp:` does not resolve to a socket address.
    #[error("link {0:?}: not a <host>:<port> address")]
    Address(String),
}

impl FromStr for LinkSpec {
    type Err = SpecError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if let Some(ns) = s.strip_prefix("shm:") {
            return Namespace::new(ns)
                .map(LinkSpec::Shm)
                .map_err(|source| SpecError::Namespace {
                    spec: s.to_owned(),
                    source,
                });
        }
        if let Some(addr) = s.strip_prefix("udp:") {
            return addr
                .to_socket_addrs()
                .ok()
                .and_then(|mut a| a.next())
                .map(LinkSpec::Udp)
                .ok_or_else(|| SpecError::Address(s.to_owned()));
        }
        Err(SpecError::Scheme(s.to_owned()))
    }
}

impl fmt::Display for LinkSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinkSpec::Shm(ns) => write!(f, "shm:{ns}"),
            LinkSpec::Udp(a) => write!(f, "udp:{a}"),
        }
    }
}

impl LinkSpec {
    /// Opens UAV `id`'s payload side; `key` signs the UDP bridge (unused for shared memory,
    /// which only processes of this machine's user can reach).
    pub fn open_payload(
        &self,
        id: u32,
        key: Option<proto::Key>,
    ) -> Result<Box<dyn PayloadLink + Send>, OpenError> {
        Ok(match self {
            LinkSpec::Shm(ns) => Box::new(ShmPayloadLink::open(ns, id)?),
            LinkSpec::Udp(addr) => Box::new(UdpPayloadLink::connect(*addr, id, key)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_prints_both_schemes() {
        for s in ["shm:hil-1-abc", "udp:127.0.0.1:47000"] {
            let spec: LinkSpec = s.parse().unwrap();
            assert_eq!(spec.to_string(), s);
        }
        assert!(matches!(
            "tcp:1.2.3.4:5".parse::<LinkSpec>(),
            Err(SpecError::Scheme(_))
        ));
        assert!(matches!(
            "shm:a_b".parse::<LinkSpec>(),
            Err(SpecError::Namespace { .. })
        ));
        assert!(matches!(
            "udp:nowhere".parse::<LinkSpec>(),
            Err(SpecError::Address(_))
        ));
    }
}
