//! The object: validated simple polygons, their edges, inward normals, centroid and radius of
//! gyration (paper §III-C, Fig. 3).

pub mod fingers;
pub mod polygon;
