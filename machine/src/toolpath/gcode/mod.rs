//! G-code: the lexer ([`lexer`]: words and blocks of a line), the interpreter ([`interpreter`]:
//! modal state and the moves a program makes) and the writer ([`writer`]: the program in the
//! machine frame).

pub mod interpreter;
pub mod lexer;
mod moves;
pub mod writer;

pub use interpreter::{linearize, moves, MAX_CHORDS};
pub use moves::{Move, MoveKind};
pub use writer::transform_gcode;
