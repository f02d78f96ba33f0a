//! The computer-aided setup pipeline (thesis Fig. 6.6): preliminary probing from a rough guess,
//! preliminary pose, automatic probing of the full plan, stylus-radius compensation, final pose,
//! reliability bounds, adaptive probing until the bounds meet the requirement (thesis §7.2).

mod adaptive;
mod context;
mod fit;
mod options;
mod probing;
mod setup;
mod stage;

pub use fit::compensate;
pub use options::{Requirement, SetupError, SetupOptions};
pub use probing::preliminary_plan;
pub use setup::run_setup;
pub use stage::{SetupResult, Stage, StageObserver};
