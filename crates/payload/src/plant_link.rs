//! Opening the plant link: iceoryx2 shared memory on the bench PC, or the UDP bridge on a board.

use std::thread;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use link::PayloadLink;

use crate::cli::PlantAddr;

/// How long to wait for the plant to come up before giving up.
const OPEN_TIMEOUT: Duration = Duration::from_secs(20);

/// The payload's end of the plant link for UAV `id`.
pub fn open(
    addr: &PlantAddr,
    namespace: &str,
    id: u32,
    key: Option<proto::Key>,
) -> Result<Box<dyn PayloadLink>> {
    match addr {
        PlantAddr::Shm => {
            let ns = link::Namespace::new(namespace)
                .with_context(|| format!("--namespace {namespace}"))?;
            let started = Instant::now();
            loop {
                match link::shm::ShmPayloadLink::open(&ns, id) {
                    Ok(l) => return Ok(Box::new(l)),
                    // The plant may still be starting: its services appear when it is up.
                    Err(e) if started.elapsed() < OPEN_TIMEOUT => {
                        tracing::debug!(error = %e, "plant not up yet");
                        thread::sleep(Duration::from_millis(100));
                    }
                    Err(e) => bail!(
                        "no plant services for UAV {id} in namespace {namespace} after {}s: {e}",
                        OPEN_TIMEOUT.as_secs()
                    ),
                }
            }
        }
        PlantAddr::Udp(plant) => Ok(Box::new(
            link::udp::UdpPayloadLink::connect(*plant, id, key)
                .with_context(|| format!("plant bridge at {plant}"))?,
        )),
    }
}
