//! The run's memory budget: every large thing relief is about to hold (decoded images, mesh
//! data, generated materials, working sets of bakes) is charged here from headers and counts,
//! before it is allocated, so an input that would need more than the budget is refused with
//! one message saying what it would need instead of growing until the machine swaps.
//!
//! Charges add up over the run: three materials that each fit can still be refused together.
//! Data a run keeps (a scene's textures and meshes) stays charged; working sets (a bake's
//! planes) give their charge back when their [`Reservation`] is dropped.

use std::fmt;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use thiserror::Error;

/// The default budget: room for relief beside an editor, a browser and a build on a 2-core,
/// 24 GiB machine.
pub const DEFAULT_LIMIT: u64 = 4 << 30;

/// The environment variable that sets the budget when `--max-memory` does not.
pub const ENV_VAR: &str = "RELIEF_MAX_MEMORY";

/// A charge that would take the run over its budget.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub struct BudgetError {
    /// What was being admitted, e.g. `3 procedural materials at 16384²`.
    pub what: String,
    /// Bytes the refused charge asked for.
    pub needed: u64,
    /// Already charged when this charge was refused.
    pub in_use: u64,
    /// The budget in bytes.
    pub limit: u64,
}

impl fmt::Display for BudgetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} would need {}", self.what, Bytes(self.needed))?;
        if self.in_use > 0 {
            write!(f, " beside {} already in use", Bytes(self.in_use))?;
        }
        write!(f, ", over the {} budget (--max-memory)", Bytes(self.limit))
    }
}

/// A `--max-memory` value that is not a size.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error(
    "invalid memory size {found:?}: expected a number with an optional unit, e.g. 4G, 512M, 1.5GiB"
)]
pub struct ParseSizeError {
    /// The value as given.
    pub found: String,
}

/// Bytes admitted against a limit, shared by every thread of a run.
#[derive(Debug)]
pub struct Budget {
    limit: AtomicU64,
    used: AtomicU64,
}

impl Budget {
    /// A budget of `limit` bytes with nothing charged.
    pub const fn new(limit: u64) -> Self {
        Self {
            limit: AtomicU64::new(limit),
            used: AtomicU64::new(0),
        }
    }

    /// The limit in bytes.
    pub fn limit(&self) -> u64 {
        self.limit.load(Ordering::Relaxed)
    }

    /// Changes the limit; charges already admitted stand.
    pub fn set_limit(&self, limit: u64) {
        self.limit.store(limit, Ordering::Relaxed);
    }

    /// Bytes charged now.
    pub fn used(&self) -> u64 {
        self.used.load(Ordering::Relaxed)
    }

    /// Charges `bytes` for `what` (called only on refusal, to name it), or refuses without
    /// charging anything if that would pass the limit. The charge lasts as long as the
    /// returned reservation, or the run if it is [kept](Reservation::keep).
    pub fn reserve(
        &self,
        bytes: u64,
        what: impl FnOnce() -> String,
    ) -> Result<Reservation<'_>, BudgetError> {
        let limit = self.limit();
        let mut used = self.used();
        loop {
            let after = used.saturating_add(bytes);
            if after > limit {
                return Err(BudgetError {
                    what: what(),
                    needed: bytes,
                    in_use: used,
                    limit,
                });
            }
            match self
                .used
                .compare_exchange_weak(used, after, Ordering::Relaxed, Ordering::Relaxed)
            {
                Ok(_) => {
                    return Ok(Reservation {
                        budget: self,
                        bytes,
                    });
                }
                Err(now) => used = now,
            }
        }
    }

    /// [`reserve`](Self::reserve) for data the run keeps until it ends.
    pub fn charge(&self, bytes: u64, what: impl FnOnce() -> String) -> Result<(), BudgetError> {
        self.reserve(bytes, what).map(Reservation::keep)
    }

    /// Whether `bytes` more would fit now, without charging them: for something transient
    /// that a caller has not accounted for otherwise.
    pub fn check(&self, bytes: u64, what: impl FnOnce() -> String) -> Result<(), BudgetError> {
        self.reserve(bytes, what).map(drop)
    }
}

/// Bytes charged to a [`Budget`] until this is dropped.
#[derive(Debug)]
#[must_use = "dropping a reservation gives its bytes back at once"]
pub struct Reservation<'b> {
    budget: &'b Budget,
    bytes: u64,
}

impl Reservation<'_> {
    /// Bytes held by this reservation.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// Leaves the bytes charged for the rest of the run.
    pub fn keep(self) {
        std::mem::forget(self);
    }
}

impl Drop for Reservation<'_> {
    fn drop(&mut self) {
        self.budget.used.fetch_sub(self.bytes, Ordering::Relaxed);
    }
}

/// The process's budget: [`DEFAULT_LIMIT`], or [`ENV_VAR`] where it holds a valid size, until
/// the front end sets another limit (`--max-memory`).
pub fn run() -> &'static Budget {
    static RUN: OnceLock<Budget> = OnceLock::new();
    RUN.get_or_init(|| {
        let limit = std::env::var(ENV_VAR)
            .ok()
            .and_then(|v| parse_size(&v).ok())
            .unwrap_or(DEFAULT_LIMIT);
        Budget::new(limit)
    })
}

/// Parses `4G`, `512M`, `1.5GiB`, `300k` or a plain byte count. `K`, `M`, `G` and `T` are
/// powers of 1024 with or without `i`/`B` (memory is counted in those).
pub fn parse_size(s: &str) -> Result<u64, ParseSizeError> {
    let err = || ParseSizeError { found: s.into() };
    let t = s.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let value: f64 = number.parse().map_err(|_| err())?;
    let unit = unit.trim().to_ascii_lowercase();
    let unit = unit.strip_suffix('b').unwrap_or(&unit);
    let unit = unit.strip_suffix('i').unwrap_or(unit);
    let scale: f64 = match unit {
        "" => 1.0,
        "k" => 1024.0,
        "m" => 1024.0 * 1024.0,
        "g" => 1024.0 * 1024.0 * 1024.0,
        "t" => 1024.0 * 1024.0 * 1024.0 * 1024.0,
        _ => return Err(err()),
    };
    let bytes = value * scale;
    if !bytes.is_finite() || bytes < 1.0 || bytes >= u64::MAX as f64 {
        return Err(err());
    }
    Ok(bytes as u64)
}

/// A byte count as people read it: `512 B`, `1.5 KiB`, `9.1 GiB`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bytes(pub u64);

impl fmt::Display for Bytes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const UNITS: [&str; 5] = ["KiB", "MiB", "GiB", "TiB", "PiB"];
        if self.0 < 1024 {
            return write!(f, "{} B", self.0);
        }
        let mut v = self.0 as f64 / 1024.0;
        let mut unit = 0;
        while v >= 1024.0 && unit + 1 < UNITS.len() {
            v /= 1024.0;
            unit += 1;
        }
        write!(f, "{v:.1} {}", UNITS[unit])
    }
}

/// Bytes of a GPU texture with its full mip chain, from the top level's bytes: each level is
/// a quarter of the one above, so the chain adds a third (rounded up).
pub fn with_mips(top: u64) -> u64 {
    top.saturating_add(top.div_ceil(3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_in_binary_units() {
        assert_eq!(parse_size("4G").unwrap(), 4 << 30);
        assert_eq!(parse_size("512M").unwrap(), 512 << 20);
        assert_eq!(parse_size("1.5GiB").unwrap(), 3 << 29);
        assert_eq!(parse_size("300k").unwrap(), 300 << 10);
        assert_eq!(parse_size(" 1000 ").unwrap(), 1000);
        assert_eq!(parse_size("2 gb").unwrap(), 2 << 30);
        for bad in [
            "",
            "G",
            "4X",
            "-1G",
            "0",
            "1e3",
            "inf",
            "4GG",
            "99999999999T",
        ] {
            assert!(parse_size(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn bytes_print_with_one_decimal() {
        assert_eq!(Bytes(512).to_string(), "512 B");
        assert_eq!(Bytes(4 << 30).to_string(), "4.0 GiB");
        assert_eq!(
            Bytes((9.1 * (1u64 << 30) as f64) as u64).to_string(),
            "9.1 GiB"
        );
        assert_eq!(Bytes(1536).to_string(), "1.5 KiB");
    }

    #[test]
    fn charges_add_up_and_reservations_give_back() {
        let b = Budget::new(100);
        let r = b.reserve(60, || "a".into()).unwrap();
        assert_eq!(b.used(), 60);
        let e = b.reserve(50, || "b".into()).unwrap_err();
        assert_eq!((e.needed, e.in_use, e.limit), (50, 60, 100));
        assert_eq!(
            e.to_string(),
            "b would need 50 B beside 60 B already in use, over the 100 B budget (--max-memory)"
        );
        // A refusal charges nothing.
        assert_eq!(b.used(), 60);
        drop(r);
        assert_eq!(b.used(), 0);
        b.charge(100, || "c".into()).unwrap();
        assert_eq!(b.used(), 100);
        assert!(b.check(1, || "d".into()).is_err());
    }

    #[test]
    fn charges_from_many_threads_never_pass_the_limit() {
        let b = Budget::new(1000);
        let admitted = AtomicU64::new(0);
        std::thread::scope(|s| {
            for _ in 0..8 {
                s.spawn(|| {
                    for _ in 0..100 {
                        if b.charge(7, String::new).is_ok() {
                            admitted.fetch_add(7, Ordering::Relaxed);
                        }
                    }
                });
            }
        });
        assert_eq!(admitted.load(Ordering::Relaxed), b.used());
        assert!(b.used() <= 1000 && b.used() > 1000 - 7);
    }

    #[test]
    fn mip_chains_add_a_third() {
        assert_eq!(with_mips(3 << 20), 4 << 20);
        assert_eq!(with_mips(1), 2);
    }
}
