//! The memory a points file will take, checked before it is read: a file whose points would
//! not fit in the memory available is refused with a message, instead of being read until the
//! kernel kills the process (a 5 GB CSV grew to 24 GB resident in 56 s).
//!
//! The estimate: the file's bytes (the text is held while it is parsed) plus
//! [`RESIDENT_PER_POINT`] bytes for each point, the number of points estimated from the
//! average line length of the file's first 64 KiB (a PLY file's: from its header's vertex
//! count, else 12 bytes a point). The memory available is the kernel's `MemAvailable`
//! (`/proc/meminfo`), or the `CAS_MEMORY_LIMIT` environment variable in bytes when set; where
//! neither is known (not Linux) nothing is checked.

use super::error::InputError;
use std::io::Read;

/// The resident bytes of one point through a localization: its measurement, the problem's
/// copies, foot points, residuals and weights (measured: 547 B a point for 10⁶ scanned points,
/// issue 26), rounded up.
pub const RESIDENT_PER_POINT: u64 = 600;

/// The bytes available to this process: `CAS_MEMORY_LIMIT`, else `MemAvailable`.
fn available() -> Option<u64> {
    if let Ok(v) = std::env::var("CAS_MEMORY_LIMIT") {
        if let Ok(n) = v.trim().parse::<u64>() {
            return Some(n);
        }
    }
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb.saturating_mul(1024))
}

/// `bytes` for a person: 5.0 GB, 312 MB, 4.1 kB.
fn human(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.1} kB", b / 1e3)
    }
}

/// The points of a file of `size` bytes whose first bytes are `head`: a PLY header's vertex
/// count (at most one a byte: a header that claims more than the file holds is the reader's
/// to report), else the size over the head's average line length.
fn points_in(head: &[u8], size: u64) -> u64 {
    if head.starts_with(b"ply") {
        let text = String::from_utf8_lossy(head);
        if let Some(n) = text
            .lines()
            .take_while(|l| l.trim() != "end_header")
            .find_map(|l| l.strip_prefix("element vertex "))
            .and_then(|n| n.trim().parse::<u64>().ok())
        {
            return n.min(size);
        }
        return size / 12;
    }
    let lines = head.iter().filter(|&&b| b == b'\n').count().max(1) as u64;
    size.saturating_mul(lines) / (head.len().max(1) as u64)
}

/// Refuses the points file `path` when its estimated memory exceeds what is available (see
/// the module docs); Ok when it fits, cannot be sized, or nothing is known of the memory.
pub fn check_points_file(path: &str) -> Result<(), InputError> {
    let Ok(meta) = std::fs::metadata(path) else {
        return Ok(()); // the reader says why it cannot read it
    };
    let Some(free) = available() else {
        return Ok(());
    };
    let size = meta.len();
    let mut head = Vec::with_capacity(65_536);
    if let Ok(f) = std::fs::File::open(path) {
        let _ = f.take(65_536).read_to_end(&mut head);
    }
    // Text points files have short lines; a head of 64 KiB with lines averaging over 4 KiB (or
    // none) is binary or something else, and its one "line" would be read whole.
    let lines = head.iter().filter(|&&b| b == b'\n').count();
    if !head.starts_with(b"ply") && head.len() >= 65_536 && lines < 16 {
        return Err(InputError::new(
            path,
            0,
            format!(
                "{} with {lines} line breaks in its first 64 KiB: not a points file of x,y,z lines (CSV or XYZ text) or a PLY scan; check the file",
                human(size)
            ),
        ));
    }
    let points = points_in(&head, size);
    let need = size.saturating_add(points.saturating_mul(RESIDENT_PER_POINT));
    if need > free {
        return Err(InputError::new(
            path,
            0,
            format!(
                "{} of about {points} points would need about {} of memory, and {} is available: read a thinned or cropped copy of the scan (e.g. every {}th point), or split it",
                human(size),
                human(need),
                human(free),
                need.div_ceil(free.max(1)).max(2)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_points_of_a_file_from_its_head() {
        let csv = b"x,y,z,face\n1.0,2.0,3.0,a\n4.0,5.0,6.0,b\n";
        // 3 lines in 40 bytes: a 4,000-byte file of such lines holds about 300.
        assert_eq!(points_in(csv, 4000), 4000 * 3 / csv.len() as u64);
        let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 12345\nproperty float x\nend_header\n";
        assert_eq!(points_in(ply, 1_000_000), 12345);
        assert_eq!(points_in(ply, 100), 100);
        assert_eq!(human(5_000_000_000), "5.0 GB");
    }
}
