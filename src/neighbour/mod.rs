//! Neighbour search: a cell-linked list over cells of size 2h with particles sorted by cell,
//! boundary first (numerics.md B1), and the row-range traversal of B2.

pub mod cells;
pub mod periodic;
pub mod window;
pub use cells::{CellGrid, CellList};
