//! The process's limit of open files, which bounds the connections `hydrostage serve` can
//! hold: each connection is one open file.

/// Raises the soft limit of open files (`RLIMIT_NOFILE`) to the hard limit, and returns the
/// limit in force afterwards (`None` where the system has none to read, or no limit).
///
/// Why: the soft limit is often 1024, well below the hard one, and a server that reaches
/// it cannot accept a connection (`EMFILE`): axum then pauses accepting for a second at a
/// time, and every client hangs. With the hard limit in force the connection cap
/// ([`crate::Limits::within_open_files`]) is met first, and a client over it is answered
/// 503 at once. When the limit cannot be raised the one in force is returned.
///
/// rustix rather than libc: the workspace forbids `unsafe`, and rustix's `setrlimit` is a
/// safe call (rustix is already in the build, through tempfile).
pub fn raise_to_hard_limit() -> Option<u64> {
    #[cfg(unix)]
    {
        use rustix::process::{getrlimit, setrlimit, Resource, Rlimit};
        let now = getrlimit(Resource::Nofile);
        if let (Some(current), Some(maximum)) = (now.current, now.maximum) {
            if maximum > current {
                let raised = Rlimit {
                    current: Some(maximum),
                    maximum: Some(maximum),
                };
                if setrlimit(Resource::Nofile, raised).is_ok() {
                    return Some(maximum);
                }
            }
        }
        now.current
    }
    #[cfg(not(unix))]
    {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// After raising, the soft limit is the hard one (or stays what it was, when the hard
    /// limit is unlimited), and raising again changes nothing.
    #[cfg(unix)]
    #[test]
    fn the_soft_limit_becomes_the_hard_one() {
        use rustix::process::{getrlimit, Resource};
        let raised = raise_to_hard_limit();
        let now = getrlimit(Resource::Nofile);
        assert_eq!(raised, now.current);
        if now.maximum.is_some() {
            assert_eq!(now.current, now.maximum);
        }
        assert_eq!(raise_to_hard_limit(), raised);
    }
}
