//! The neighbour table and Algorithm 1 around it.

use std::collections::VecDeque;

use proto::uav_to_uav::{Entry, status};
use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
use crate::message_box::{self, MessageBox};
use crate::report::{DuplicateId, IntervalReport, ReceiveReport};
use crate::select::{self, Rotation};
use crate::table::{Offer, Table};

/// Most other UAVs the table holds: `total_known` (own included) must fit a `u16`.
pub const MAX_OTHERS: usize = u16::MAX as usize - 1;

/// Own entries remembered to tell relayed copies of them from another board's entries.
const OWN_HISTORY: usize = 256;

/// Parameters of the fusion (serde: for scenario and payload config files; unknown keys are errors).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FusionConfig {
    /// Entries whose GPS time is older than this (s) are dropped, and refused on arrival.
    pub max_age_s: f64,
    /// Heartbeat period, s (1 s in the paper). Also the tolerance for entries stamped in the future
    /// and the age bucket of the heartbeat selection.
    pub interval_s: f64,
}

impl Default for FusionConfig {
    /// One heartbeat per second, entries dropped after 5 s (five missed heartbeats).
    fn default() -> Self {
        Self {
            max_age_s: 5.0,
            interval_s: 1.0,
        }
    }
}

/// One UAV's heartbeat fusion: its neighbour table, the MessageBox of the current interval and the
/// heartbeat it broadcasts. See the crate docs for the choices it makes.
#[derive(Clone, Debug)]
pub struct Fusion {
    own_id: u32,
    config: FusionConfig,
    own: Option<Entry>,
    /// Own entries produced within the maximum age, oldest first.
    own_history: VecDeque<Entry>,
    /// Latest entry of every other UAV.
    table: Table,
    message_box: MessageBox,
    /// Latest sim time seen; never goes back, so an entry once dropped for age cannot come back older.
    now_s: f64,
    valency: u16,
    updates: usize,
    rotation: Rotation,
    duplicate_seen_s: Option<f64>,
}

impl Fusion {
    /// A fusion for the UAV `own_id`.
    pub fn new(own_id: u32, config: FusionConfig) -> Result<Self, ConfigError> {
        let FusionConfig {
            max_age_s,
            interval_s,
        } = config;
        if !(interval_s.is_finite() && interval_s > 0.0) {
            return Err(ConfigError::BadInterval(interval_s));
        }
        if !(max_age_s.is_finite() && max_age_s > 0.0) {
            return Err(ConfigError::BadMaxAge(max_age_s));
        }
        if max_age_s < interval_s {
            return Err(ConfigError::MaxAgeBelowInterval {
                max_age_s,
                interval_s,
            });
        }
        Ok(Self {
            own_id,
            config,
            own: None,
            own_history: VecDeque::new(),
            table: Table::default(),
            message_box: MessageBox::new(),
            now_s: f64::NEG_INFINITY,
            valency: 0,
            updates: 0,
            rotation: Rotation::default(),
            duplicate_seen_s: None,
        })
    }

    /// A heartbeat datagram from `sender` (already authenticated) arrived at sim time `now_s`.
    ///
    /// The sender goes into the MessageBox of the interval; every entry is folded into the table at
    /// once (Algorithm 1 computed online), so the avoidance sees the freshest information without
    /// waiting for the end of the interval (see the crate docs).
    pub fn receive(&mut self, now_s: f64, sender: u32, entries: &[Entry]) -> ReceiveReport {
        let now = self.advance(now_s);
        let mut report = ReceiveReport::default();
        if sender == self.own_id {
            let own_entries = entries.iter().filter(|e| e.id == self.own_id);
            let mut any = false;
            let mut all_ours = true;
            for e in own_entries {
                any = true;
                all_ours &= self.produced(e);
            }
            if any && all_ours {
                report.own_echo = true;
                return report;
            }
            report.conflict = Some(DuplicateId::SenderIsOwnId);
            self.duplicate_seen_s = Some(now);
        } else {
            self.message_box.heard(sender, entries.len());
        }
        let max_future = now + self.config.interval_s;
        for e in entries {
            if !message_box::is_finite(e) {
                report.invalid += 1;
            } else if e.gps_time_s > max_future {
                report.future += 1;
            } else if now - e.gps_time_s > self.config.max_age_s {
                report.stale += 1;
            } else if e.id == self.own_id {
                if self.is_foreign_own(e) {
                    report.conflict.get_or_insert(DuplicateId::ForeignOwnEntry {
                        gps_time_s: e.gps_time_s,
                    });
                    self.duplicate_seen_s = Some(now);
                } else {
                    report.own_relayed += 1;
                }
            } else {
                match self.table.offer(e, MAX_OTHERS) {
                    Offer::Updated => report.updated += 1,
                    Offer::NotNewer => report.not_newer += 1,
                    Offer::Full => report.over_capacity += 1,
                }
            }
        }
        self.updates += report.updated;
        report
    }

    /// The own entry from the own sensors; it always wins for the own id. Its `id` is set to the
    /// own id; an entry with a non-finite number is ignored (the last good one stays, and ages).
    pub fn update_own(&mut self, own: Entry) {
        if !message_box::is_finite(&own) {
            return;
        }
        let own = Entry {
            id: self.own_id,
            ..own
        };
        self.own_history.push_back(own);
        if self.own_history.len() > OWN_HISTORY {
            self.own_history.pop_front();
        }
        self.own = Some(own);
    }

    /// End of a heartbeat interval at sim time `now_s`: the valency becomes the number of distinct
    /// senders heard in the interval, entries older than the maximum age are dropped, and the
    /// MessageBox is emptied for the next interval.
    pub fn end_interval(&mut self, now_s: f64) -> IntervalReport {
        let now = self.advance(now_s);
        let max_age = self.config.max_age_s;
        let dropped = self.table.drop_where(|e| now - e.gps_time_s > max_age);
        if let Some(latest) = self.own.map(|o| o.gps_time_s) {
            while self.own_history.len() > 1
                && self
                    .own_history
                    .front()
                    .is_some_and(|o| latest - o.gps_time_s > max_age)
            {
                self.own_history.pop_front();
            }
        }
        self.valency = u16::try_from(self.message_box.sender_count()).unwrap_or(u16::MAX);
        let report = IntervalReport {
            valency: self.valency,
            total_known: self.total_known(),
            entries_received: self.message_box.entries(),
            updates: self.updates,
            dropped,
        };
        self.message_box.clear();
        self.updates = 0;
        report
    }

    /// The fused heartbeat to broadcast: the own entry first (valency and total filled, and
    /// [`status::DUPLICATE_ID`] while a conflict is recent), then at most `max_entries - 1` others.
    /// When not all fit, a rotating selection (see [`select`](crate::select)). Empty before the
    /// first [`update_own`](Self::update_own) or when `max_entries` is 0.
    pub fn heartbeat(&mut self, max_entries: usize) -> Vec<Entry> {
        let Some(own) = self.own else {
            return Vec::new();
        };
        if max_entries == 0 {
            return Vec::new();
        }
        let mut first = Entry {
            valency: self.valency,
            total_known: self.total_known(),
            ..own
        };
        if self.duplicate_id_conflict() {
            first.status |= status::DUPLICATE_ID;
        }
        let (now, max_age) = (self.now_s, self.config.max_age_s);
        let others: Vec<&Entry> = self
            .table
            .entries()
            .iter()
            .filter(|e| now - e.gps_time_s <= max_age)
            .collect();
        let chosen = select::select(
            others,
            max_entries - 1,
            own.position,
            now,
            self.config.interval_s,
            &mut self.rotation,
        );
        let mut out = Vec::with_capacity(chosen.len() + 1);
        out.push(first);
        out.extend(chosen.into_iter().copied());
        out
    }

    /// Other UAVs known and not older than the maximum age at `now_s`, each with the age of its
    /// information `now_s - gps_time_s` in seconds (slightly negative for a sender whose clock is
    /// ahead), for the avoidance to extrapolate by velocity × age. Arbitrary order.
    pub fn neighbours(&self, now_s: f64) -> impl Iterator<Item = (&Entry, f64)> {
        let max_age = self.config.max_age_s;
        self.table.entries().iter().filter_map(move |e| {
            let age = now_s - e.gps_time_s;
            (age <= max_age).then_some((e, age))
        })
    }

    /// The latest entry known for `id` (the own entry for the own id).
    pub fn get(&self, id: u32) -> Option<&Entry> {
        if id == self.own_id {
            self.own.as_ref()
        } else {
            self.table.get(id)
        }
    }

    /// Distinct direct senders heard in the last completed interval.
    pub fn valency(&self) -> u16 {
        self.valency
    }

    /// UAVs known, this one included.
    pub fn total_known(&self) -> u16 {
        u16::try_from(self.table.len() + 1).unwrap_or(u16::MAX)
    }

    /// Whether another board was seen using this UAV's id within the maximum age.
    pub fn duplicate_id_conflict(&self) -> bool {
        self.duplicate_seen_s
            .is_some_and(|t| self.now_s - t <= self.config.max_age_s)
    }

    /// This UAV's id.
    pub fn own_id(&self) -> u32 {
        self.own_id
    }

    /// The configuration.
    pub fn config(&self) -> FusionConfig {
        self.config
    }

    /// Changes the configuration (a new mission's rates), keeping what is known; refused, and
    /// nothing changed, if `new` is invalid for the same reasons as in [`Fusion::new`].
    pub fn set_config(&mut self, new: FusionConfig) -> Result<(), ConfigError> {
        Self::new(self.own_id, new)?;
        self.config = new;
        Ok(())
    }

    /// The heartbeats received so far in the current interval.
    pub fn message_box(&self) -> &MessageBox {
        &self.message_box
    }

    /// The latest sim time seen by `receive` or `end_interval` (never decreases).
    pub fn now_s(&self) -> f64 {
        self.now_s
    }

    fn advance(&mut self, now_s: f64) -> f64 {
        if now_s.is_finite() && now_s > self.now_s {
            self.now_s = now_s;
        }
        self.now_s
    }

    /// Whether this UAV produced `e` (an entry for its id); fields the heartbeat fills in
    /// (valency, total, status) are not compared.
    fn produced(&self, e: &Entry) -> bool {
        self.own_history.iter().any(|o| {
            o.gps_time_s.to_bits() == e.gps_time_s.to_bits()
                && o.position == e.position
                && o.velocity == e.velocity
        })
    }

    /// An entry for the own id that another board must have made: within the span of the own
    /// history (older ones may be this UAV's own from before a restart) and not produced here.
    fn is_foreign_own(&self, e: &Entry) -> bool {
        let Some(oldest) = self.own_history.front() else {
            return false;
        };
        e.gps_time_s >= oldest.gps_time_s && !self.produced(e)
    }
}
