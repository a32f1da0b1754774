use std::io::Write;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::mpsc::{Receiver, sync_channel};
use std::time::{Duration, Instant};

use super::*;

fn listen() -> (SocketAddr, Receiver<LinkEvent>) {
    let l = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = l.local_addr().unwrap();
    let (tx, rx) = sync_channel(crate::RECEIVE_QUEUE);
    spawn_link_listener(l, tx, |e| e).unwrap();
    (addr, rx)
}

/// Events of one connection until it closed: its data and its report.
fn until_closed(rx: &Receiver<LinkEvent>) -> (Vec<Vec<u8>>, ConnReport) {
    let mut data = Vec::new();
    loop {
        match rx.recv_timeout(Duration::from_secs(10)).expect("an event") {
            LinkEvent::Data { bytes, .. } => data.push(bytes),
            LinkEvent::Closed { report, .. } => return (data, report),
            LinkEvent::Opened { .. } | LinkEvent::Refused { .. } => {}
        }
    }
}

fn datagram(i: u32) -> Vec<u8> {
    let mut d = i.to_le_bytes().to_vec();
    d.resize(4 + (i as usize % 300), i as u8);
    d
}

#[test]
fn frames_arrive_in_order_then_the_end_frame() {
    let (addr, rx) = listen();
    // More than the recorder's queue holds: it is read while the link closes.
    let reader = std::thread::spawn(move || until_closed(&rx));
    let mut link = RecorderLink::connect(addr).unwrap();
    for i in 0..20_000 {
        link.send(&datagram(i));
    }
    let c = link.close(Duration::from_secs(10));
    assert_eq!(
        (c.given, c.written, c.dropped_queue_full, c.end_sent),
        (20_000, 20_000, 0, true)
    );
    assert_eq!((c.acknowledged, link.backlog()), (20_000, 0));
    let (data, report) = reader.join().unwrap();
    assert_eq!(data.len(), 20_000);
    assert!(
        data.iter()
            .enumerate()
            .all(|(i, d)| *d == datagram(i as u32))
    );
    let claims = EndClaims {
        given: 20_000,
        dropped: 0,
    };
    assert_eq!(report.end, Some(claims));
    assert_eq!((report.frames, report.error), (20_000, None));
}

#[test]
fn the_backlog_is_what_the_recorder_has_not_taken() {
    // A recorder whose queue holds 16 events and is not read: TCP pushes back on the link.
    let l = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = l.local_addr().unwrap();
    let (tx, rx) = sync_channel(16);
    spawn_link_listener(l, tx, |e| e).unwrap();
    let mut link = RecorderLink::connect(addr).unwrap();
    let n = 50_000u64;
    for i in 0..n {
        link.send(&datagram(i as u32));
    }
    // Written as far as the socket buffers take it; most of it is not taken by the recorder.
    let settled = |link: &RecorderLink| {
        let mut last = link.counters().written;
        loop {
            std::thread::sleep(Duration::from_millis(200));
            let now = link.counters().written;
            if now == last {
                return now;
            }
            last = now;
        }
    };
    let written = settled(&link);
    assert!(link.backlog() > n - 1024, "backlog {}", link.backlog());
    assert!(
        link.backlog() >= n - written,
        "the backlog counts what is queued"
    );
    // The recorder catches up: everything is acknowledged, nothing is behind.
    let reader = std::thread::spawn(move || until_closed(&rx));
    let c = link.close(Duration::from_secs(30));
    assert_eq!((c.written, c.acknowledged, c.end_sent), (n, n, true));
    assert_eq!(link.backlog(), 0);
    let (data, report) = reader.join().unwrap();
    assert_eq!((data.len() as u64, report.frames), (n, n));
}

#[test]
fn a_full_queue_drops_and_counts_and_the_end_frame_says_so() {
    // Nothing listens yet: the writer cannot take frames off the queue.
    let addr = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap();
    let mut link = RecorderLink::with_capacity(addr, 4).unwrap();
    for i in 0..10 {
        link.send(&datagram(i));
    }
    link.send(&vec![0u8; crate::MAX_UDP_PAYLOAD + 1]);
    let c = link.counters();
    assert_eq!(
        (c.given, c.dropped_queue_full, c.dropped_oversize),
        (11, 6, 1)
    );
    // The recorder comes up: the four queued ones and an end frame that counts the drops.
    let l = TcpListener::bind(addr).unwrap();
    let (tx, rx) = sync_channel(crate::RECEIVE_QUEUE);
    spawn_link_listener(l, tx, |e| e).unwrap();
    // Read while the link closes: the close waits for the recorder to handle its frames.
    let reader = std::thread::spawn(move || until_closed(&rx));
    let c = link.close(Duration::from_secs(5));
    assert_eq!((c.written, c.end_sent, c.unsent_at_close), (4, true, 0));
    assert_eq!(c.acknowledged, 4);
    let (data, report) = reader.join().unwrap();
    assert_eq!(data, (0..4).map(datagram).collect::<Vec<_>>());
    let claims = EndClaims {
        given: 11,
        dropped: 7,
    };
    assert_eq!(report.end, Some(claims));
}

#[test]
fn connects_when_the_listener_comes_up_later() {
    let addr = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap();
    let mut link = RecorderLink::connect(addr).unwrap();
    for i in 0..100 {
        link.send(&datagram(i));
    }
    std::thread::sleep(Duration::from_millis(400));
    let (tx, rx) = sync_channel(crate::RECEIVE_QUEUE);
    spawn_link_listener(TcpListener::bind(addr).unwrap(), tx, |e| e).unwrap();
    let reader = std::thread::spawn(move || until_closed(&rx));
    for i in 100..200 {
        link.send(&datagram(i));
    }
    let c = link.close(Duration::from_secs(5));
    assert_eq!((c.written, c.dropped_queue_full, c.reconnects), (200, 0, 0));
    let (data, report) = reader.join().unwrap();
    assert_eq!(data, (0..200).map(datagram).collect::<Vec<_>>());
    assert!(report.end.is_some());
}

#[test]
fn close_without_a_recorder_is_bounded() {
    let addr = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap();
    let mut link = RecorderLink::connect(addr).unwrap();
    link.send(b"lost");
    let t = Instant::now();
    let c = link.close(Duration::from_millis(300));
    assert!(t.elapsed() < Duration::from_secs(2), "{:?}", t.elapsed());
    assert_eq!(
        (c.given, c.written, c.unsent_at_close, c.end_sent),
        (1, 0, 1, false)
    );
}

#[test]
fn hostile_peers_end_only_their_own_connection() {
    let (addr, rx) = listen();
    let hostile: [&[u8]; 5] = [
        &[0xFF, 0xFF, 0xFF, 0xFF, 0], // a 4 GB length
        &[0x00, 0x00, 0x01, 0x00, 0], // 65 536 bytes: over MAX_UDP_PAYLOAD
        &[3, 0, 0, 0, 9, 1, 2, 3],    // unknown type
        &[2, 0, 0, 0, 1, 1, 2],       // an end frame of the wrong size
        &[10, 0, 0, 0, 0, 1, 2, 3],   // cut in the middle of a frame
    ];
    let mut errors = Vec::new();
    for bytes in hostile {
        let mut s = TcpStream::connect(addr).unwrap();
        s.write_all(bytes).unwrap();
        drop(s);
        let (data, report) = until_closed(&rx);
        assert!(data.is_empty() && report.end.is_none(), "{report:?}");
        errors.push((report.oversize, report.error.expect("an error")));
    }
    assert_eq!(errors[0].0 + errors[1].0, 2, "{errors:?}");
    assert!(errors[4].1.contains("middle"), "{errors:?}");
    // A peer that sends half a header and stays silent holds only its own thread.
    let mut idle = TcpStream::connect(addr).unwrap();
    idle.write_all(&[1, 0]).unwrap();
    let mut link = RecorderLink::connect(addr).unwrap();
    link.send(b"still heard");
    let reader = std::thread::spawn(move || {
        let mut got = Vec::new();
        while let Ok(e) = rx.recv_timeout(Duration::from_secs(5)) {
            match e {
                LinkEvent::Data { bytes, .. } => got.push(bytes),
                LinkEvent::Closed { report, .. } if report.end.is_some() => break,
                _ => {}
            }
        }
        got
    });
    link.close(Duration::from_secs(5));
    assert_eq!(reader.join().unwrap(), [b"still heard".to_vec()]);
}

#[test]
fn a_frame_roundtrips() {
    let mut buf = Vec::new();
    write_data(&mut buf, b"abc").unwrap();
    let claims = EndClaims {
        given: 7,
        dropped: 2,
    };
    write_end(&mut buf, claims).unwrap();
    let mut r = &buf[..];
    assert_eq!(read_frame(&mut r), Ok(Some(Frame::Data(b"abc".to_vec()))));
    assert_eq!(read_frame(&mut r), Ok(Some(Frame::End(claims))));
    assert_eq!(read_frame(&mut r), Ok(None));
}
