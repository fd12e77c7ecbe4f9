//! Support area: the sole of the stance foot, or the convex hull of both soles in double support,
//! and the signed distance of a point (a ZMP) to its boundary — positive inside, negative outside.
//!
//! Feet are flat, so each sole is the rectangle `foot_length × foot_width` centred on its
//! footprint, turned by the footprint's heading ψ (0 without hip yaw: the axis-aligned
//! rectangle): corner `c + R(ψ)·(±l/2, ±w/2)`. Two soles overlap when no edge normal of either
//! separates their projections (the separating axis theorem for convex polygons,
//! [`crate::footsteps::sole_overlap_m`]).

use crate::footsteps::{Footprint, Support, sole_corners};

/// A convex polygon of at most 8 vertices, counter-clockwise, with the inward unit normal and
/// offset of each edge (`n·p − c` is the distance of `p` to the edge's line, positive inside).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPolygon {
    vertices: [[f64; 2]; 8],
    normals: [[f64; 3]; 8],
    len: usize,
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

impl SupportPolygon {
    /// The support area of a phase.
    pub fn new(
        support: Support,
        footprints: &[Footprint],
        foot_length_m: f64,
        foot_width_m: f64,
    ) -> Self {
        let mut points = [[0.0; 2]; 8];
        let (a, b) = support.contacts();
        let mut n = 0;
        for f in std::iter::once(a).chain(b).map(|i| &footprints[i]) {
            for corner in sole_corners(f.xy(), f.yaw_rad, foot_length_m, foot_width_m) {
                points[n] = corner;
                n += 1;
            }
        }
        Self::hull(&mut points[..n])
    }

    /// Convex hull (Andrew's monotone chain) of up to 8 points.
    fn hull(points: &mut [[f64; 2]]) -> Self {
        points.sort_by(|p, q| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])));
        let n = points.len();
        let mut v = [[0.0; 2]; 16];
        let mut k = 0;
        for &p in points.iter() {
            while k >= 2 && cross(v[k - 2], v[k - 1], p) <= 0.0 {
                k -= 1;
            }
            v[k] = p;
            k += 1;
        }
        let lower = k + 1;
        for &p in points[..n - 1].iter().rev() {
            while k >= lower && cross(v[k - 2], v[k - 1], p) <= 0.0 {
                k -= 1;
            }
            v[k] = p;
            k += 1;
        }
        k -= 1; // the last point repeats the first
        let mut vertices = [[0.0; 2]; 8];
        vertices[..k].copy_from_slice(&v[..k]);
        let mut normals = [[0.0; 3]; 8];
        for i in 0..k {
            let (a, b) = (v[i], v[(i + 1) % k]);
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let len = (ex * ex + ey * ey).sqrt();
            let n = [-ey / len, ex / len];
            normals[i] = [n[0], n[1], n[0] * a[0] + n[1] * a[1]];
        }
        SupportPolygon {
            vertices,
            normals,
            len: k,
        }
    }

    /// Vertices, counter-clockwise.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices[..self.len]
    }

    /// Signed distance of `p` to the boundary \[m\]: > 0 inside, < 0 outside.
    ///
    /// Inside a convex polygon the nearest boundary point lies on the nearest edge line; outside,
    /// it is the nearest point of the nearest edge segment.
    #[inline]
    pub fn signed_distance(&self, p: [f64; 2]) -> f64 {
        // Distances are finite, so a plain comparison (one `minsd`) takes the smallest.
        let inside = self.normals[..self.len]
            .iter()
            .map(|n| n[0] * p[0] + n[1] * p[1] - n[2])
            .fold(f64::INFINITY, |m, d| if d < m { d } else { m });
        if inside >= 0.0 {
            return inside;
        }
        let v = self.vertices();
        let mut nearest = f64::INFINITY;
        for i in 0..v.len() {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            let e = [b[0] - a[0], b[1] - a[1]];
            let len2 = e[0] * e[0] + e[1] * e[1];
            let t = (((p[0] - a[0]) * e[0] + (p[1] - a[1]) * e[1]) / len2).clamp(0.0, 1.0);
            let (dx, dy) = (p[0] - a[0] - t * e[0], p[1] - a[1] - t * e[1]);
            nearest = nearest.min(dx * dx + dy * dy);
        }
        -nearest.sqrt()
    }
}

// Native only: proptest does not build for wasm32.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::footsteps::Side;
    use proptest::prelude::*;

    fn feet() -> Vec<Footprint> {
        vec![
            Footprint::new(Side::Right, 0.0, -0.04),
            Footprint::new(Side::Left, 0.05, 0.04),
        ]
    }

    #[test]
    fn single_sole_distances() {
        let poly = SupportPolygon::new(
            Support::Single {
                stance: 0,
                from: 1,
                to: 1,
            },
            &feet(),
            0.09,
            0.05,
        );
        assert_eq!(poly.vertices().len(), 4);
        assert!((poly.signed_distance([0.0, -0.04]) - 0.025).abs() < 1e-15);
        assert!((poly.signed_distance([0.0, 0.0]) + 0.015).abs() < 1e-15);
        assert!((poly.signed_distance([0.045, -0.04]) - 0.0).abs() < 1e-15);
    }

    #[test]
    fn double_support_is_the_hull_of_both_soles() {
        let poly = SupportPolygon::new(Support::Double { a: 0, b: 1 }, &feet(), 0.09, 0.05);
        assert_eq!(poly.vertices().len(), 6);
        // The midpoint between the feet lies inside the hull.
        assert!(poly.signed_distance([0.025, 0.0]) > 0.0);
        // Far outside: the distance to the nearest corner.
        let d = poly.signed_distance([0.095 + 0.03, 0.065 + 0.04]);
        assert!((d + 0.05).abs() < 1e-12, "{d}");
    }

    proptest! {
        #![proptest_config(crate::seeded(5000, 0x2545_F491_4F6C_DD1D))]
        #[test]
        fn signed_distance_matches_brute_force(x in -0.1..0.2f64, y in -0.15..0.15f64) {
            let poly = SupportPolygon::new(Support::Double { a: 0, b: 1 }, &feet(), 0.09, 0.05);
            let v = poly.vertices();
            let p = [x, y];
            let mut nearest = f64::INFINITY;
            let mut inside = true;
            for i in 0..v.len() {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                inside &= cross(a, b, p) >= 0.0;
                for s in 0..=2000 {
                    let t = s as f64 / 2000.0;
                    let q = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                    nearest = nearest.min(((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt());
                }
            }
            let d = poly.signed_distance(p);
            // Edges are at most 0.13 m long: 2000 steps sample them every 65 µm, so the brute
            // force overestimates the distance by at most half of that.
            prop_assert!((d.abs() - nearest).abs() < 4e-5, "{:?}: {} vs {}", p, d, nearest);
            prop_assert_eq!(d >= 0.0, inside, "{:?}", p);
        }
    }
}
