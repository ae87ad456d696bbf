//! What a piece of work cost, from the OS: wall time, CPU seconds of every thread, and
//! the peak resident memory reached while it ran.

use std::time::Instant;

/// A running measurement; [`ResourceMeter::stop`] reads it.
#[derive(Debug)]
pub struct ResourceMeter {
    wall: Instant,
    cpu: f64,
}

/// What [`ResourceMeter`] measured.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Resources {
    /// Wall time (s).
    pub wall_seconds: f64,
    /// User + system CPU time of the process's threads (s).
    pub cpu_seconds: f64,
    /// Peak resident memory while measuring (MB). On Linux the peak is reset at the start
    /// (`/proc/self/clear_refs`), so it is this work's own; elsewhere it is the process's
    /// peak so far.
    pub peak_rss_mb: f64,
}

/// CPU time of the whole process (s), from `getrusage`.
fn cpu_seconds() -> f64 {
    // SAFETY: getrusage writes into the zeroed struct we own; RUSAGE_SELF is valid.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) } != 0 {
        return f64::NAN;
    }
    let t = |v: libc::timeval| v.tv_sec as f64 + v.tv_usec as f64 * 1e-6;
    t(u.ru_utime) + t(u.ru_stime)
}

/// Peak resident memory (MB): `VmHWM` on Linux, `ru_maxrss` elsewhere.
fn peak_rss_mb() -> f64 {
    if let Ok(status) = std::fs::read_to_string("/proc/self/status")
        && let Some(kb) = status
            .lines()
            .find_map(|l| l.strip_prefix("VmHWM:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
    {
        return kb / 1024.0;
    }
    // SAFETY: as in `cpu_seconds`.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) } != 0 {
        return f64::NAN;
    }
    // Kilobytes on Linux and the BSDs, bytes on macOS.
    if cfg!(target_os = "macos") {
        u.ru_maxrss as f64 / (1024.0 * 1024.0)
    } else {
        u.ru_maxrss as f64 / 1024.0
    }
}

impl ResourceMeter {
    /// Start measuring (and, on Linux, reset the process's peak-memory mark).
    pub fn start() -> ResourceMeter {
        let _ = std::fs::write("/proc/self/clear_refs", "5");
        ResourceMeter {
            wall: Instant::now(),
            cpu: cpu_seconds(),
        }
    }

    /// What the work since [`ResourceMeter::start`] cost.
    pub fn stop(&self) -> Resources {
        Resources {
            wall_seconds: self.wall.elapsed().as_secs_f64(),
            cpu_seconds: cpu_seconds() - self.cpu,
            peak_rss_mb: peak_rss_mb(),
        }
    }
}
