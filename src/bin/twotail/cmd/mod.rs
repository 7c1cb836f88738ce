//! One module per command: flags -> library configuration -> library call
//! -> files written and tables printed.

pub mod compare;
pub mod design;
pub mod discriminate;
pub mod field;
pub mod field_map;
pub mod fit;
pub mod indent;
pub mod merge;
pub mod params;
pub mod simulate;
pub mod steer;
pub mod sweep;
pub mod uncertainty;

/// `twotail serve`: prints the page's URL (and a warning off loopback),
/// opens it with `--open`, and serves until Ctrl-C.
#[cfg(feature = "serve")]
pub fn serve(options: &twotail::serve::ServeOptions) -> anyhow::Result<()> {
    for w in options.warnings() {
        eprintln!("twotail: {w}");
    }
    twotail::serve::serve(options, |url| {
        let _ = crate::out(format!("twotail explorer at {url} (Ctrl-C stops it)\n"));
        if options.open
            && let Err(e) = twotail::serve::open_in_browser(url)
        {
            eprintln!("twotail: could not open a browser: {e}");
        }
    })
    .map_err(crate::args::flagged)
}
