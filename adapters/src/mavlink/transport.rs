//! Datagram transports: a UDP socket with bounded receive waits, and a wrapper that drops a
//! seeded random share of datagrams in both directions (for tests of lossy links).

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::io;
use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};
use std::time::{Duration, Instant};

/// The shortest receive wait handed to the socket: `set_read_timeout` rejects zero, and a
/// millisecond is below any protocol timeout here.
const MIN_WAIT: Duration = Duration::from_millis(1);

/// Largest datagram read: a MAVLink 2 frame is at most 280 bytes; UDP allows 65 507.
pub const MAX_DATAGRAM: usize = 65_536;

/// A datagram link.
pub trait Link: Send {
    /// Sends one datagram to `to`.
    ///
    /// # Errors
    /// The socket's error.
    fn send_to(&mut self, bytes: &[u8], to: SocketAddr) -> io::Result<()>;

    /// Receives one datagram, waiting at most `timeout`; `None` when none came.
    ///
    /// # Errors
    /// The socket's error (time-outs are `Ok(None)`).
    fn recv_from(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<(usize, SocketAddr)>>;

    /// The local address.
    ///
    /// # Errors
    /// The socket's error.
    fn local_addr(&self) -> io::Result<SocketAddr>;
}

/// A UDP socket.
#[derive(Debug)]
pub struct UdpLink {
    socket: UdpSocket,
}

impl UdpLink {
    /// Binds a socket (port 0: the OS picks one).
    ///
    /// # Errors
    /// When the address does not resolve or cannot be bound.
    pub fn bind(addr: impl ToSocketAddrs) -> io::Result<Self> {
        Ok(UdpLink {
            socket: UdpSocket::bind(addr)?,
        })
    }
}

impl Link for UdpLink {
    fn send_to(&mut self, bytes: &[u8], to: SocketAddr) -> io::Result<()> {
        self.socket.send_to(bytes, to).map(|_| ())
    }

    fn recv_from(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<(usize, SocketAddr)>> {
        self.socket.set_read_timeout(Some(timeout.max(MIN_WAIT)))?;
        match self.socket.recv_from(buf) {
            Ok((n, a)) => Ok(Some((n, a))),
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock
                        | io::ErrorKind::TimedOut
                        | io::ErrorKind::ConnectionRefused
                        | io::ErrorKind::ConnectionReset
                ) =>
            {
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }
}

/// Drops each datagram, sent or received, with a fixed probability drawn from a seeded
/// ChaCha8 generator: the same seed drops the same datagrams.
#[derive(Debug)]
pub struct LossyLink<L> {
    inner: L,
    drop_probability: f64,
    rng: ChaCha8Rng,
    dropped: u64,
}

impl<L: Link> LossyLink<L> {
    /// Wraps `inner`, dropping with `drop_probability` (clamped to `[0, 1]`).
    pub fn new(inner: L, drop_probability: f64, seed: u64) -> Self {
        LossyLink {
            inner,
            drop_probability: drop_probability.clamp(0.0, 1.0),
            rng: ChaCha8Rng::seed_from_u64(seed),
            dropped: 0,
        }
    }

    /// Datagrams dropped so far, both directions.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    fn drop_this(&mut self) -> bool {
        let d = self.rng.random::<f64>() < self.drop_probability;
        if d {
            self.dropped += 1;
        }
        d
    }
}

impl<L: Link> Link for LossyLink<L> {
    fn send_to(&mut self, bytes: &[u8], to: SocketAddr) -> io::Result<()> {
        if self.drop_this() {
            return Ok(());
        }
        self.inner.send_to(bytes, to)
    }

    fn recv_from(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<(usize, SocketAddr)>> {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.inner.recv_from(buf, left)? {
                None => return Ok(None),
                Some(r) if !self.drop_this() => return Ok(Some(r)),
                Some(_) if left.is_zero() => return Ok(None),
                Some(_) => {}
            }
        }
    }

    fn local_addr(&self) -> io::Result<SocketAddr> {
        self.inner.local_addr()
    }
}
