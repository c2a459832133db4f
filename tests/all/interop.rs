//! grasp4 with the Rust robotics crates' types: a parry2d-f64 shape (nalgebra `Point2<f64>`)
//! handed to `Polygon::new` directly, the optimal contact handed back as a `Point2` that lies
//! on the shape's boundary, and nalgebra `Vector3` wrenches read by `Wrench::from_vector`.

use grasp4::{ContactSpec, Lambda, Polygon, PolygonProblem, Wrench, prepare, quality};
use parry2d_f64::na::{Point2, Vector3};
use parry2d_f64::query::PointQuery;
use parry2d_f64::shape::ConvexPolygon;

#[test]
fn a_parry_shape_is_handed_over_directly() {
    // A hexagon-ish convex hull of a point cloud, as a parry user has it.
    let cloud: Vec<Point2<f64>> = (0..12)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 12.0;
            let r = if k % 2 == 0 { 2.0 } else { 1.0 };
            Point2::new(r * a.cos() + 5.0, r * a.sin() - 3.0)
        })
        .collect();
    let shape = ConvexPolygon::from_convex_hull(&cloud).expect("a hull");
    let polygon = Polygon::new(shape.points().iter().copied()).expect("valid");
    assert_eq!(polygon.len(), shape.points().len());
    // The same polygon as arrays.
    let arrays: Vec<[f64; 2]> = shape.points().iter().map(|p| [p.x, p.y]).collect();
    assert_eq!(polygon, Polygon::new(arrays).unwrap());
    let n = polygon.len();
    let problem = PolygonProblem {
        polygon: polygon.clone(),
        lambda: Lambda::default(),
        center: None,
        fingers: [
            ContactSpec::At { edge: 0, at: 0.3 },
            ContactSpec::At { edge: 1, at: 0.6 },
            ContactSpec::At {
                edge: n / 2,
                at: 0.45,
            },
        ],
        fourth_edge: n / 2 + 1,
        margin: 0.0,
        separation: 0.0,
        corner_angle: 0.0,
    };
    let prepared = prepare(&problem).unwrap();
    let s = prepared.solve();
    assert!(s.force_closure(), "{s:?}");
    let c = prepared.fourth_contact(&polygon, s.tau().unwrap());
    // Back to nalgebra: the contact is on the parry shape's boundary.
    let p = Point2::from(c.point);
    let d = shape.distance_to_local_point(&p, false);
    assert!(d < 1e-9, "contact {p} is {d} from the boundary");
}

#[test]
fn nalgebra_wrench_vectors() {
    // Four unit forces a quarter turn apart with torques ±1 (Q = 1/√5), as Vector3 wrenches,
    // one of them with a force of length 2 (its torque is divided by 2: τ per unit force).
    let v = [
        Vector3::new(1.0, 0.0, 1.0),
        Vector3::new(0.0, 2.0, -2.0),
        Vector3::new(-1.0, 0.0, 1.0),
        Vector3::new(0.0, -1.0, -1.0),
    ];
    let w: Vec<Wrench> = v.iter().map(|&x| Wrench::from_vector(x).unwrap()).collect();
    let r = quality(&w);
    assert!((r.quality - 1.0 / 5f64.sqrt()).abs() < 1e-12, "{r:?}");
    // And back: the wrench as a Vector3.
    let back = Vector3::from(w[1].vector());
    assert!((back - Vector3::new(0.0, 1.0, -1.0)).norm() < 1e-15);
    assert!(Wrench::from_vector(Vector3::new(0.0, 0.0, 1.0)).is_none());
}

/// The boundary is plain arrays with `Into` conversions, so it speaks every nalgebra at once:
/// parry2d-f64 0.25 brings nalgebra 0.34, the current nalgebra is 0.35, and a dependent may have
/// both in its tree. The same polygon comes in from either, and the contact goes back to either.
#[test]
fn two_nalgebra_versions_at_once() {
    let square = [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]];
    let from_034 = Polygon::new(square.map(|[x, y]| parry2d_f64::na::Point2::new(x, y))).unwrap();
    let from_035 = Polygon::new(square.map(|[x, y]| nalgebra::Point2::new(x, y))).unwrap();
    assert_eq!(from_034, from_035);
    assert_eq!(from_034, Polygon::new(square).unwrap());
    let problem = PolygonProblem {
        polygon: from_035.clone(),
        lambda: Lambda::default(),
        center: None,
        fingers: [
            ContactSpec::At { edge: 0, at: 0.25 },
            ContactSpec::At { edge: 1, at: 0.5 },
            ContactSpec::At { edge: 2, at: 0.5 },
        ],
        fourth_edge: 3,
        margin: 0.0,
        separation: 0.0,
        corner_angle: 0.0,
    };
    let prepared = prepare(&problem).unwrap();
    let grasp = *prepared.solve().grasp().expect("force closure");
    let c = prepared.fourth_contact(&from_035, grasp.tau);
    let (p34, p35) = (
        parry2d_f64::na::Point2::from(c.point),
        nalgebra::Point2::from(c.point),
    );
    assert_eq!([p34.x, p34.y], [p35.x, p35.y]);
    assert!(p35.x.abs() < 1e-12 && (0.0..=3.0).contains(&p35.y), "{p35}");
    // Wrenches from both versions' Vector3.
    let w34 = Wrench::from_vector(parry2d_f64::na::Vector3::new(0.0, 2.0, 1.0)).unwrap();
    let w35 = Wrench::from_vector(nalgebra::Vector3::new(0.0, 2.0, 1.0)).unwrap();
    assert_eq!(w34, w35);
}
