//! `hydrostage serve`: the web page and its JSON API (crate hydrostage-web).

use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};

use anyhow::{Context, Result};
use clap::Args;

/// Serve the web page.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Port to listen on (0: any free port; the URL printed says which).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Address to listen on. Only 127.0.0.1 (this machine) unless you say otherwise: the
    /// server has no authentication.
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    pub host: IpAddr,
    /// Open the page in the default browser once the server listens.
    #[arg(long)]
    pub open: bool,
}

/// Runs the server until Ctrl-C.
///
/// # Errors
/// The address cannot be bound.
pub fn run(args: &ServeArgs, stdout: &mut dyn Write) -> Result<()> {
    let addr = SocketAddr::new(args.host, args.port);
    // Each connection is an open file: the cap stays below the limit of open files, raised
    // to the hard limit first, so that a client over it is answered 503 at once.
    let open_files = hydrostage_web::open_files::raise_to_hard_limit();
    let limits = match open_files {
        Some(n) => hydrostage_web::Limits::default().within_open_files(n),
        None => hydrostage_web::Limits::default(),
    };
    let files = open_files.map_or_else(String::new, |n| format!(" of {n} open files"));
    let cap = format!("at most {} connections at once{files}", limits.connections);
    let mut printed = Ok(());
    hydrostage_web::serve_blocking(addr, limits, |bound| {
        let url = format!("http://{bound}/");
        printed = writeln!(
            stdout,
            "hydrostage serve: listening on {url} ({cap}; Ctrl-C stops)"
        )
        .and_then(|()| stdout.flush());
        if args.open {
            open_browser(&url);
        }
    })
    .with_context(|| format!("serving on {addr}"))?;
    Ok(printed?)
}

/// Asks the desktop to open `url`; says so on stderr when it cannot.
fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(opener)
        .arg(url)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        eprintln!("hydrostage serve: cannot open a browser ({opener}: {e}); open {url} yourself");
    }
}
