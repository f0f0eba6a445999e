//! Connection strings as the `mavlink` crate spells them: `udpin:HOST:PORT` (bind there and
//! answer whoever speaks first) and `udpout:HOST:PORT` (send there from a port the OS picks).

use crate::error::AdapterError;
use std::net::{SocketAddr, ToSocketAddrs};

/// A parsed connection string.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MavAddress {
    /// Listen on this address; the peer speaks first.
    UdpIn(SocketAddr),
    /// Send to this address.
    UdpOut(SocketAddr),
}

impl MavAddress {
    /// Parses `udpin:HOST:PORT` or `udpout:HOST:PORT` (`udp:` is read as `udpin:`).
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming `field` for another scheme or an address that
    /// does not resolve.
    pub fn parse(text: &str, field: &str) -> Result<Self, AdapterError> {
        let (scheme, rest) = text.split_once(':').ok_or_else(|| {
            AdapterError::invalid(field, text, "expected udpin:HOST:PORT or udpout:HOST:PORT")
        })?;
        let addr = rest
            .to_socket_addrs()
            .ok()
            .and_then(|mut a| a.next())
            .ok_or_else(|| AdapterError::invalid(field, text, "HOST:PORT does not resolve"))?;
        match scheme {
            "udpin" | "udp" => Ok(MavAddress::UdpIn(addr)),
            "udpout" => Ok(MavAddress::UdpOut(addr)),
            _ => Err(AdapterError::invalid(
                field,
                text,
                "only udpin: and udpout: are supported",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_both_schemes_and_names_bad_ones() {
        assert_eq!(
            MavAddress::parse("udpout:127.0.0.1:14551", "v").unwrap(),
            MavAddress::UdpOut("127.0.0.1:14551".parse().unwrap())
        );
        assert!(matches!(
            MavAddress::parse("udpin:0.0.0.0:14550", "v").unwrap(),
            MavAddress::UdpIn(_)
        ));
        let e = MavAddress::parse("tcp:1.2.3.4:5", "vehicle uav1").unwrap_err();
        assert!(e.to_string().contains("vehicle uav1"));
        assert!(MavAddress::parse("udpout:nohostport", "v").is_err());
    }
}
