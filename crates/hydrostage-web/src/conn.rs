//! The connections [`crate::serve`] accepts: at most [`Limits::connections`] at once (one
//! over the cap is answered 503 at once and closed; past [`REFUSING`] of those at once, it
//! is closed unanswered), and none held open for ever.
//!
//! Each connection's IO is timed: a connection waiting for a request (fresh, or after an
//! answer) is closed after [`Limits::idle_timeout`] without a byte, a request is given
//! [`Limits::request_timeout`] from its first byte to the first byte of its answer (a
//! client sending its headers a byte at a time is cut off, and so is a request whose
//! work runs longer), and an answer that the client does not read is dropped after
//! [`Limits::idle_timeout`] without progress.

use std::future::Future as _;
use std::io;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;

use axum::serve::Listener;
use tokio::io::{AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{OwnedSemaphorePermit, Semaphore};
use tokio::time::{Instant, Sleep};

use crate::limits::{Limits, REFUSING};

/// The answer to a connection over the cap, in the API's error shape.
const BUSY: &str = "{\"error\":{\"field\":null,\"message\":\"the server is busy: too many \
                    connections at once; try again shortly\"}}";

/// How long a connection over the cap is given to take its 503.
const BUSY_WRITE: Duration = Duration::from_secs(1);

/// A listener that holds its connections to the limits.
#[derive(Debug)]
pub struct GuardedListener {
    inner: TcpListener,
    slots: Arc<Semaphore>,
    refusing: Arc<Semaphore>,
    idle: Duration,
    request: Duration,
}

impl GuardedListener {
    /// `inner`, held to `limits`.
    pub fn new(inner: TcpListener, limits: &Limits) -> Self {
        Self {
            inner,
            slots: Arc::new(Semaphore::new(limits.connections.max(1))),
            refusing: Arc::new(Semaphore::new(REFUSING)),
            idle: limits.idle_timeout,
            request: limits.request_timeout,
        }
    }
}

impl Listener for GuardedListener {
    type Io = GuardedStream;
    type Addr = std::net::SocketAddr;

    async fn accept(&mut self) -> (Self::Io, Self::Addr) {
        loop {
            let (tcp, addr) = Listener::accept(&mut self.inner).await;
            match Arc::clone(&self.slots).try_acquire_owned() {
                Ok(slot) => return (GuardedStream::new(tcp, slot, self.idle, self.request), addr),
                Err(_) => {
                    // Past `REFUSING` at once, `tcp` is dropped here: closed unanswered.
                    if let Ok(turn) = Arc::clone(&self.refusing).try_acquire_owned() {
                        tokio::spawn(async move {
                            refuse(tcp).await;
                            drop(turn);
                        });
                    }
                }
            }
        }
    }

    fn local_addr(&self) -> io::Result<Self::Addr> {
        self.inner.local_addr()
    }
}

/// Answers 503 on `tcp` and closes it, within [`BUSY_WRITE`]. What the client sent is read
/// and dropped before closing, so that the close does not reset the answer away.
async fn refuse(mut tcp: TcpStream) {
    let answer = format!(
        "HTTP/1.1 503 Service Unavailable\r\ncontent-type: application/json\r\n\
         content-length: {}\r\nretry-after: 1\r\nconnection: close\r\n\r\n{BUSY}",
        BUSY.len()
    );
    let _ = tokio::time::timeout(BUSY_WRITE, async {
        tcp.write_all(answer.as_bytes()).await?;
        tcp.shutdown().await?;
        let mut sink = [0u8; 4096];
        while tcp.read(&mut sink).await? > 0 {}
        io::Result::Ok(())
    })
    .await;
}

/// What a connection is waiting for.
#[derive(Debug, Clone, Copy)]
enum Wait {
    /// A request, since this instant (the connection's start or its last answer's bytes).
    Request(Instant),
    /// Its answer, since the request's first byte.
    Answer(Instant),
}

/// A connection's IO, timed as the module says; it holds its slot until dropped.
#[derive(Debug)]
pub struct GuardedStream {
    io: TcpStream,
    _slot: OwnedSemaphorePermit,
    idle: Duration,
    request: Duration,
    wait: Wait,
    /// When the last write made progress.
    written: Instant,
    read_timer: Pin<Box<Sleep>>,
    write_timer: Pin<Box<Sleep>>,
}

impl GuardedStream {
    fn new(io: TcpStream, slot: OwnedSemaphorePermit, idle: Duration, request: Duration) -> Self {
        let now = Instant::now();
        Self {
            io,
            _slot: slot,
            idle,
            request,
            wait: Wait::Request(now),
            written: now,
            read_timer: Box::pin(tokio::time::sleep_until(now + idle)),
            write_timer: Box::pin(tokio::time::sleep_until(now + idle)),
        }
    }
}

impl GuardedStream {
    /// A write's poll as the connection passes it on: a write that `answering` says sent
    /// part of an answer notes it; one still waiting arms the idle deadline.
    fn after_write(
        &mut self,
        poll: Poll<io::Result<usize>>,
        answering: impl FnOnce(usize) -> bool,
        cx: &mut Context<'_>,
    ) -> Poll<io::Result<usize>> {
        match poll {
            Poll::Ready(Ok(n)) => {
                if answering(n) {
                    self.answered();
                }
                Poll::Ready(Ok(n))
            }
            Poll::Ready(Err(e)) => Poll::Ready(Err(e)),
            Poll::Pending => {
                let deadline = self.written.max(match self.wait {
                    Wait::Request(since) | Wait::Answer(since) => since,
                }) + self.idle;
                expired(&mut self.write_timer, deadline, cx)
            }
        }
    }

    /// Notes that answer bytes went out: the connection now waits for its next request.
    /// The read timer moves too, since a read already pending (the connection polls for
    /// the next request while it answers) is not polled again to move it.
    fn answered(&mut self) {
        let now = Instant::now();
        self.written = now;
        self.wait = Wait::Request(now);
        self.read_timer.as_mut().reset(now + self.idle);
    }
}

/// `Pending`, or a timeout error once `timer`, set to `deadline`, has fired.
fn expired<T>(
    timer: &mut Pin<Box<Sleep>>,
    deadline: Instant,
    cx: &mut Context<'_>,
) -> Poll<io::Result<T>> {
    if timer.deadline() != deadline {
        timer.as_mut().reset(deadline);
    }
    match timer.as_mut().poll(cx) {
        Poll::Ready(()) => Poll::Ready(Err(io::Error::new(
            io::ErrorKind::TimedOut,
            "the connection timed out",
        ))),
        Poll::Pending => Poll::Pending,
    }
}

impl AsyncRead for GuardedStream {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = &mut *self;
        let before = buf.filled().len();
        match Pin::new(&mut this.io).poll_read(cx, buf) {
            Poll::Ready(Ok(())) => {
                if buf.filled().len() > before {
                    if let Wait::Request(_) = this.wait {
                        let now = Instant::now();
                        this.wait = Wait::Answer(now);
                        this.read_timer.as_mut().reset(now + this.request);
                    }
                }
                Poll::Ready(Ok(()))
            }
            Poll::Ready(Err(e)) => Poll::Ready(Err(e)),
            Poll::Pending => {
                let deadline = match this.wait {
                    Wait::Request(since) => since + this.idle,
                    Wait::Answer(since) => since + this.request,
                };
                expired(&mut this.read_timer, deadline, cx)
            }
        }
    }
}

impl AsyncWrite for GuardedStream {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = &mut *self;
        let poll = Pin::new(&mut this.io).poll_write(cx, buf);
        this.after_write(poll, |n| n > 0, cx)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.io).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.io).poll_shutdown(cx)
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        let total: usize = bufs.iter().map(|b| b.len()).sum();
        let this = &mut *self;
        let poll = Pin::new(&mut this.io).poll_write_vectored(cx, bufs);
        this.after_write(poll, |n| n > 0 || total == 0, cx)
    }

    fn is_write_vectored(&self) -> bool {
        self.io.is_write_vectored()
    }
}
