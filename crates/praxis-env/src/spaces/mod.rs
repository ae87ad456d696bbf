//! Spaces: the sets actions and observations live in.

pub use self::box_space::BoxSpace;
pub use self::dict_space::DictSpace;

mod box_space;
mod dict_space;
