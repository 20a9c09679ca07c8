//! The parts every figure shares: round ticks ([`ticks`], [`tick_labels`]), the plot frame
//! with its ticks and axis labels ([`axes`]), a legend set outside the plot ([`Legend`]), a
//! scale bar ([`scale_bar`]), label placement without collisions ([`LabelPlacer`]) and the
//! series cap ([`MAX_SERIES`], [`chunks`]).
//!
//! [`crate::svg::SvgMap`] draws maps with them; `perform`'s charts and `sweep`'s report
//! figures use the same functions, so a tick, a legend row or an axis looks the same in
//! every figure. Rectangles are in SVG pixels, y growing downwards ([`Rect`]).
//!
//! ```
//! use grid::plot::{Legend, Rect, Swatch, ticks};
//! assert_eq!(ticks(0.0, 87.7), vec![0.0, 20.0, 40.0, 60.0, 80.0]);
//! let plot = Rect { x: 60.0, y: 40.0, width: 400.0, height: 300.0 };
//! let mut legend = Legend::default();
//! legend.push(Swatch::line("#1f77b4", false), "trajectory");
//! let at = legend.frame_right_of(&plot).expect("one entry");
//! assert!(!at.overlaps(&plot));
//! ```

mod axes;
mod labels;
mod legend;
mod ticks;

pub use axes::{axes, scale_bar, scale_bar_length};
pub use labels::{LabelPlacer, Placed};
pub use legend::{CHAR_W, Legend, LegendEntry, ROW, Rect, Swatch, error_bar, segments};
pub use ticks::{MAX_SERIES, chunks, is_round_step, num, tick_labels, ticks};
