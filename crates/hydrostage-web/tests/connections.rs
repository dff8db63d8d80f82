//! The connections `serve` accepts, on a real loopback port: the cap (503 at once over it)
//! and the timeouts of idle and slow connections. Every wait is bounded.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use hydrostage_web::Limits;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;
use tokio::sync::oneshot;

/// Longest any test here waits for the server.
const BOUND: Duration = Duration::from_secs(10);

async fn start(limits: Limits) -> (SocketAddr, oneshot::Sender<()>) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop, stopped) = oneshot::channel::<()>();
    tokio::spawn(hydrostage_web::serve(listener, limits, async {
        let _ = stopped.await;
    }));
    (addr, stop)
}

/// Everything the server sends until it closes (or errors), within [`BOUND`].
async fn read_to_close(tcp: &mut TcpStream) -> String {
    let mut out = Vec::new();
    let _ = tokio::time::timeout(BOUND, tcp.read_to_end(&mut out))
        .await
        .expect("the server did not close the connection in time");
    String::from_utf8_lossy(&out).into_owned()
}

const PRESETS: &[u8] = b"GET /api/presets HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n";

#[tokio::test]
async fn a_connection_over_the_cap_is_answered_busy_at_once() {
    let (addr, _stop) = start(Limits {
        connections: 1,
        ..Limits::default()
    })
    .await;
    // The only slot, held by a connection that sends nothing.
    let _held = TcpStream::connect(addr).await.unwrap();
    tokio::time::sleep(Duration::from_millis(50)).await;
    let started = Instant::now();
    let mut second = TcpStream::connect(addr).await.unwrap();
    second.write_all(PRESETS).await.unwrap();
    let answer = read_to_close(&mut second).await;
    assert!(answer.starts_with("HTTP/1.1 503"), "{answer}");
    let body = answer.split("\r\n\r\n").nth(1).unwrap();
    let v: serde_json::Value = serde_json::from_str(body).unwrap();
    assert!(
        v["error"]["message"].as_str().unwrap().contains("busy"),
        "{v}"
    );
    assert!(started.elapsed() < Duration::from_secs(2));
    // Once the slot is free, a connection is served.
    drop(_held);
    tokio::time::sleep(Duration::from_millis(50)).await;
    let mut third = TcpStream::connect(addr).await.unwrap();
    third.write_all(PRESETS).await.unwrap();
    let answer = read_to_close(&mut third).await;
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
}

#[tokio::test]
async fn an_idle_connection_is_closed() {
    let (addr, _stop) = start(Limits {
        idle_timeout: Duration::from_millis(200),
        ..Limits::default()
    })
    .await;
    let started = Instant::now();
    let mut idle = TcpStream::connect(addr).await.unwrap();
    let answer = read_to_close(&mut idle).await;
    assert_eq!(answer, "");
    assert!(
        started.elapsed() < Duration::from_secs(3),
        "{:?}",
        started.elapsed()
    );
    // After an answer on a kept-alive connection the same holds.
    let mut kept = TcpStream::connect(addr).await.unwrap();
    kept.write_all(b"GET /api/presets HTTP/1.1\r\nhost: x\r\n\r\n")
        .await
        .unwrap();
    let answer = read_to_close(&mut kept).await;
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
}

#[tokio::test]
async fn a_request_sent_a_byte_at_a_time_is_cut_off() {
    let (addr, _stop) = start(Limits {
        request_timeout: Duration::from_millis(300),
        ..Limits::default()
    })
    .await;
    let mut slow = TcpStream::connect(addr).await.unwrap();
    let started = Instant::now();
    let mut cut = false;
    // A header line that never ends, a byte every 20 ms, for at most 5 s.
    slow.write_all(b"GET /api/presets HTTP/1.1\r\nx-slow: ")
        .await
        .unwrap();
    for _ in 0..250 {
        tokio::time::sleep(Duration::from_millis(20)).await;
        if slow.write_all(b"a").await.is_err() {
            cut = true;
            break;
        }
        let mut byte = [0u8; 1];
        if let Ok(r) = tokio::time::timeout(Duration::from_millis(1), slow.read(&mut byte)).await {
            // Closed (0 bytes or an error): cut off.
            assert!(!matches!(r, Ok(n) if n > 0), "the server answered");
            cut = true;
            break;
        }
    }
    assert!(cut, "still open after {:?}", started.elapsed());
    assert!(
        started.elapsed() < Duration::from_secs(3),
        "{:?}",
        started.elapsed()
    );
}
