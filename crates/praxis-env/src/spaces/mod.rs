//! Spaces: the sets actions and observations live in.

pub use self::box_space::BoxSpace;

mod box_space;
