//! A MAVLink channel over a [`Link`]: our ids and sequence numbers on the way out, decoded
//! messages and counts of malformed input on the way in.

use super::codec::{decode_datagram, encode, Received};
use super::transport::{Link, MAX_DATAGRAM};
use crate::error::AdapterError;
use ::mavlink::dialects::common::MavMessage;
use ::mavlink::{MavHeader, MavlinkVersion};
use serde::Serialize;
use std::collections::VecDeque;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// What a channel has seen.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct ChannelStats {
    /// Datagrams received.
    pub datagrams_in: u64,
    /// Valid messages received.
    pub messages_in: u64,
    /// Datagrams that held bytes outside valid frames (garbage, foreign dialects, truncation).
    pub malformed_datagrams: u64,
    /// Bytes outside valid frames.
    pub garbage_bytes: u64,
    /// Messages sent.
    pub messages_out: u64,
}

/// A channel: a link plus our MAVLink identity.
#[derive(Debug)]
pub struct MavChannel<L> {
    link: L,
    system_id: u8,
    component_id: u8,
    sequence: u8,
    pending: VecDeque<(Received, SocketAddr)>,
    buf: Vec<u8>,
    stats: ChannelStats,
}

impl<L: Link> MavChannel<L> {
    /// A channel sending as `system_id`/`component_id`.
    pub fn new(link: L, system_id: u8, component_id: u8) -> Self {
        MavChannel {
            link,
            system_id,
            component_id,
            sequence: 0,
            pending: VecDeque::new(),
            buf: vec![0; MAX_DATAGRAM],
            stats: ChannelStats::default(),
        }
    }

    /// Our system id.
    pub fn system_id(&self) -> u8 {
        self.system_id
    }

    /// Counts so far.
    pub fn stats(&self) -> ChannelStats {
        self.stats
    }

    /// The link's local address.
    ///
    /// # Errors
    /// The socket's error.
    pub fn local_addr(&self) -> Result<SocketAddr, AdapterError> {
        self.link
            .local_addr()
            .map_err(|e| AdapterError::io("local address", e))
    }

    /// Sends `message` to `to` as a `version` frame.
    ///
    /// # Errors
    /// [`AdapterError::Encode`] or [`AdapterError::Io`].
    pub fn send(
        &mut self,
        message: &MavMessage,
        to: SocketAddr,
        version: MavlinkVersion,
    ) -> Result<(), AdapterError> {
        let header = MavHeader {
            system_id: u32::from(self.system_id),
            component_id: self.component_id,
            sequence: self.sequence,
        };
        self.sequence = self.sequence.wrapping_add(1);
        let bytes = encode(header, version, message)?;
        self.link
            .send_to(&bytes, to)
            .map_err(|e| AdapterError::io(format!("sending to {to}"), e))?;
        self.stats.messages_out += 1;
        Ok(())
    }

    /// The next valid message, waiting at most `timeout`; malformed datagrams are counted and
    /// skipped. `None` when none came in time.
    ///
    /// # Errors
    /// [`AdapterError::Io`] on a socket error other than a time-out.
    pub fn recv(&mut self, timeout: Duration) -> Result<Option<(Received, SocketAddr)>, AdapterError> {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(m) = self.pending.pop_front() {
                return Ok(Some(m));
            }
            let left = deadline.saturating_duration_since(Instant::now());
            let Some((n, from)) = self
                .link
                .recv_from(&mut self.buf, left)
                .map_err(|e| AdapterError::io("receiving", e))?
            else {
                return Ok(None);
            };
            self.stats.datagrams_in += 1;
            let d = decode_datagram(&self.buf[..n]);
            if d.garbage_bytes > 0 || d.undecodable_frames > 0 {
                self.stats.malformed_datagrams += 1;
                self.stats.garbage_bytes += d.garbage_bytes as u64;
            }
            self.stats.messages_in += d.messages.len() as u64;
            self.pending.extend(d.messages.into_iter().map(|m| (m, from)));
            if self.pending.is_empty() && left.is_zero() {
                return Ok(None);
            }
        }
    }
}
