//! Newtype ids, so that no bare `usize` crosses a crate boundary.

use serde::{Deserialize, Serialize};

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        pub struct $name(pub u32);

        impl $name {
            /// The id as an index into the owning vector.
            #[inline]
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// The id of the element at `index` of the owning vector.
            ///
            /// # Panics
            /// When `index` does not fit in `u32` (more than four billion elements).
            #[inline]
            pub fn from_index(index: usize) -> Self {
                Self(u32::try_from(index).expect("index fits in u32"))
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}", self.0)
            }
        }
    };
}

id_type!(
    /// A landmark: its index in [`crate::World::landmarks`].
    LandmarkId
);
id_type!(
    /// An obstacle of a [`crate::Space`]: stable for the life of the space, never reused.
    ObstacleId
);
