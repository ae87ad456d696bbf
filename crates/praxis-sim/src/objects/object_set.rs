//! [`ObjectSet`]: the objects of a world, owned, addressed by typed [`ObjectHandle`]s.

use super::object::Object;

/// A handle to an object of an [`ObjectSet`] (the order of insertion).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjectHandle(pub(crate) usize);

impl ObjectHandle {
    /// The object's index in its set.
    pub fn index(self) -> usize {
        self.0
    }
    /// The handle of the `index`-th object inserted (it may not exist in a given set).
    pub fn from_index(index: usize) -> ObjectHandle {
        ObjectHandle(index)
    }
}

/// The objects of a world, in insertion order.
#[derive(Debug, Clone, Default)]
pub struct ObjectSet {
    pub(crate) objects: Vec<Object>,
}

impl ObjectSet {
    /// An empty set.
    pub fn new() -> ObjectSet {
        ObjectSet::default()
    }
    /// Add an object; its handle.
    pub fn insert(&mut self, object: Object) -> ObjectHandle {
        self.objects.push(object);
        ObjectHandle(self.objects.len() - 1)
    }
    /// The object of `handle`, if it is one of this set's.
    pub fn get(&self, handle: ObjectHandle) -> Option<&Object> {
        self.objects.get(handle.0)
    }
    /// The handle of the first object named `name`.
    pub fn find(&self, name: &str) -> Option<ObjectHandle> {
        self.objects
            .iter()
            .position(|o| o.name == name)
            .map(ObjectHandle)
    }
    /// How many objects it holds.
    pub fn len(&self) -> usize {
        self.objects.len()
    }
    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }
    /// The objects with their handles, in insertion order.
    pub fn iter(&self) -> impl Iterator<Item = (ObjectHandle, &Object)> {
        self.objects
            .iter()
            .enumerate()
            .map(|(i, o)| (ObjectHandle(i), o))
    }
}
