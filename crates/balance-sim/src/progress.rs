//! Progress bars (indicatif) for runs longer than a second: drawn on
//! stderr, hidden when stderr is not a terminal (the draw target
//! [`indicatif::ProgressDrawTarget::stderr`] hides itself then).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar of `len` steps labelled `what`, on stderr; hidden unless `show`
/// (and unless stderr is a terminal).
pub(crate) fn bar(len: u64, what: &str, show: bool) -> ProgressBar {
    let target = if show {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let pb = ProgressBar::with_draw_target(Some(len), target);
    let style = ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} ({elapsed})")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    pb.set_style(style);
    pb.set_message(what.to_owned());
    pb
}

#[cfg(test)]
mod tests {
    use std::io::IsTerminal;

    #[test]
    fn hidden_when_stderr_is_not_a_terminal_or_not_asked_for() {
        assert!(super::bar(10, "x", false).is_hidden());
        // Under `cargo test` in CI stderr is a pipe: the stderr bar hides itself.
        if !std::io::stderr().is_terminal() {
            assert!(super::bar(10, "x", true).is_hidden());
        }
    }
}
