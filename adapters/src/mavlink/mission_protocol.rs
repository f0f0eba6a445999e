//! The MAVLink mission upload protocol as two state machines with no sockets
//! (<https://mavlink.io/en/services/mission.html>): [`UploadSender`], the ground-station side
//! that [`super::upload`] drives, and [`UploadReceiver`], the vehicle side that
//! [`super::endpoint`] drives. Both take the messages they hear (and, for the receiver, the
//! time) and say what to send; the callers own the sockets, the clocks of the sender and the
//! counts. So every rule is unit-tested on in-memory messages.
//!
//! The rules that make an upload trustworthy:
//! - the sender takes a MISSION_REQUEST(_INT) or MISSION_ACK only from the target system *and*
//!   component, and only when it is addressed to us (or to every system, 0);
//! - it takes MAV_MISSION_ACCEPTED only after the last item was requested (an ACCEPTED straight
//!   after MISSION_COUNT, a stale ack of an earlier upload, is ignored); any other result ends
//!   the upload as a refusal;
//! - the receiver holds one upload at a time: a MISSION_COUNT from another peer while an upload
//!   is in progress is refused with MAV_MISSION_DENIED, and the upload goes on.

use super::mission_wire::to_item_int;
use crate::error::AdapterError;
use crate::mission::MissionItem;
use ::mavlink::dialects::common::{MavMessage, MavMissionResult, MavMissionType, MISSION_COUNT_DATA};
use serde::Serialize;
use std::time::{Duration, Instant};

/// Most items a mission can have: MISSION_COUNT's `count` is a `u16`.
pub const MAX_MISSION_ITEMS: usize = u16::MAX as usize;

/// How an upload ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum UploadOutcome {
    /// The vehicle acknowledged with MAV_MISSION_ACCEPTED after the last item was requested.
    Accepted {
        /// Items uploaded.
        items: usize,
    },
    /// The vehicle acknowledged with another MAV_MISSION_RESULT.
    Refused {
        /// The result's name, e.g. `MAV_MISSION_NO_SPACE`.
        result: String,
    },
    /// No answer within the bounds.
    TimedOut {
        /// What we were waiting for.
        waiting_for: String,
    },
}

/// What the sender makes of a message.
#[derive(Debug, Clone, PartialEq)]
pub enum SenderStep {
    /// Send this (the requested item; boxed, a MAVLink message being large).
    Send(Box<MavMessage>),
    /// The upload has ended.
    Finished(UploadOutcome),
    /// Not for this upload (another sender, another mission type, an ack too early): nothing
    /// to do.
    Ignored,
}

/// The ground-station side of one upload.
#[derive(Debug, Clone)]
pub struct UploadSender<'a> {
    items: &'a [MissionItem],
    target: (u8, u8),
    own_system: u8,
    /// The highest item the vehicle has requested.
    highest_requested: Option<usize>,
    last: MavMessage,
}

impl<'a> UploadSender<'a> {
    /// An upload of `items` to `target` (system, component) from our system `own_system`; its
    /// first message is [`UploadSender::last`], the MISSION_COUNT.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] for more than [`MAX_MISSION_ITEMS`] items.
    pub fn new(items: &'a [MissionItem], target: (u8, u8), own_system: u8) -> Result<Self, AdapterError> {
        let count = u16::try_from(items.len()).map_err(|_| {
            AdapterError::invalid(
                "items",
                items.len(),
                format!("more than {MAX_MISSION_ITEMS} items (MISSION_COUNT is 16 bits)"),
            )
        })?;
        let last = MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
            count,
            target_system: target.0,
            target_component: target.1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
            opaque_id: 0,
        });
        Ok(UploadSender {
            items,
            target,
            own_system,
            highest_requested: None,
            last,
        })
    }

    /// The message sent last: what to send again after a time-out (MISSION_COUNT first).
    pub fn last(&self) -> &MavMessage {
        &self.last
    }

    /// What the upload waits for, for a time-out's report.
    pub fn waiting_for(&self) -> String {
        let next = self.highest_requested.map_or(0, |h| h + 1);
        if next >= self.items.len() {
            "MISSION_ACK".to_string()
        } else {
            format!("MISSION_REQUEST_INT for item {next}")
        }
    }

    /// Whether the vehicle has requested the last item (an ACCEPTED ack is taken from then on).
    pub fn last_item_requested(&self) -> bool {
        self.items.is_empty() || self.highest_requested.is_some_and(|h| h + 1 == self.items.len())
    }

    /// What to do with `message`, heard from `from` (system, component).
    pub fn on_message(&mut self, from: (u8, u8), message: &MavMessage) -> SenderStep {
        if from != self.target {
            return SenderStep::Ignored;
        }
        let mission = MavMissionType::MAV_MISSION_TYPE_MISSION;
        let for_us = |system: u8| system == 0 || system == self.own_system;
        let requested = match message {
            MavMessage::MISSION_REQUEST_INT(r) if r.mission_type == mission && for_us(r.target_system) => {
                r.seq
            }
            MavMessage::MISSION_REQUEST(r) if r.mission_type == mission && for_us(r.target_system) => r.seq,
            MavMessage::MISSION_ACK(a) if a.mission_type == mission && for_us(a.target_system) => {
                if a.mavtype != MavMissionResult::MAV_MISSION_ACCEPTED {
                    return SenderStep::Finished(UploadOutcome::Refused {
                        result: format!("{:?}", a.mavtype),
                    });
                }
                if !self.last_item_requested() {
                    // Accepted before it asked for every item: not an answer to this upload.
                    return SenderStep::Ignored;
                }
                return SenderStep::Finished(UploadOutcome::Accepted {
                    items: self.items.len(),
                });
            }
            _ => return SenderStep::Ignored,
        };
        let Some(item) = self.items.get(usize::from(requested)) else {
            return SenderStep::Ignored;
        };
        let seq = usize::from(requested);
        self.highest_requested = Some(self.highest_requested.map_or(seq, |h| h.max(seq)));
        self.last = to_item_int(item, requested, self.target);
        SenderStep::Send(Box::new(self.last.clone()))
    }
}

/// What the receiver asks its caller to do.
#[derive(Debug, Clone, PartialEq)]
pub enum ReceiverAction<P> {
    /// Send MISSION_REQUEST_INT for item `seq` to `peer`.
    Request {
        /// The peer uploading.
        peer: P,
        /// The item wanted.
        seq: u16,
    },
    /// Store (and fly) `items`, then send MAV_MISSION_ACCEPTED to `peer`.
    Accept {
        /// The peer that uploaded.
        peer: P,
        /// The whole mission.
        items: Vec<MissionItem>,
    },
    /// Send MAV_MISSION_ACCEPTED to `peer` again (our ack was lost: it re-sent the last item).
    AckAgain {
        /// The peer.
        peer: P,
    },
    /// Send MISSION_ACK with `result` to `peer`: its upload is refused.
    Refuse {
        /// The peer.
        peer: P,
        /// Why: MAV_MISSION_NO_SPACE (over capacity), MAV_MISSION_DENIED (another upload is in
        /// progress).
        result: MavMissionResult,
    },
    /// The upload from `peer` stopped answering and is abandoned.
    Abandoned {
        /// The peer.
        peer: P,
    },
}

/// Settings of the vehicle side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReceiverConfig {
    /// Most items an upload may have; more are refused with MAV_MISSION_NO_SPACE.
    pub capacity: usize,
    /// Wait for the next item before requesting it again.
    pub resend_timeout: Duration,
    /// Requests again before the upload is abandoned.
    pub max_resends: u32,
}

#[derive(Debug, Clone)]
struct Receiving<P> {
    peer: P,
    count: usize,
    items: Vec<MissionItem>,
    deadline: Instant,
    resends: u32,
}

/// The vehicle side of the upload protocol, for peers identified by `P` (an address).
#[derive(Debug, Clone)]
pub struct UploadReceiver<P> {
    config: ReceiverConfig,
    receiving: Option<Receiving<P>>,
    /// The last upload accepted: its peer and item count (to answer a re-sent last item).
    last_accepted: Option<(P, usize)>,
}

impl<P: Copy + PartialEq> UploadReceiver<P> {
    /// A receiver with no upload in progress.
    pub fn new(config: ReceiverConfig) -> Self {
        UploadReceiver {
            config,
            receiving: None,
            last_accepted: None,
        }
    }

    /// The peer whose upload is in progress, if any.
    pub fn uploading_peer(&self) -> Option<P> {
        self.receiving.as_ref().map(|r| r.peer)
    }

    /// A MISSION_COUNT of `count` mission items from `peer` at `now`.
    pub fn on_count(&mut self, now: Instant, peer: P, count: usize) -> Vec<ReceiverAction<P>> {
        if let Some(r) = &self.receiving {
            if r.peer != peer {
                // One upload at a time: another peer's count does not take this one over.
                return vec![ReceiverAction::Refuse {
                    peer,
                    result: MavMissionResult::MAV_MISSION_DENIED,
                }];
            }
            if r.count == count {
                // A re-sent MISSION_COUNT: our request was lost; ask again.
                return vec![ReceiverAction::Request {
                    peer,
                    seq: r.items.len() as u16,
                }];
            }
        }
        // (The same peer with a new count starts again.)
        self.receiving = None;
        if count > self.config.capacity.min(MAX_MISSION_ITEMS) {
            return vec![ReceiverAction::Refuse {
                peer,
                result: MavMissionResult::MAV_MISSION_NO_SPACE,
            }];
        }
        if count == 0 {
            self.last_accepted = Some((peer, 0));
            return vec![ReceiverAction::Accept { peer, items: vec![] }];
        }
        self.last_accepted = None;
        self.receiving = Some(Receiving {
            peer,
            count,
            items: Vec::with_capacity(count),
            deadline: now + self.config.resend_timeout,
            resends: 0,
        });
        vec![ReceiverAction::Request { peer, seq: 0 }]
    }

    /// Item `seq` from `peer` at `now`.
    pub fn on_item(
        &mut self,
        now: Instant,
        peer: P,
        seq: usize,
        item: MissionItem,
    ) -> Vec<ReceiverAction<P>> {
        let Some(r) = &mut self.receiving else {
            // The last item again after we accepted: our ACK was lost; send it again.
            if self.last_accepted == Some((peer, seq + 1)) {
                return vec![ReceiverAction::AckAgain { peer }];
            }
            return vec![];
        };
        if r.peer != peer {
            return vec![];
        }
        if seq == r.items.len() {
            r.items.push(item);
            r.resends = 0;
            r.deadline = now + self.config.resend_timeout;
        }
        if r.items.len() == r.count {
            let items = std::mem::take(&mut r.items);
            self.last_accepted = Some((peer, r.count));
            self.receiving = None;
            return vec![ReceiverAction::Accept { peer, items }];
        }
        vec![ReceiverAction::Request {
            peer,
            seq: r.items.len() as u16,
        }]
    }

    /// The time is `now`: requests the next item again once its wait is over, and abandons
    /// the upload after [`ReceiverConfig::max_resends`] requests in vain.
    pub fn on_tick(&mut self, now: Instant) -> Vec<ReceiverAction<P>> {
        let Some(r) = &mut self.receiving else {
            return vec![];
        };
        if now < r.deadline {
            return vec![];
        }
        let peer = r.peer;
        if r.resends >= self.config.max_resends {
            self.receiving = None;
            return vec![ReceiverAction::Abandoned { peer }];
        }
        r.resends += 1;
        r.deadline = now + self.config.resend_timeout;
        vec![ReceiverAction::Request {
            peer,
            seq: r.items.len() as u16,
        }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ::mavlink::dialects::common::{MavFrame, MISSION_ACK_DATA, MISSION_REQUEST_INT_DATA};

    fn item(k: u16) -> MissionItem {
        MissionItem {
            command: ::mavlink::dialects::common::MavCmd::MAV_CMD_NAV_WAYPOINT,
            frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
            current: k == 0,
            autocontinue: true,
            params: [0.0; 4],
            lat_deg: 47.0 + f64::from(k) * 1e-3,
            lon_deg: 8.0,
            alt_m: 100.0,
        }
    }

    const VEHICLE: (u8, u8) = (1, 1);
    const GCS: u8 = 255;

    fn request(seq: u16, to_system: u8) -> MavMessage {
        MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
            seq,
            target_system: to_system,
            target_component: 190,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        })
    }

    fn ack(result: MavMissionResult, to_system: u8) -> MavMessage {
        MavMessage::MISSION_ACK(MISSION_ACK_DATA {
            target_system: to_system,
            target_component: 190,
            mavtype: result,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
            opaque_id: 0,
        })
    }

    #[test]
    fn an_accepted_ack_counts_only_after_the_last_item_was_requested() {
        let items: Vec<MissionItem> = (0..3).map(item).collect();
        let mut s = UploadSender::new(&items, VEHICLE, GCS).unwrap();
        assert!(matches!(s.last(), MavMessage::MISSION_COUNT(c) if c.count == 3));
        // Straight after MISSION_COUNT: a stale ACCEPTED is not this upload's answer.
        assert_eq!(
            s.on_message(VEHICLE, &ack(MavMissionResult::MAV_MISSION_ACCEPTED, GCS)),
            SenderStep::Ignored
        );
        for seq in 0..2 {
            assert!(
                matches!(s.on_message(VEHICLE, &request(seq, GCS)), SenderStep::Send(m) if matches!(*m, MavMessage::MISSION_ITEM_INT(ref i) if i.seq == seq))
            );
            assert_eq!(
                s.on_message(VEHICLE, &ack(MavMissionResult::MAV_MISSION_ACCEPTED, GCS)),
                SenderStep::Ignored
            );
        }
        assert_eq!(s.waiting_for(), "MISSION_REQUEST_INT for item 2");
        assert!(matches!(
            s.on_message(VEHICLE, &request(2, GCS)),
            SenderStep::Send(_)
        ));
        assert_eq!(s.waiting_for(), "MISSION_ACK");
        assert_eq!(
            s.on_message(VEHICLE, &ack(MavMissionResult::MAV_MISSION_ACCEPTED, GCS)),
            SenderStep::Finished(UploadOutcome::Accepted { items: 3 })
        );
    }

    #[test]
    fn only_the_target_system_and_component_speaking_to_us_are_heard() {
        let items: Vec<MissionItem> = (0..2).map(item).collect();
        let mut s = UploadSender::new(&items, VEHICLE, GCS).unwrap();
        let refusal = ack(MavMissionResult::MAV_MISSION_NO_SPACE, GCS);
        // Another system, another component of the target, an ack for another ground station.
        assert_eq!(s.on_message((2, 1), &refusal), SenderStep::Ignored);
        assert_eq!(s.on_message((1, 154), &refusal), SenderStep::Ignored);
        assert_eq!(
            s.on_message(VEHICLE, &ack(MavMissionResult::MAV_MISSION_NO_SPACE, 42)),
            SenderStep::Ignored
        );
        assert_eq!(s.on_message((2, 1), &request(0, GCS)), SenderStep::Ignored);
        assert_eq!(
            s.on_message(VEHICLE, &request(5, GCS)),
            SenderStep::Ignored,
            "beyond the mission"
        );
        // The target's own refusal, to us (or to every system) ends the upload.
        assert_eq!(
            s.on_message(VEHICLE, &ack(MavMissionResult::MAV_MISSION_NO_SPACE, 0)),
            SenderStep::Finished(UploadOutcome::Refused {
                result: "MAV_MISSION_NO_SPACE".into()
            })
        );
    }

    #[test]
    fn an_empty_mission_is_accepted_at_once_and_too_many_items_are_an_error() {
        let mut s = UploadSender::new(&[], VEHICLE, GCS).unwrap();
        assert_eq!(
            s.on_message(VEHICLE, &ack(MavMissionResult::MAV_MISSION_ACCEPTED, GCS)),
            SenderStep::Finished(UploadOutcome::Accepted { items: 0 })
        );
        let many = vec![item(0); MAX_MISSION_ITEMS + 1];
        let e = UploadSender::new(&many, VEHICLE, GCS).unwrap_err();
        assert!(e.to_string().contains("items"), "{e}");
    }

    fn receiver() -> UploadReceiver<u32> {
        UploadReceiver::new(ReceiverConfig {
            capacity: 10,
            resend_timeout: Duration::from_millis(100),
            max_resends: 2,
        })
    }

    #[test]
    fn a_second_peer_cannot_take_over_an_upload_in_progress() {
        let t0 = Instant::now();
        let mut r = receiver();
        assert_eq!(
            r.on_count(t0, 1, 2),
            vec![ReceiverAction::Request { peer: 1, seq: 0 }]
        );
        assert_eq!(
            r.on_item(t0, 1, 0, item(0)),
            vec![ReceiverAction::Request { peer: 1, seq: 1 }]
        );
        // Peer 2's count is refused; its items are ignored; peer 1's upload goes on.
        assert_eq!(
            r.on_count(t0, 2, 5),
            vec![ReceiverAction::Refuse {
                peer: 2,
                result: MavMissionResult::MAV_MISSION_DENIED
            }]
        );
        assert_eq!(r.on_item(t0, 2, 1, item(9)), vec![]);
        assert_eq!(r.uploading_peer(), Some(1));
        assert_eq!(
            r.on_item(t0, 1, 1, item(1)),
            vec![ReceiverAction::Accept {
                peer: 1,
                items: vec![item(0), item(1)]
            }]
        );
        // Now peer 2 may upload; a re-sent last item of peer 1 gets its ack again.
        assert_eq!(
            r.on_item(t0, 1, 1, item(1)),
            vec![ReceiverAction::AckAgain { peer: 1 }]
        );
        assert_eq!(
            r.on_count(t0, 2, 1),
            vec![ReceiverAction::Request { peer: 2, seq: 0 }]
        );
    }

    #[test]
    fn a_lost_message_is_requested_again_then_the_upload_abandoned() {
        let t0 = Instant::now();
        let ms = Duration::from_millis;
        let mut r = receiver();
        r.on_count(t0, 1, 3);
        assert_eq!(r.on_tick(t0 + ms(50)), vec![]);
        assert_eq!(
            r.on_tick(t0 + ms(100)),
            vec![ReceiverAction::Request { peer: 1, seq: 0 }]
        );
        // A re-sent count of the same upload asks again for the item wanted.
        assert_eq!(
            r.on_count(t0 + ms(120), 1, 3),
            vec![ReceiverAction::Request { peer: 1, seq: 0 }]
        );
        assert_eq!(
            r.on_tick(t0 + ms(200)),
            vec![ReceiverAction::Request { peer: 1, seq: 0 }]
        );
        assert_eq!(
            r.on_tick(t0 + ms(300)),
            vec![ReceiverAction::Abandoned { peer: 1 }]
        );
        assert_eq!(r.uploading_peer(), None);
        // Over capacity.
        assert_eq!(
            r.on_count(t0, 1, 11),
            vec![ReceiverAction::Refuse {
                peer: 1,
                result: MavMissionResult::MAV_MISSION_NO_SPACE
            }]
        );
    }
}
