//! Encoding of messages to datagrams and decoding of datagrams to messages, with the bytes
//! that are not valid MAVLink counted rather than fatal.

use crate::error::AdapterError;
use ::mavlink::dialects::common::MavMessage;
use ::mavlink::error::MessageReadError;
use ::mavlink::{MAVLinkMessageRaw, MavHeader, MavlinkReader, MavlinkVersion, Message};

/// A message received, with its header and the protocol version it came in.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// Sender's system and component ids and the sequence number.
    pub header: MavHeader,
    /// MAVLink 1 or 2.
    pub version: MavlinkVersion,
    /// The message.
    pub message: MavMessage,
}

/// What one datagram held.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DecodedDatagram {
    /// The valid messages, in order.
    pub messages: Vec<Received>,
    /// Bytes that were not part of a CRC-valid frame of the common dialect.
    pub garbage_bytes: usize,
    /// Frames whose CRC was right but whose payload did not parse.
    pub undecodable_frames: usize,
}

/// Decodes every MAVLink 1 and MAVLink 2 frame of a datagram (the crate's reader accepts
/// either version); bytes outside valid frames are skipped and counted.
pub fn decode_datagram(bytes: &[u8]) -> DecodedDatagram {
    let mut reader = MavlinkReader::new(bytes);
    let mut out = DecodedDatagram::default();
    let mut used = 0;
    loop {
        match reader.read_any_raw_message::<MavMessage>() {
            Ok(raw) => {
                used += match &raw {
                    MAVLinkMessageRaw::V1(r) => r.raw_bytes().len(),
                    MAVLinkMessageRaw::V2(r) => r.raw_bytes().len(),
                };
                let header = MavHeader {
                    system_id: raw.system_id(),
                    component_id: raw.component_id(),
                    sequence: raw.sequence(),
                };
                match MavMessage::parse(raw.version(), raw.message_id(), raw.payload()) {
                    Ok(message) => out.messages.push(Received {
                        header,
                        version: raw.version(),
                        message,
                    }),
                    Err(_) => out.undecodable_frames += 1,
                }
            }
            Err(MessageReadError::Io(_)) => break,
            Err(_) => {
                out.undecodable_frames += 1;
                break;
            }
        }
    }
    out.garbage_bytes = bytes.len().saturating_sub(used);
    out
}

/// Encodes one message as a frame of `version`.
///
/// # Errors
/// [`AdapterError::Encode`] when the crate cannot encode it (e.g. a system id above 255 in
/// MAVLink 1).
pub fn encode(
    header: MavHeader,
    version: MavlinkVersion,
    message: &MavMessage,
) -> Result<Vec<u8>, AdapterError> {
    let mut buf = Vec::with_capacity(64);
    ::mavlink::write_versioned_msg(&mut buf, version, header, message).map_err(|e| AdapterError::Encode {
        message: message.message_name(),
        reason: format!("{e:?}"),
    })?;
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ::mavlink::dialects::common::{MavMissionType, MISSION_COUNT_DATA};

    fn count(n: u16) -> MavMessage {
        MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
            count: n,
            target_system: 1,
            target_component: 1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_FENCE,
            opaque_id: 0,
        })
    }

    #[test]
    fn v1_and_v2_frames_decode_amid_garbage() {
        let h = MavHeader {
            system_id: 7,
            component_id: 1,
            sequence: 3,
        };
        let mut bytes = vec![0x00, 0xFE, 0x13, 0xFD, 0x42];
        bytes.extend(encode(h, MavlinkVersion::V2, &count(5)).unwrap());
        bytes.extend([0xAA; 7]);
        bytes.extend(encode(h, MavlinkVersion::V1, &count(6)).unwrap());
        let d = decode_datagram(&bytes);
        assert_eq!(d.messages.len(), 2);
        assert_eq!(d.messages[0].version, MavlinkVersion::V2);
        assert_eq!(d.messages[1].version, MavlinkVersion::V1);
        assert_eq!(d.messages[0].header, h);
        // The v2 frame keeps the mission_type extension; v1 cannot carry it.
        match (&d.messages[0].message, &d.messages[1].message) {
            (MavMessage::MISSION_COUNT(a), MavMessage::MISSION_COUNT(b)) => {
                assert_eq!((a.count, b.count), (5, 6));
                assert_eq!(a.mission_type, MavMissionType::MAV_MISSION_TYPE_FENCE);
                assert_eq!(b.mission_type, MavMissionType::MAV_MISSION_TYPE_MISSION);
            }
            other => panic!("unexpected {other:?}"),
        }
        assert_eq!(d.garbage_bytes, 12);
    }

    #[test]
    fn pure_garbage_gives_no_message() {
        let d = decode_datagram(&[0xFD, 9, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]);
        assert!(d.messages.is_empty());
        assert_eq!(d.garbage_bytes, 14);
    }
}
