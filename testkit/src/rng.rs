//! The seeded generator of every random test: the crate's one copy (`grasp4::testing::Rng`,
//! SplitMix64), so that every test is reproducible from its seed.

pub use grasp4::testing::Rng;
