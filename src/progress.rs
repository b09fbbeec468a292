//! The progress bar of a dynamic run on stderr (shown only when stderr is a terminal; the caller checks).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Steps of the bar: the simulated time is shown in thousandths of `end_time`.
const TICKS: u64 = 1000;

/// A bar over the simulated time, drawn on stderr.
pub fn bar() -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {percent:>3}% of the simulated time, {elapsed} ({eta} left)")
    {
        bar.set_style(style);
    }
    bar
}

/// Moves the bar to simulated time `t` of `end`.
pub fn update(bar: &ProgressBar, t: f64, end: f64) {
    let fraction = if end > 0.0 { (t / end).clamp(0.0, 1.0) } else { 1.0 };
    bar.set_position((fraction * TICKS as f64) as u64);
}
