//! A walk over a recording's top-level records that checks every length field against the
//! bytes its record really has, before the `mcap` crate parses them: mcap 0.26 reserves a
//! string's length as read from the file (a u32, up to 4 GB) before it checks that the bytes
//! are there, so a crafted 5 KB file made the reader reserve gigabytes (found by the `read`
//! fuzz target; the inputs are in `fuzz/known-oom/`). The records inside a chunk are not
//! walked: the reader parses them only after the chunk's CRC matched, which a random
//! corruption does not pass (a file crafted with a valid CRC still could: not covered).

/// One field of a record body.
#[derive(Clone, Copy)]
enum Field {
    Fixed(usize),
    /// u32 length, then that many bytes.
    Str,
    /// u32 byte length, then `(string, string)` pairs.
    StrMap,
    /// u32 byte length, then fixed-size entries.
    Bytes32,
    /// u64 length, then that many bytes.
    Bytes64,
}

use Field::*;

/// The fields of each record kind with a length inside (MCAP spec, opcodes 0x01–0x0F); `None`
/// for kinds without one (messages, footers, data end, summary offsets).
fn fields(opcode: u8) -> Option<&'static [Field]> {
    Some(match opcode {
        0x01 => &[Str, Str],
        0x03 => &[Fixed(2), Str, Str, Bytes32],
        0x04 => &[Fixed(4), Str, Str, StrMap],
        0x06 => &[Fixed(28), Str, Bytes64],
        0x07 => &[Fixed(2), Bytes32],
        0x08 => &[Fixed(32), Bytes32, Fixed(8), Str, Fixed(16)],
        0x09 => &[Fixed(16), Str, Str, Bytes64],
        0x0A => &[Fixed(40), Str, Str],
        0x0B => &[Fixed(42), Bytes32],
        0x0C => &[Str, StrMap],
        0x0D => &[Fixed(16), Str],
        _ => return None,
    })
}

/// Whether each length in `body` fits in what follows it.
fn body_is_sane(opcode: u8, body: &[u8]) -> bool {
    let Some(fields) = fields(opcode) else {
        return true;
    };
    let mut rest = body;
    for f in fields {
        let ok = match f {
            Fixed(n) => take(&mut rest, *n).is_some(),
            Str | Bytes32 => u32_len(&mut rest)
                .and_then(|n| take(&mut rest, n))
                .is_some(),
            StrMap => u32_len(&mut rest)
                .and_then(|n| take(&mut rest, n))
                .is_some_and(|mut map| {
                    while !map.is_empty() {
                        for _ in 0..2 {
                            if u32_len(&mut map).and_then(|n| take(&mut map, n)).is_none() {
                                return false;
                            }
                        }
                    }
                    true
                }),
            Bytes64 => take(&mut rest, 8)
                .and_then(|b| usize::try_from(u64::from_le_bytes(b.try_into().ok()?)).ok())
                .and_then(|n| take(&mut rest, n))
                .is_some(),
        };
        if !ok {
            return false;
        }
    }
    true
}

fn take<'a>(rest: &mut &'a [u8], n: usize) -> Option<&'a [u8]> {
    if n > rest.len() {
        return None;
    }
    let (head, tail) = rest.split_at(n);
    *rest = tail;
    Some(head)
}

fn u32_len(rest: &mut &[u8]) -> Option<usize> {
    let b = take(rest, 4)?;
    Some(u32::from_le_bytes(b.try_into().ok()?) as usize)
}

/// How many leading bytes of `bytes` (a recording, magic included) hold only whole records
/// whose lengths fit: the whole file, or the offset of the first record that is cut short or
/// has a length that does not fit.
pub(crate) fn sane_prefix(bytes: &[u8]) -> usize {
    let mut at = mcap::MAGIC.len().min(bytes.len());
    while at + 9 <= bytes.len() {
        let opcode = bytes[at];
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap_or([0; 8]));
        let body_start = at + 9;
        let Some(end) = usize::try_from(len)
            .ok()
            .and_then(|l| body_start.checked_add(l))
            .filter(|&e| e <= bytes.len())
        else {
            // Cut short (a crash) or a length past the end: stop before it, rather than let
            // the reader reserve the length first.
            return at;
        };
        if !body_is_sane(opcode, &bytes[body_start..end]) {
            return at;
        }
        at = end;
    }
    bytes.len()
}

/// Whether the summary section that the footer points at holds only records whose lengths fit,
/// tiling it exactly, with every summary offset on a record boundary: what `mcap::Summary::read`
/// parses, found by jumping rather than by walking from the start. `true` without a footer or
/// a summary (the summary reader finds nothing there).
pub(crate) fn summary_is_sane(bytes: &[u8]) -> bool {
    const FOOTER_LEN: usize = 1 + 8 + 20;
    let magic = mcap::MAGIC.len();
    if bytes.len() < 2 * magic + FOOTER_LEN {
        return true;
    }
    let footer_at = bytes.len() - magic - FOOTER_LEN;
    let footer = &bytes[footer_at..bytes.len() - magic];
    if footer[0] != 0x02 {
        return true;
    }
    let u64_at = |b: &[u8], i: usize| u64::from_le_bytes(b[i..i + 8].try_into().unwrap_or([0; 8]));
    let summary_start = u64_at(footer, 9);
    if summary_start == 0 {
        return true;
    }
    let Some(mut at) = usize::try_from(summary_start)
        .ok()
        .filter(|&s| s <= footer_at)
    else {
        return false;
    };
    let mut boundaries = vec![at];
    let mut offsets = Vec::new();
    while at < footer_at {
        if at + 9 > footer_at {
            return false;
        }
        let opcode = bytes[at];
        let Some(end) = usize::try_from(u64_at(bytes, at + 1))
            .ok()
            .and_then(|l| (at + 9).checked_add(l))
            .filter(|&e| e <= footer_at)
        else {
            return false;
        };
        let body = &bytes[at + 9..end];
        if !body_is_sane(opcode, body) {
            return false;
        }
        if opcode == 0x0E && body.len() >= 17 {
            offsets.push((u64_at(body, 1), u64_at(body, 9)));
        }
        at = end;
        boundaries.push(at);
    }
    offsets.iter().all(|&(start, len)| {
        let on = |x: u64| usize::try_from(x).is_ok_and(|x| boundaries.contains(&x));
        on(start) && start.checked_add(len).is_some_and(on)
    })
}
